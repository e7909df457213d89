#include "ompl_scope/sim/TrajectoryStage.h"

#include "ompl_scope/trajectory/Shortcut.h"
#include "ompl_scope/trajectory/Validity.h"

namespace ompl_scope
{
    TrajectoryStage::TrajectoryStage(const MapValidityChecker &checker, ompl::base::SpaceInformationPtr si,
                                     const VehicleLimits &limits)
      : checker_(checker)
      , si_(std::move(si))
      , point_([&checker](const Eigen::Vector3d &p) { return checker.isFreeInGrid(p); })
      , segment_([&checker](const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
          return checker.segmentFreeInGrid(a, b);
      })
      , search_(point_, segment_)
      , timing_(segment_, limits)
    {
        // Expansion-bounded (deterministic); the wall budget is only a guard.
        search_.params().max_expansions = 200000;
        search_.params().step = 2 * checker.resolution();
        search_.params().time_budget = 2.0;
    }

    std::optional<StageResult> TrajectoryStage::build(const VehicleState &start, const PlanResult &goal)
    {
        if (!checker_.isValid(goal.goal))
            return std::nullopt;
        Waypoints path;
        if (!goal.path.empty())
        {
            path.push_back(start.position);
            for (const auto &p : goal.path)
                if ((p - path.back()).norm() > 1e-6)
                    path.push_back(p);
            if ((goal.goal - path.back()).norm() > 1e-6)
                path.push_back(goal.goal);
            if (!pathValid(path, segment_))
                path.clear();
        }
        if (path.empty())
        {
            // Lattice anchored at the start cell's centre: its nodes are cell centres (O(1) tests).
            const Eigen::Vector3d s = checker_.snapToCell(start.position);
            if (!segment_(start.position, s))
                return std::nullopt;
            auto found = search_.search(s, goal.goal);
            if (!found)
                return std::nullopt;
            path = std::move(*found);
            if ((path.front() - start.position).norm() > 1e-9)
                path.insert(path.begin(), start.position);
        }
        StageResult r;
        r.waypoints = shortcut(path, si_, segment_);
        auto traj = timing_.compute(r.waypoints, start.velocity, start.yaw, goal.yaw);
        if (!traj)
            return std::nullopt;
        r.trajectory = std::move(*traj);
        return r;
    }

    std::optional<Trajectory> TrajectoryStage::retime(const TrajectorySample &s, const StageResult &built, double goalYaw)
    {
        Waypoints w = built.waypoints;
        if (w.empty() || !segment_(s.p, w.size() > 1 ? w[1] : w[0]))
            return std::nullopt;
        w[0] = s.p;
        return timing_.compute(w, s.v, s.yaw, goalYaw);
    }
}  // namespace ompl_scope
