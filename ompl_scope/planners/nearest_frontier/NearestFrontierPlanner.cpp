#include "ompl_scope/planners/nearest_frontier/NearestFrontierPlanner.h"

#include "ompl_scope/planners/FrontierCost.h"

#include <algorithm>

namespace ompl_scope
{
    NearestFrontierPlanner::NearestFrontierPlanner(const ompl::base::SpaceInformationPtr &si)
      : ExplorationPlanner(si, "nearest_frontier")
    {
        replanPeriod_ = 1.0;
        declareParam<double>("w_dir", this, &NearestFrontierPlanner::setDirectionWeight,
                             &NearestFrontierPlanner::getDirectionWeight, "0.0:0.1:10.0");
        declareParam<double>("min_goal_distance", this, &NearestFrontierPlanner::setMinGoalDistance,
                             &NearestFrontierPlanner::getMinGoalDistance, "0.0:0.05:3.0");
    }

    PlanResult NearestFrontierPlanner::plan(const PlanningContext &ctx)
    {
        const VehicleState &s = ctx.state;
        // Keep flying while the target cluster is alive and the vehicle is not yet there.
        if (target_ >= 0 && ctx.remaining_s > getReplanBeforeEnd())
        {
            if (ctx.frontier.find(target_) != nullptr)
                return PlanResult::keep();
            // Clusters are re-made whenever their cells change: keep going while some cluster
            // still offers a viewpoint at the goal, instead of flip-flopping between equals.
            if (const FrontierCluster *c = ctx.frontier.clusterWithViewpointNear(goal_, 0.5))
            {
                target_ = c->id;
                return PlanResult::keep();
            }
        }
        target_ = -1;

        struct Candidate
        {
            double bound;
            const FrontierCluster *cluster;
            const Viewpoint *vp;
        };
        std::vector<Candidate> cands;
        FrontierCost cost(ctx.checker, ctx.problem.vehicle);
        for (const auto &c : ctx.frontier.clusters())
            for (const auto &vp : c.viewpoints)
            {
                // The best viewpoint of a cluster that is far enough and not blacklisted.
                if ((vp.position - s.position).norm() < minDist_ || ctx.blacklist.contains(vp.position))
                    continue;
                cands.push_back({cost.lowerBound(s.position, s.velocity, s.yaw, vp.position, vp.yaw, wDir_), &c, &vp});
                break;
            }
        std::sort(cands.begin(), cands.end(), [](const Candidate &a, const Candidate &b) { return a.bound < b.bound; });
        // Branch and bound: exact costs in order of their lower bounds.
        double best = 1e18;
        const Candidate *bestC = nullptr;
        Waypoints bestPath;
        auto pick = [&](FrontierCost &search)
        {
            for (const auto &c : cands)
            {
                if (c.bound >= best)
                    break;
                Waypoints path;
                auto L = search.pathLength(s.position, c.vp->position, &path);
                if (!L)
                    continue;
                const double k = cost.cost(*L, s.position, s.velocity, s.yaw, c.vp->position, c.vp->yaw, wDir_);
                if (k < best)
                {
                    best = k;
                    bestC = &c;
                    bestPath = std::move(path);
                }
            }
        };
        pick(cost);
        if (bestC == nullptr && !cands.empty())
        {
            // The bounded A* gives up on long detours: search completely before declaring the end.
            FrontierCost complete(ctx.checker, ctx.problem.vehicle, FrontierCost::kUnbounded);
            pick(complete);
        }
        if (bestC == nullptr)
            return PlanResult{};
        target_ = bestC->cluster->id;
        goal_ = bestC->vp->position;
        PlanResult r = PlanResult::makeGoal(bestC->vp->position, bestC->vp->yaw, target_);
        r.path = std::move(bestPath);
        return r;
    }
}  // namespace ompl_scope
