// SCOPE's region-sequence planner (paper III-D, Algorithm 2), its "w/o RSP" greedy stand-in, and
// the frontier fallback for frontier the graph does not reach.
#include "ompl_scope/planners/scope/ScopePlanner.h"

#include "ompl_scope/tsp/Solver.h"

#include <algorithm>
#include <limits>

namespace ompl_scope
{
    std::pair<int, int> regionSequenceTarget(const SkeletonGraph &graph, const GraphSearch &gs,
                                             const std::vector<std::vector<int>> &regs)
    {
        const double inf = SkeletonGraph::kInf;
        if (regs.empty())
            return {-1, -1};
        const int n = (int)regs.size() + 1;  // node 0: the vehicle's current node (fixed start)
        tsp::CostMatrix C(n, 0.0);
        auto minOver = [&](const std::vector<double> &d, const std::vector<int> &ids)
        {
            double m = inf;
            for (int id : ids)
                m = std::min(m, d[id]);
            return m;
        };
        const double big = 1e6;
        for (int j = 1; j < n; ++j)
        {
            const double c = minOver(gs.dist, regs[j - 1]);
            C(0, j) = C(j, 0) = c < inf ? c : big;
        }
        // C_ij = min over node pairs of d_skel (the last region's row is the others').
        const std::vector<std::vector<double>> between = graph.groupDistances(regs);
        for (int i = 1; i + 1 < n; ++i)
            for (int j = i + 1; j < n; ++j)
            {
                const double c = between[i - 1][j - 1];
                C(i, j) = C(j, i) = c < inf ? c : big;
            }
        const tsp::Tour tour = tsp::solveOpenPath(C, 0);
        if (tour.order.size() < 2)
            return {-1, -1};
        const int r = tour.order[1] - 1;
        int target = regs[r].front();
        for (int id : regs[r])
            if (gs.dist[id] < gs.dist[target])
                target = id;
        return {r, target};
    }

    bool ScopePlanner::regionSequence(const PlanningContext &ctx, const GraphSearch &gs,
                                      const std::vector<int> &activated, Candidate &out)
    {
        const double inf = SkeletonGraph::kInf;
        if (!useRsp_)
        {
            // "w/o RSP": greedy nearest activated node by d_skel.
            double best = inf;
            for (int id : activated)
            {
                Candidate c;
                if (gs.dist[id] < best && bestViewpoint(ctx, id, c))
                {
                    best = gs.dist[id];
                    out = c;
                }
            }
            return best < inf;
        }
        ++rspRuns_;
        // Regions with at least one reachable node that has a viewpoint.
        std::vector<std::vector<int>> regs;
        for (const Region &r : regions_.regions)
        {
            std::vector<int> ok;
            for (int id : r.nodes)
            {
                Candidate c;
                if (gs.dist[id] < inf && bestViewpoint(ctx, id, c))
                    ok.push_back(id);
            }
            if (!ok.empty())
                regs.push_back(ok);
        }
        if (regs.empty())
            return false;
        const int target = regionSequenceTarget(*graph_, gs, regs).second;
        if (target < 0)
            return false;
        if (!bestViewpoint(ctx, target, out))
            return false;
        if (usePp_)
            rspTarget_ = target;
        return true;
    }

    PlanResult ScopePlanner::fallback(const PlanningContext &ctx)
    {
        // Frontier the graph does not reach (no node near it yet): nearest viewpoint, A* path.
        const Viewpoint *best = nullptr;
        int bestCluster = -1;
        double bestD = std::numeric_limits<double>::infinity();
        for (const FrontierCluster &c : ctx.frontier.clusters())
            for (const Viewpoint &vp : c.viewpoints)
            {
                if (ctx.blacklist.contains(vp.position) || (vp.position - ctx.state.position).norm() < minGoalDist_)
                    continue;
                const double d = (vp.position - ctx.state.position).norm();
                if (d < bestD)
                {
                    bestD = d;
                    best = &vp;
                    bestCluster = c.id;
                }
                break;
            }
        if (best == nullptr)
            return PlanResult{};
        if (haveGoal_ && ctx.remaining_s > 0.0 && (best->position - goal_).norm() < 0.3)
            return PlanResult::keep();
        haveGoal_ = true;
        commitTo(*ctx.frontier.find(bestCluster));
        goal_ = best->position;
        goalYaw_ = best->yaw;
        return PlanResult::makeGoal(best->position, best->yaw);
    }
}  // namespace ompl_scope
