#include "ompl_scope/planners/falcon/FalconPlanner.h"

#include "ompl_scope/util/AtomicFile.h"

#include <algorithm>
#include <chrono>
#include <ostream>

namespace ompl_scope
{
    FalconPlanner::FalconPlanner(const ompl::base::SpaceInformationPtr &si) : ExplorationPlanner(si, "falcon")
    {
        // FALCON's FSM: covered check every 0.2 s, periodic replan 3 s, replan 0.05 s before the end.
        replanPeriod_ = 0.2;
        // 0 rather than FALCON's 0.05 s: the vehicle then hovers one frame at the goal, which is
        // when the simulator retires frontiers that cannot be cleared (Falcon.md).
        replanBeforeEnd_ = 0.0;
        using P = FalconPlanner;
        declareParam<double>("cell_size", this, &P::setCellSize, &P::getCellSize, "1.0:0.5:20.0");
        declareParam<int>("layers", this, &P::setLayers, &P::getLayers, "0:1:4");
        declareParam<double>("slice_z", this, &P::setSliceZ, &P::getSliceZ, "0.0:0.1:10.0");
        declareParam<int>("ccl_step", this, &P::setCclStep, &P::getCclStep, "1:1:5");
        declareParam<double>("min_unknown_fraction", this, &P::setMinUnknownFraction, &P::getMinUnknownFraction,
                             "0.0:0.01:1.0");
        declareParam<int>("max_zones", this, &P::setMaxZones, &P::getMaxZones, "1:1:50");
        declareParam<double>("hybrid_search_radius", this, &P::setSearchRadius, &P::getSearchRadius, "0.0:1.0:1000.0");
        declareParam<double>("unknown_penalty", this, &P::setUnknownPenalty, &P::getUnknownPenalty, "1.0:0.1:10.0");
        declareParam<int>("sop_cp_nodes", this, &P::setSopCpNodes, &P::getSopCpNodes, "0:1:6");
        declareParam<int>("sop_frontiers", this, &P::setSopFrontiers, &P::getSopFrontiers, "1:1:14");
        declareParam<int>("refine_num", this, &P::setRefineNum, &P::getRefineNum, "1:1:20");
        declareParam<double>("refine_radius", this, &P::setRefineRadius, &P::getRefineRadius, "0.0:0.5:50.0");
        declareParam<int>("max_views", this, &P::setMaxViews, &P::getMaxViews, "1:1:50");
        declareParam<double>("view_decay", this, &P::setViewDecay, &P::getViewDecay, "0.0:0.05:1.0");
        declareParam<double>("min_goal_distance", this, &P::setMinGoalDistance, &P::getMinGoalDistance, "0.0:0.05:3.0");
        declareParam<double>("yaw_acceleration", this, &P::setYawAcceleration, &P::getYawAcceleration, "0.1:0.1:10.0");
        declareParam<double>("periodic_replan", this, &P::setPeriodicReplan, &P::getPeriodicReplan, "0.1:0.1:30.0");
        declareParam<double>("covered_fraction", this, &P::setCoveredFraction, &P::getCoveredFraction, "0.0:0.05:1.0");
        declareParam<int>("free_expansions", this, &P::setFreeExpansions, &P::getFreeExpansions, "10:10:1000000");
        declareParam<int>("refine_expansions", this, &P::setRefineExpansions, &P::getRefineExpansions, "10:10:1000000");
        declareParam<double>("visited_radius", this, &P::setVisitedRadius, &P::getVisitedRadius, "0.0:0.05:3.0");
        declareParam<int>("coarse_expansions", this, &P::setCoarseExpansions, &P::getCoarseExpansions, "1:1:100000");
    }

    FalconPlanner::~FalconPlanner() = default;

    void FalconPlanner::resetExploration()
    {
        zones_.reset();
        target_ = -1;
        targetCells_.clear();
        lastFull_ = -1e9;
        records_.clear();
        visited_.clear();
    }

    bool FalconPlanner::keepCurrent(const PlanningContext &ctx) const
    {
        if (target_ < 0 || ctx.remaining_s <= replanBeforeEnd_ || ctx.state.time - lastFull_ >= periodic_ ||
            ctx.blacklist.contains(goal_))
            return false;
        // FALCON's "covered": the target cluster lost a fraction of its frontier cells.
        std::size_t lost = 0;
        for (std::size_t i : targetCells_)
            lost += ctx.frontier.isFrontier(i) ? 0 : 1;
        return lost < coveredFraction_ * targetCells_.size();
    }

