#include "ompl_scope/planners/fuel/FuelPlanner.h"

#include "ompl_scope/planners/FrontierCost.h"
#include "ompl_scope/planners/fuel/FuelRefine.h"
#include "ompl_scope/tsp/Solver.h"
#include "ompl_scope/util/AtomicFile.h"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace ompl_scope
{
    FuelPlanner::FuelPlanner(const ompl::base::SpaceInformationPtr &si, const std::string &name)
      : ExplorationPlanner(si, name)
    {
        // The simulator asks every 0.5 s (FUEL's covered check starts 0.5 s after a replan);
        // replanDue() decides whether that is a full replan or a Keep.
        replanPeriod_ = 0.5;
        replanBeforeEnd_ = 0.5;
        declareFuelSettings(params());
    }

    void FuelPlanner::resetExploration()
    {
        fis_.reset();
        target_ = -1;
        lastReplan_ = -1e9;
        tour_.clear();
        log_.clear();
    }

    PlanResult FuelPlanner::plan(const PlanningContext &ctx)
    {
        bool due;
        {
            ScopedStage st(ctx.timer, "trigger");
            due = replanDue(ctx);
        }
        if (!due)
        {
            return PlanResult::keep();
        }
        return replan(ctx);
    }

    bool FuelPlanner::replanDue(const PlanningContext &ctx) const
    {
        if (target_ < 0 || ctx.remaining_s < getReplanBeforeEnd() || ctx.blacklist.contains(lastGoal_))
            return true;
        if (ctx.state.time - lastReplan_ >= periodic_)
            return true;
        return fis_.anyCovered(ctx.frontier, ctx.changes.box, coveredFraction_);
    }

    PlanResult FuelPlanner::replan(const PlanningContext &ctx)
    {
        const VehicleState &s = ctx.state;
        cost_.setVehicle(ctx.problem.vehicle, costYawRate_);
        FuelPathCost cost(ctx.checker, cost_);
        lastReplan_ = s.time;
        target_ = -1;

        // Viewpoints: the FIS entries and each cluster's top viewpoint far enough from the vehicle.
        FuelFrontierInfo::SyncStats sync;
        std::vector<const Viewpoint *> top;
        {
            ScopedStage st(ctx.timer, "viewpoints");
            sync = fis_.syncEntries(ctx.frontier, ctx.blacklist);
            for (const auto &e : fis_.entries())
            {
                const Viewpoint *v = &e.views.front();
                for (const auto &w : e.views)
                    if ((w.position - s.position).norm() >= refine_.min_dist)
                    {
                        v = &w;
                        break;
                    }
                top.push_back(v);
            }
        }
        const auto &E = fis_.entries();
        const int n = (int)E.size();
        if (n == 0)
            return PlanResult{};

        // Cost matrix: FIS block (incremental), row 0 from the current state, column 0 free.
        tsp::CostMatrix m(n + 1, 0.0);
        std::size_t pairs = 0;
        {
            ScopedStage st(ctx.timer, "cost_matrix");
            pairs = fis_.updateCosts(cost, ctx.workers);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j)
                    if (i != j)
                        m(i + 1, j + 1) = fis_.cost(i, j);
            bool any = false;
            double lo = 0.0;
            std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> row;
            for (int i = 0; i < n; ++i)
                row.emplace_back(s.position, top[i]->position);
            const std::vector<double> rowL = cost.lengths(row, ctx.workers);
            for (int i = 0; i < n; ++i)
            {
                const double L = rowL[i];
                any = any || L < cost_.unreachable;
                m(0, i + 1) =
                    FuelPathCost::cost(L, s.position, s.velocity, s.yaw, top[i]->position, top[i]->yaw, cost_) +
                    firstLegExtra(ctx, E[i], *top[i], L);
                lo = std::min(lo, m(0, i + 1));
            }
            // Exactly one row-0 arc is in any open tour: a shift keeps the optimum, costs >= 0.
            for (int i = 0; i < n && lo < 0; ++i)
                m(0, i + 1) -= lo;
            if (!any)
            {
                // The bounded A* found nothing: a full search decides whether the run is over. FUEL
                // never stops while a cluster has viewpoints (a leg its search cannot make costs
                // 1000 and the tour goes on), so the end is declared only when no viewpoint of any
                // cluster can be reached; the tops first, as they are the tour's.
                FrontierCost exact(ctx.checker, ctx.problem.vehicle, FrontierCost::kUnbounded);
                for (int i = 0; i < n && !any; ++i)
                    any = exact.pathLength(s.position, top[i]->position).has_value();
                for (int i = 0; i < n && !any; ++i)
                    for (const Viewpoint &w : E[i].views)
                        if (&w != top[i] && exact.pathLength(s.position, w.position).has_value())
                        {
                            any = true;
                            break;
                        }
                if (!any)
                    return PlanResult{};
            }
        }

        std::vector<int> tour;
        {
            ScopedStage st(ctx.timer, "tsp");
            if (n == 1)
                tour = {0};
            else
            {
                const tsp::Tour t = tsp::solveOpenPath(m, 0);
                for (std::size_t k = 1; k < t.order.size(); ++k)
                    tour.push_back(t.order[k] - 1);
            }
        }

        tour_.clear();
        for (int k : tour)
            tour_.push_back(E[k].id);
        Refined refined;
        PlanResult r;
        {
            ScopedStage st(ctx.timer, "refine");
            refined = refine(ctx, cost, tour);
            const Viewpoint &g = refined.views.front();
            target_ = E[refined.slots.front()].id;
            r = PlanResult::makeGoal(g.position, g.yaw, target_);
            Waypoints path;
            if (cost.length(s.position, g.position, &path) < cost_.unreachable)
                r.path = std::move(path);
            if (refined.views.size() > 1)  // the refined tour's next viewpoint: passed towards at speed
            {
                r.next = refined.views[1].position;
                r.next_yaw = refined.views[1].yaw;
            }
            finishGoal(ctx, refined, r);
            lastGoal_ = r.goal;
        }

        char line[256];
        const auto &stg = ctx.timer.stages();
        auto ms = [&](const char *k)
        {
            auto it = stg.find(k);
            return it == stg.end() ? 0.0 : it->second;
        };
        std::snprintf(line, sizeof line, "%.3f,%d,%zu,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f,%.4f", s.time, n, sync.added,
                      sync.removed, pairs, cost.searches(), ms("trigger"), ms("viewpoints"), ms("cost_matrix"),
                      ms("tsp"), ms("refine"));
        log_.emplace_back(line);
        return r;
    }

    FuelPlanner::Refined FuelPlanner::refine(const PlanningContext &ctx, FuelPathCost &cost,
                                             const std::vector<int> &tour)
    {
        const auto &E = fis_.entries();
        std::vector<const std::vector<Viewpoint> *> views;
        for (int k : tour)
            views.push_back(&E[k].views);
        const FuelRefined fr = fuelRefine(ctx.state, cost, views, refine_);
        Refined out;
        for (std::size_t l = 0; l < fr.count; ++l)
            out.slots.push_back((std::size_t)tour[l]);
        out.views = fr.views;
        return out;
    }

    void FuelPlanner::writeOutputs(const std::string &dir) const
    {
        writeFileAtomically(
            dir + "/" + getName() + "_iterations.csv",
            [&](std::ostream &os)
            {
                os << "t,clusters,added,removed,pairs,astar,trigger_ms,viewpoints_ms,cost_matrix_ms,tsp_ms,refine_ms\n";
                for (const auto &l : log_)
                    os << l << '\n';
            });
    }
}  // namespace ompl_scope
