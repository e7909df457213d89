#include "ompl_scope/planners/ExplorationPlanner.h"

#include "ompl_scope/collision/StateSpace.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>

namespace ob = ompl::base;

namespace ompl_scope
{
    SeriesStats SeriesStats::of(std::vector<double> v)
    {
        SeriesStats s;
        s.n = v.size();
        if (v.empty())
            return s;
        std::sort(v.begin(), v.end());
        double sum = 0, sq = 0;
        for (double x : v)
            sum += x;
        s.mean = sum / v.size();
        for (double x : v)
            sq += (x - s.mean) * (x - s.mean);
        s.std = std::sqrt(sq / v.size());
        auto pct = [&](double q)
        {
            const double pos = q * (v.size() - 1);
            const std::size_t i = (std::size_t)pos;
            const double f = pos - i;
            return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
        };
        s.p50 = pct(0.5);
        s.p95 = pct(0.95);
        s.max = v.back();
        return s;
    }

    ExplorationPlanner::ExplorationPlanner(const ob::SpaceInformationPtr &si, const std::string &name)
      : ob::Planner(si, name)
    {
        specs_.approximateSolutions = true;
        specs_.optimizingPaths = false;
        declareParam<double>("replan_period", this, &ExplorationPlanner::setReplanPeriod,
                             &ExplorationPlanner::getReplanPeriod, "0.05:0.05:10.0");
        declareParam<double>("replan_before_end", this, &ExplorationPlanner::setReplanBeforeEnd,
                             &ExplorationPlanner::getReplanBeforeEnd, "0.0:0.05:5.0");
        addPlannerProgressProperty("coverage REAL", [this] { return std::to_string(coverage_.load()); });
        addPlannerProgressProperty("sim_time REAL", [this] { return std::to_string(simTime_.load()); });
    }

    void ExplorationPlanner::clear()
    {
        ob::Planner::clear();
        result_ = ExplorationResult();
        coverage_.store(0.0);
        simTime_.store(0.0);
    }

    ob::PlannerStatus ExplorationPlanner::solve(const ob::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        auto *esi = dynamic_cast<ExplorationSpaceInformation *>(si_.get());
        if (esi == nullptr || !esi->loop())
            throw ompl::Exception(getName(), "needs an ExplorationSpaceInformation with a loop (use ExplorationSetup)");
        result_ = esi->loop()->run(*this, ptc);

        // The flown path, thinned to one state per 0.25 m, is the solution.
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        ob::State *s = si_->allocState();
        Eigen::Vector3d last(1e18, 1e18, 1e18);
        for (std::size_t i = 0; i < result_.trajectory.size(); ++i)
        {
            const FlownSample &f = result_.trajectory[i];
            if ((f.p - last).norm() < 0.25 && i + 1 != result_.trajectory.size())
                continue;
            setState(s, f.p, f.yaw);
            path->append(s);
            last = f.p;
        }
        si_->freeState(s);
        if (path->getStateCount() == 0)
            return ob::PlannerStatus::TIMEOUT;
        const double missing = std::max(0.0, result_.task_box_volume_m3 - result_.coverage_m3);
        pdef_->addSolutionPath(path, !result_.completed, result_.completed ? 0.0 : missing, getName());
        return result_.completed ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
    }

    void ExplorationPlanner::getPlannerData(ob::PlannerData &data) const
    {
        ob::Planner::getPlannerData(data);
        // PlannerData keeps state pointers: add fresh states, deep-copy them, then free ours.
        std::vector<ob::State *> states;
        int prev = -1;
        for (std::size_t i = 0; i < result_.trajectory.size(); i += 15)
        {
            states.push_back(si_->allocState());
            setState(states.back(), result_.trajectory[i].p, result_.trajectory[i].yaw);
            const int v = (int)data.addVertex(ob::PlannerDataVertex(states.back()));
            if (prev >= 0)
                data.addEdge(prev, v);
            prev = v;
        }
        data.decoupleFromPlanner();
        for (ob::State *s : states)
            si_->freeState(s);
    }
}  // namespace ompl_scope