    std::vector<FalconFrontier> FalconPlanner::frontiers(const PlanningContext &ctx, int keepTarget) const
    {
        std::vector<FalconFrontier> out;
        const Box3 &task = ctx.map.taskBox();
        const auto &Z = zones_->zones();
        for (const auto &c : ctx.frontier.clusters())
            for (std::size_t k = 0; k < c.viewpoints.size(); ++k)
            {
                const Eigen::Vector3d &p = c.viewpoints[k].position;
                // The current goal stays eligible however close: otherwise a periodic replan just
                // before arrival drops it and the vehicle never reaches (nor clears) it.
                const bool current = c.id == keepTarget && (p - goal_).norm() < 1e-6;
                if ((!current && (p - ctx.state.position).norm() < refineCfg_.min_dist) || ctx.blacklist.contains(p))
                    continue;
                bool seen = false;
                for (const auto &v : visited_)
                    seen = seen || (v - p).norm() < visitedRadius_;
                if (seen)
                    continue;
                FalconFrontier f;
                f.cluster = &c;
                f.view = (int)k;
                // Viewpoints may sit just outside the task box: assign them to the nearest cell.
                const Eigen::Vector3d q = p.cwiseMax(task.min + Eigen::Vector3d::Constant(1e-3))
                                              .cwiseMin(task.max - Eigen::Vector3d::Constant(1e-3));
                f.cell = zones_->cellOf(q);
                f.zone = zones_->zoneAt(q, true);
                if (f.zone < 0 && f.cell >= 0)
                {
                    double best = 1e18;
                    for (int j = 0; j < zoneCfg_.max_zones; ++j)
                    {
                        const int id = f.cell * zoneCfg_.max_zones + j;
                        if (Z[id].valid && !Z[id].unknown && (Z[id].center - q).squaredNorm() < best)
                        {
                            best = (Z[id].center - q).squaredNorm();
                            f.zone = id;
                        }
                    }
                }
                out.push_back(f);
                break;
            }
        return out;
    }

    PlanResult FalconPlanner::finish(const PlanningContext &ctx, FalconPaths &paths, const FrontierCluster &c,
                                     const Viewpoint &vp)
    {
        target_ = c.id;
        targetCells_ = c.cells;
        goal_ = vp.position;
        lastFull_ = ctx.state.time;
        PlanResult r = PlanResult::makeGoal(vp.position, vp.yaw, c.id);
        if (auto p = paths.free(ctx.state.position, vp.position))
            r.path = std::move(*p);
        return r;
    }

    int FalconPlanner::greedyChoice(FalconPaths &paths, const FalconCostLimits &lim, const VehicleState &s,
                                    const std::vector<FalconFrontier> &fr, const Eigen::Vector3d *toward) const
    {
        // Greedy: the viewpoint that is cheapest to reach plus its distance to the next zone.
        const auto rest = [&](const FalconFrontier &f)
        { return toward ? (f.position() - *toward).norm() / lim.v : 0.0; };
        std::vector<std::pair<double, int>> order;
        for (int i = 0; i < (int)fr.size(); ++i)
            order.emplace_back((fr[i].position() - s.position).norm() / lim.v + rest(fr[i]), i);
        std::sort(order.begin(), order.end());
        double best = 1e18;
        int bi = order.front().second;
        for (const auto &o : order)
        {
            if (o.first >= best)
                break;
            auto p = paths.free(s.position, fr[o.second].position());
            if (!p)
                continue;
            const double c = paths.time(*p, s.velocity, s.yaw, fr[o.second].yaw()) + rest(fr[o.second]);
            if (c < best)
            {
                best = c;
                bi = o.second;
            }
        }
        return bi;
    }

