#include "ompl_scope/planners/racer/RacerPlanner.h"

#include "ompl_scope/planners/FrontierCost.h"
#include "ompl_scope/tsp/Solver.h"
#include "ompl_scope/util/AtomicFile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ompl_scope
{
    namespace
    {
        bool contains(const std::vector<int> &v, int x)
        {
            return std::find(v.begin(), v.end(), x) != v.end();
        }

        /** Shifts the entries of m that sel picks (i != j) by -min when that is negative. */
        template <typename Sel>
        void shiftNonNegative(tsp::CostMatrix &m, Sel sel)
        {
            double lo = 0.0;
            for (int i = 0; i < m.size(); ++i)
                for (int j = 0; j < m.size(); ++j)
                    if (i != j && sel(i, j))
                        lo = std::min(lo, m(i, j));
            for (int i = 0; i < m.size() && lo < 0; ++i)
                for (int j = 0; j < m.size(); ++j)
                    if (i != j && sel(i, j))
                        m(i, j) -= lo;
        }
    }  // namespace

    tsp::CostMatrix racerGridCosts(
        const RacerGrid &grid, const std::vector<int> &cells, const Eigen::Vector3d &from,
        const std::vector<int> &first, const std::vector<int> &second, const RacerTourCosts &c,
        const std::function<double(const Eigen::Vector3d &, const Eigen::Vector3d &)> &length)
    {
        const int n = (int)cells.size();
        const auto &G = grid.cells();
        tsp::CostMatrix m(n + 1, 0.0);
        for (int i = 0; i < n; ++i)
        {
            const Eigen::Vector3d &p = G[cells[i]].center;
            const double d = (p - from).norm();
            double cost = 1.5 * d + c.penalty;
            if (d < c.near)
            {
                const double L = length(from, p);
                cost = L >= 0.0 ? L : d + c.penalty;
            }
            if (contains(first, cells[i]))
                cost += c.consistency;
            m(0, i + 1) = cost;
        }
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
            {
                const int a = cells[i], b = cells[j];
                const double d = (G[a].center - G[b].center).norm();
                double cost = 1.5 * d + c.penalty;
                if (grid.neighbours(a, b))
                {
                    const double L = length(G[a].center, G[b].center);
                    cost = L >= 0.0 ? L : d + c.penalty;
                    if (grid.siblings(a, b))
                        cost += c.consistency;
                    if ((contains(first, a) && contains(second, b)) || (contains(first, b) && contains(second, a)))
                        cost += c.consistency;
                }
                m(i + 1, j + 1) = m(j + 1, i + 1) = cost;
            }
        shiftNonNegative(m, [](int i, int j) { return i == 0 && j > 0; });
        shiftNonNegative(m, [](int i, int j) { return i > 0 && j > 0; });
        return m;
    }

    void racerConsistentCells(const RacerGrid &grid, const std::vector<int> &last, const std::vector<int> &cur,
                              std::vector<int> &first, std::vector<int> &second)
    {
        first.clear();
        second.clear();
        if (last.empty())
            return;
        const auto &G = grid.cells();
        const int one = G[last[0]].parent;
        int two = -1;
        for (std::size_t i = 1; i < last.size() && two < 0; ++i)
            if (G[last[i]].parent != one)
                two = G[last[i]].parent;
        // The cells of cur that are the level-1 cell l or lie in it.
        auto cellsOf = [&](int l)
        {
            std::vector<int> out;
            if (contains(cur, l))
                return std::vector<int>{l};
            for (int id : cur)
                if (G[id].level == 2 && G[id].parent == l)
                    out.push_back(id);
            return out;
        };
        first = cellsOf(one);
        if (two < 0)
            return;
        (first.empty() ? first : second) = cellsOf(two);
    }

    RacerPlanner::RacerPlanner(const ompl::base::SpaceInformationPtr &si) : ExplorationPlanner(si, "racer")
    {
        // RACER's FSM (thresh_replan1..3): replan 0.2 s before the end, when a cluster is covered
        // (checked from 0.2 s after a replan) or every 1.5 s.
        replanPeriod_ = 0.2;
        replanBeforeEnd_ = 0.2;
        refine_.min_dist = 0.5;
        cost_.astar_step = 0.3;
        using P = RacerPlanner;
        declareParam<double>("grid_size", this, &P::setGridSize, &P::getGridSize, "1.0:0.5:20.0");
        declareParam<int>("min_free", this, &P::setMinFree, &P::getMinFree, "0:100:1000000");
        declareParam<int>("min_unknown", this, &P::setMinUnknown, &P::getMinUnknown, "0:100:1000000");
        declareParam<double>("consistent_cost", this, &P::setConsistentCost, &P::getConsistentCost, "-50.0:0.5:50.0");
        declareParam<double>("consistent_cost2", this, &P::setStraightPenalty, &P::getStraightPenalty, "0.0:0.5:50.0");
        declareParam<double>("near_radius", this, &P::setNearRadius, &P::getNearRadius, "0.0:0.5:50.0");
        declareFuelSettings(params());
    }

    RacerPlanner::~RacerPlanner() = default;

    void RacerPlanner::resetExploration()
    {
        grid_.reset();
        fis_.reset();
        gridTour_.clear();
        target_ = -1;
        lastReplan_ = -1e9;
        log_.clear();
    }

    /** Counters and choices of one full replan (racer_iterations.csv). */
    struct RacerPlanner::Record
    {
        int clusters{0}, skipped{0}, relevant{0}, level2{0}, tourLength{0}, first{-1}, inFirst{0}, mode{-1};
        std::size_t astar{0};
    };

    PlanResult RacerPlanner::plan(const PlanningContext &ctx)
    {
        bool due;
        {
            ScopedStage st(ctx.timer, "trigger");
            due = replanDue(ctx);
        }
        // The hgrid follows every change set, replan or not.
        {
            ScopedStage st(ctx.timer, "hgrid");
            if (!grid_)
                grid_ = std::make_unique<RacerGrid>(ctx.map, gridCfg_);
            else
                grid_->update(ctx.changes.changed);
        }
        if (!due)
            return PlanResult::keep();
        lastReplan_ = ctx.state.time;
        target_ = -1;
        return replan(ctx);
    }

    bool RacerPlanner::replanDue(const PlanningContext &ctx) const
    {
        if (target_ < 0 || ctx.remaining_s < getReplanBeforeEnd() || ctx.blacklist.contains(lastGoal_) ||
            ctx.state.time - lastReplan_ >= periodic_)
            return true;
        return fis_.anyCovered(ctx.frontier, ctx.changes.box, coveredFraction_);
    }

    double RacerPlanner::knownLength(const PlanningContext &ctx, FuelPathCost &cost, const Eigen::Vector3d &a,
                                     const Eigen::Vector3d &b) const
    {
        // Grid costs search only between ends free on the known map: a centre in unknown space
        // takes the fallback (no known-free path ends there).
        if (!ctx.checker.isFreeInGrid(a) || !ctx.checker.isFreeInGrid(b))
            return -1.0;
        const double L = cost.length(a, b);
        return L < cost_.unreachable ? L : -1.0;
    }

    double RacerPlanner::endCost(const PlanningContext &ctx, FuelPathCost &cost, const Eigen::Vector3d &a,
                                 const Eigen::Vector3d &b) const
    {
        // RACER's grid legs: the path length, or the distance plus consistent_cost2 without a path.
        // A known-free path cannot end at a b that is not free (a next cell's centre in unknown
        // space), so no search is run then; a may be anywhere (searches escape an invalid start).
        const double L = ctx.checker.isFreeInGrid(b) ? cost.length(a, b) : cost_.unreachable;
        return L < cost_.unreachable ? L : (b - a).norm() + tourCosts_.penalty;
    }

    PlanResult RacerPlanner::replan(const PlanningContext &ctx)
    {
        const VehicleState &s = ctx.state;
        cost_.setVehicle(ctx.problem.vehicle, costYawRate_);
        FuelPathCost cost(ctx.checker, cost_);
        {
            ScopedStage st(ctx.timer, "viewpoints");
            fis_.syncEntries(ctx.frontier, ctx.blacklist);
        }
        if (fis_.entries().empty())
            return PlanResult{};  // RACER's FINISH: no coverable frontier
        {
            ScopedStage st(ctx.timer, "cost_matrix");
            fis_.updateCosts(cost, ctx.workers);
        }
        // A goal the bounded A* cannot reach is confirmed by a full search (as FUEL's planner
        // does); a cluster out of reach is left out of this replan and the tours are made again.
        skip_.clear();
        Record rec;
        PlanResult r;
        while (true)
        {
            rec = Record();
            rec.skipped = (int)skip_.size();
            r = attempt(ctx, cost, rec);
            if (r.status != PlanResult::Status::Goal || !r.path.empty())
                break;
            FrontierCost exact(ctx.checker, ctx.problem.vehicle, FrontierCost::kUnbounded);
            if (exact.pathLength(s.position, r.goal).has_value())
                break;
            skip_.push_back(r.target);
            target_ = -1;
        }
        rec.astar = cost.searches();

        char line[320];
        const auto &stg = ctx.timer.stages();
        auto ms = [&](const char *k)
        {
            auto it = stg.find(k);
            return it == stg.end() ? 0.0 : it->second;
        };
        std::snprintf(line, sizeof line, "%.3f,%d,%d,%d,%d,%d,%d,%d,%d,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f",
                      s.time, rec.clusters, rec.skipped, rec.relevant, rec.level2, rec.tourLength, rec.first,
                      rec.inFirst, rec.mode, rec.astar, ms("trigger"), ms("hgrid"), ms("viewpoints"), ms("grid_cost"),
                      ms("grid_tsp"), ms("cost_matrix"), ms("tsp"), ms("refine"));
        log_.emplace_back(line);
        return r;
    }

    PlanResult RacerPlanner::attempt(const PlanningContext &ctx, FuelPathCost &cost, Record &rec)
    {
        const auto &E = fis_.entries();
        {
            ScopedStage st(ctx.timer, "viewpoints");
            std::vector<std::pair<int, Eigen::Vector3d>> means;
            for (const auto &e : E)
                if (!contains(skip_, e.id))
                    means.emplace_back(e.id, e.mean);
            grid_->setFrontiers(means);
            rec.clusters = (int)means.size();
        }
        if (rec.clusters == 0)
            return PlanResult{};
        const std::vector<int> tour = gridTour(ctx, cost, rec);
        gridTour_ = tour;

        // The clusters of the first cell (of its level-2 siblings on the tour when it is a quarter)
        // and the centre of the next level-1 cell the tour enters.
        const auto &G = grid_->cells();
        std::vector<int> ids, slots;
        Eigen::Vector3d next;
        bool haveNext = false;
        if (!tour.empty())
        {
            const int one = G[tour[0]].parent;
            for (int id : tour)
                if (id == tour[0] || (G[tour[0]].level == 2 && grid_->siblings(id, tour[0])))
                    ids.insert(ids.end(), G[id].frontiers.begin(), G[id].frontiers.end());
            for (std::size_t i = 1; i < tour.size() && !haveNext; ++i)
                if (G[tour[i]].parent != one)
                {
                    next = G[tour[i]].center;
                    haveNext = true;
                }
            rec.first = tour[0];
        }
        for (std::size_t k = 0; k < E.size(); ++k)
            if (contains(ids, E[k].id))
                slots.push_back((int)k);
        rec.inFirst = (int)slots.size();
        return choose(ctx, cost, slots, haveNext ? &next : nullptr, rec);
    }

    std::vector<int> RacerPlanner::gridTour(const PlanningContext &ctx, FuelPathCost &cost, Record &rec)
    {
        const std::vector<int> cells = grid_->relevantCells();
        for (const auto &c : grid_->cells())
            rec.level2 += c.active && c.level == 2 ? 1 : 0;
        rec.relevant = (int)cells.size();
        if (cells.empty())
            return {};
        tsp::CostMatrix m;
        {
            ScopedStage st(ctx.timer, "grid_cost");
            std::vector<int> first, second;
            racerConsistentCells(*grid_, gridTour_, cells, first, second);
            const auto length = [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
            { return knownLength(ctx, cost, a, b); };
            m = racerGridCosts(*grid_, cells, ctx.state.position, first, second, tourCosts_, length);
        }
        std::vector<int> tour;
        {
            ScopedStage st(ctx.timer, "grid_tsp");
            const tsp::Tour t = tsp::solveOpenPath(m, 0);
            for (std::size_t k = 1; k < t.order.size(); ++k)
                tour.push_back(cells[t.order[k] - 1]);
        }
        rec.tourLength = (int)tour.size();
        return tour;
    }

    std::vector<int> RacerPlanner::frontierTour(const PlanningContext &ctx, FuelPathCost &cost,
                                                const std::vector<int> &slots, const Eigen::Vector3d *next)
    {
        const VehicleState &s = ctx.state;
        const auto &E = fis_.entries();
        const int k = (int)slots.size(), n = k + 1 + (next ? 1 : 0);
        tsp::CostMatrix m(n, 0.0);
        {
            ScopedStage st(ctx.timer, "cost_matrix");
            for (int i = 0; i < k; ++i)
            {
                // FUEL's row 0: to the top viewpoint at least min_candidate_dist away.
                const Viewpoint *v = &E[slots[i]].views.front();
                for (const auto &w : E[slots[i]].views)
                    if ((w.position - s.position).norm() >= refine_.min_dist)
                    {
                        v = &w;
                        break;
                    }
                m(0, i + 1) = cost.full(s.position, s.velocity, s.yaw, v->position, v->yaw);
                for (int j = 0; j < k; ++j)
                    if (i != j)
                        m(i + 1, j + 1) = fis_.cost(slots[i], slots[j]);
            }
            if (next)
            {
                // The tour ends at the next cell: only the end returns to the start for free.
                const double big = 1e4;
                for (int i = 1; i <= k; ++i)
                {
                    m(i, 0) = big;
                    m(i, n - 1) = endCost(ctx, cost, E[slots[i - 1]].views.front().position, *next) / cost_.v_max;
                    m(n - 1, i) = big;
                }
                m(0, n - 1) = big;
                m(n - 1, 0) = 0.0;
            }
        }
        std::vector<int> order;
        {
            ScopedStage st(ctx.timer, "tsp");
            const tsp::Tour t = next ? tsp::solveTour(m) : tsp::solveOpenPath(m, 0);
            for (int node : t.order)
                if (node > 0 && node <= k)
                    order.push_back(slots[node - 1]);
        }
        return order;
    }

    PlanResult RacerPlanner::choose(const PlanningContext &ctx, FuelPathCost &cost, const std::vector<int> &slots,
                                    const Eigen::Vector3d *next, Record &rec)
    {
        const VehicleState &s = ctx.state;
        const auto &E = fis_.entries();
        if (slots.empty())
        {
            // The first cell holds no frontier (relevant for its unknown voxels): the cluster
            // closest to its centre, at its top viewpoint (RACER).
            ScopedStage st(ctx.timer, "refine");
            rec.mode = 0;
            const Eigen::Vector3d c = rec.first >= 0 ? grid_->cells()[rec.first].center : s.position;
            std::size_t best = 0;
            double bestCost = 1e18;
            for (std::size_t k = 0; k < E.size(); ++k)
            {
                if (contains(skip_, E[k].id))
                    continue;
                const double d = endCost(ctx, cost, c, E[k].mean);
                if (d < bestCost)
                {
                    bestCost = d;
                    best = k;
                }
            }
            return goal(ctx, cost, best, E[best].views.front());
        }
        std::vector<int> order = slots;
        if (slots.size() >= 2)
            order = frontierTour(ctx, cost, slots, next);
        ScopedStage st(ctx.timer, "refine");
        std::vector<const std::vector<Viewpoint> *> views;
        for (int k : order)
            views.push_back(&E[k].views);
        // One cluster: its best viewpoint counting the leg on to the next cell (RACER); more:
        // FUEL's refinement over the frontier tour, which already ends towards the next cell.
        rec.mode = slots.size() == 1 ? 1 : 2;
        FuelRefineEnd end;
        if (slots.size() == 1 && next)
            end = [&](const Viewpoint &v) { return endCost(ctx, cost, v.position, *next) / cost_.v_max; };
        const FuelRefined fr = fuelRefine(s, cost, views, refine_, end);
        return goal(ctx, cost, (std::size_t)order.front(), fr.views.front());
    }

    PlanResult RacerPlanner::goal(const PlanningContext &ctx, FuelPathCost &cost, std::size_t slot, const Viewpoint &vp)
    {
        target_ = fis_.entries()[slot].id;
        PlanResult r = PlanResult::makeGoal(vp.position, vp.yaw, target_);
        Waypoints path;
        if (cost.length(ctx.state.position, vp.position, &path) < cost_.unreachable)
            r.path = std::move(path);
        lastGoal_ = r.goal;
        return r;
    }

    void RacerPlanner::writeOutputs(const std::string &dir) const
    {
        writeFileAtomically(
            dir + "/" + getName() + "_iterations.csv",
            [&](std::ostream &os)
            {
                os << "t,clusters,skipped,relevant_cells,level2_cells,grid_tour,first_cell,first_clusters,mode,"
                      "astar,trigger_ms,hgrid_ms,viewpoints_ms,grid_cost_ms,grid_tsp_ms,"
                      "cost_matrix_ms,tsp_ms,refine_ms\n";
                for (const auto &l : log_)
                    os << l << '\n';
            });
    }
}  // namespace ompl_scope