    PlanResult FalconPlanner::plan(const PlanningContext &ctx)
    {
        // Arrived (hovering at the goal) while the target is not covered: it cannot be cleared
        // from there; even when its cells change later, that viewpoint is not worth a return.
        if (target_ >= 0 && ctx.remaining_s <= 0.0 && (ctx.state.position - goal_).norm() < 0.3)
            visited_.push_back(goal_);
        if (keepCurrent(ctx))
        {
            ScopedStage st(ctx.timer, "keep");
            return PlanResult::keep();
        }
        const auto t0 = std::chrono::steady_clock::now();
        const int previous = target_;
        target_ = -1;
        const VehicleState &s = ctx.state;
        FalconCostLimits lim{ctx.problem.vehicle.v_max, ctx.problem.vehicle.a_max, ctx.problem.vehicle.yaw_rate_max,
                             yawAcc_, 1.0};
        FalconPathBudgets budgets;
        budgets.free = budgets.mixed = (std::size_t)freeExp_;
        budgets.coarse = (std::size_t)coarseExp_;
        FalconPaths paths(ctx.checker, ctx.map, lim, budgets);
        paths.setWorkers(ctx.workers);  // the CP and SOP matrices' searches
        Record rec{s.time, 0, 0, 0, 0, 0, 0, 0, 0, -1, -1, -1, Eigen::Vector3d::Zero()};

        std::vector<int> dirty;
        {
            ScopedStage st(ctx.timer, "decomposition");
            if (!zones_)
                zones_ = std::make_unique<FalconZones>(ctx.map, zoneCfg_);
            dirty = zones_->relabel(ctx.changes.box);
        }
        std::vector<double> reach;
        {
            ScopedStage st(ctx.timer, "graph");
            zones_->reconnect(dirty);
            int cur = zones_->zoneAt(s.position, true);
            const auto &Z = zones_->zones();
            for (std::size_t i = 0; cur < 0 && i < Z.size(); ++i)  // nearest free zone otherwise
                if (Z[i].valid && !Z[i].unknown &&
                    (cur < 0 || (Z[i].center - s.position).norm() < (Z[cur].center - s.position).norm()))
                    cur = (int)i;
            reach = zones_->bfsDistances(cur);
        }
        rec.cells = (int)dirty.size();
        rec.edges = (int)zones_->edgeCount();
        const auto &Z = zones_->zones();
        for (const auto &z : Z)
            rec.zones += z.valid ? 1 : 0;

        std::vector<FalconFrontier> fr;
        FalconCoveragePath cp;
        tsp::SolverOptions opts;
        {
            ScopedStage st(ctx.timer, "cp");
            fr = frontiers(ctx, previous);
            // Active zones: free zones holding frontier viewpoints, unknown zones the graph reaches.
            std::vector<int> active;
            for (const auto &f : fr)
                if (f.zone >= 0)
                    active.push_back(f.zone);
            for (std::size_t i = 0; i < Z.size(); ++i)
                if (Z[i].valid && Z[i].unknown && reach[i] >= 0.0)
                    active.push_back((int)i);
            std::sort(active.begin(), active.end());
            active.erase(std::unique(active.begin(), active.end()), active.end());
            rec.active = (int)active.size();
            if (!fr.empty() && !active.empty())
                cp = falconCoveragePath(falconCoverageMatrix(*zones_, paths, s, active, tourCfg_), active, opts);
            rec.cpLen = (int)cp.zones.size();
        }
        if (fr.empty())
            return PlanResult{};  // FALCON's FINISH: no coverable frontier left

        std::vector<int> seq;
        int nextCp = -1;
        {
            ScopedStage st(ctx.timer, "sop");
            std::size_t n = 0;
            seq = falconLocalOrder(*zones_, paths, s, fr, cp, tourCfg_, opts, nextCp, n);
            rec.sopNodes = (int)n;
        }
        PlanResult r;
        {
            ScopedStage st(ctx.timer, "refinement");
            if (seq.size() >= 2)
            {
                std::vector<FalconFrontier> chain;
                for (int i : seq)
                    chain.push_back(fr[i]);
                const Eigen::Vector3d end = nextCp >= 0 ? Z[nextCp].center : Eigen::Vector3d::Zero();
                FalconPathBudgets rb = budgets;
                rb.free = (std::size_t)refineExp_;
                FalconPaths refinePaths(ctx.checker, ctx.map, lim, rb);  // FUEL's 1 ms A* per DAG edge
                const Viewpoint vp =
                    falconRefine(refinePaths, s, chain, nextCp >= 0 ? &end : nullptr, ctx.blacklist, refineCfg_);
                r = finish(ctx, paths, *chain[0].cluster, vp);
                rec.mode = 2;
            }
            else if (seq.size() == 1)
            {
                r = finish(ctx, paths, *fr[seq[0]].cluster, fr[seq[0]].cluster->viewpoints[fr[seq[0]].view]);
                rec.mode = 1;
            }
            else
            {
                const int bi = greedyChoice(paths, lim, s, fr, nextCp >= 0 ? &Z[nextCp].center : nullptr);
                r = finish(ctx, paths, *fr[bi].cluster, fr[bi].cluster->viewpoints[fr[bi].view]);
                rec.mode = 0;
            }
        }
        rec.z1 = cp.zones.empty() ? -1 : cp.zones[0];
        rec.next = nextCp;
        rec.target = target_;
        rec.goal = r.goal;
        rec.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        records_.push_back(rec);
        return r;
    }

    void FalconPlanner::writeOutputs(const std::string &dir) const
    {
        writeFileAtomically(dir + "/falcon_iterations.csv", [&](std::ostream &f) { writeRecords(f); });
    }

    void FalconPlanner::writeRecords(std::ostream &f) const
    {
        f << "t,planner_ms,cells_relabelled,zones,edges,active_zones,cp_length,sop_nodes,mode,z1,next_cp,target,goal_x,goal_y,goal_z\n";
        for (const auto &r : records_)
            f << r.t << ',' << r.ms << ',' << r.cells << ',' << r.zones << ',' << r.edges << ',' << r.active << ','
              << r.cpLen << ',' << r.sopNodes << ',' << r.mode << ',' << r.z1 << ',' << r.next << ',' << r.target << ','
              << r.goal.x() << ',' << r.goal.y() << ',' << r.goal.z() << '\n';
    }
}  // namespace ompl_scope
