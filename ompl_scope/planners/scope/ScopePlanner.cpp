#include "ompl_scope/planners/scope/ScopePlanner.h"

#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/util/AtomicFile.h"

#include <ompl/base/PlannerData.h>

#include <algorithm>
#include <cmath>

namespace ob = ompl::base;

namespace ompl_scope
{
    ScopePlanner::ScopePlanner(const ob::SpaceInformationPtr &si) : ExplorationPlanner(si, "scope")
    {
        // The paper's proximal planner runs at high rate: replan often, keep the goal stable.
        replanPeriod_ = 0.25;
        declareParam<int>("downsample", this, &ScopePlanner::setDownsample, &ScopePlanner::getDownsample, "1:1:6");
        declareParam<double>("d_thr", this, &ScopePlanner::setDThr, &ScopePlanner::getDThr, "0.2:0.1:5.0");
        declareParam<double>("d_conn", this, &ScopePlanner::setDConn, &ScopePlanner::getDConn, "0.5:0.1:10.0");
        declareParam<double>("theta_thr", this, &ScopePlanner::setThetaThr, &ScopePlanner::getThetaThr, "0.0:1.0:90.0");
        declareParam<double>("min_clearance", this, &ScopePlanner::setMinClearance, &ScopePlanner::getMinClearance,
                             "0.1:0.05:2.0");
        declareParam<double>("d_init", this, &ScopePlanner::setDInit, &ScopePlanner::getDInit, "0.1:0.1:5.0");
        declareParam<double>("d_max", this, &ScopePlanner::setDMax, &ScopePlanner::getDMax, "0.5:0.5:20.0");
        declareParam<double>("d_prox", this, &ScopePlanner::setDProx, &ScopePlanner::getDProx, "0.5:0.5:30.0");
        declareParam<int>("n_thr", this, &ScopePlanner::setNThr, &ScopePlanner::getNThr, "1:1:64");
        declareParam<int>("t_size", this, &ScopePlanner::setTSize, &ScopePlanner::getTSize, "1:1:100");
        declareParam<double>("alpha", this, &ScopePlanner::setAlpha, &ScopePlanner::getAlpha, "0.0:0.05:10.0");
        declareParam<double>("beta", this, &ScopePlanner::setBeta, &ScopePlanner::getBeta, "0.0:0.01:10.0");
        declareParam<double>("iso_threshold", this, &ScopePlanner::setIsoThreshold, &ScopePlanner::getIsoThreshold,
                             "0.0:0.05:1.0");
        declareParam<int>("k", this, &ScopePlanner::setK, &ScopePlanner::getK, "1:1:20");
        declareParam<double>("start_range", this, &ScopePlanner::setStartRange, &ScopePlanner::getStartRange,
                             "0.5:0.5:20.0");
        declareParam<double>("assign_range", this, &ScopePlanner::setAssignRange, &ScopePlanner::getAssignRange,
                             "0.5:0.5:20.0");
        declareParam<double>("switch_margin", this, &ScopePlanner::setSwitchMargin, &ScopePlanner::getSwitchMargin,
                             "0.0:0.05:0.9");
        declareParam<double>("min_goal_distance", this, &ScopePlanner::setMinGoalDistance,
                             &ScopePlanner::getMinGoalDistance, "0.0:0.05:3.0");
        declareParam<bool>("approach_goal", this, &ScopePlanner::setApproachGoal, &ScopePlanner::getApproachGoal,
                           "0,1");
        declareParam<bool>("trim_route", this, &ScopePlanner::setTrimRoute, &ScopePlanner::getTrimRoute, "0,1");
        declareParam<bool>("secondary_yaw", this, &ScopePlanner::setSecondaryYaw, &ScopePlanner::getSecondaryYaw,
                           "0,1");
        declareParam<double>("viewpoint_tolerance", this, &ScopePlanner::setViewpointTolerance,
                             &ScopePlanner::getViewpointTolerance, "0.0:0.05:0.9");
        declareParam<double>("commit_radius", this, &ScopePlanner::setCommitRadius, &ScopePlanner::getCommitRadius,
                             "0.0:0.25:3.0");
        declareParam<double>("lookahead", this, &ScopePlanner::setLookahead, &ScopePlanner::getLookahead,
                             "0.0:0.25:4.0");
        declareParam<int>("sequence_length", this, &ScopePlanner::setSequenceLength, &ScopePlanner::getSequenceLength,
                          "0:1:7");
        declareParam<bool>("use_pir", this, &ScopePlanner::setUsePir, &ScopePlanner::getUsePir, "0,1");
        declareParam<bool>("use_rsp", this, &ScopePlanner::setUseRsp, &ScopePlanner::getUseRsp, "0,1");
        declareParam<bool>("use_pp", this, &ScopePlanner::setUsePp, &ScopePlanner::getUsePp, "0,1");
        declareParam<std::string>("graph", this, &ScopePlanner::setGraph, &ScopePlanner::getGraph, "skeleton,gvd");
    }

    ScopePlanner::~ScopePlanner() = default;

    void ScopePlanner::setGraph(std::string g)
    {
        if (g != "skeleton" && g != "gvd")
            throw ompl::Exception("scope", "graph must be 'skeleton' or 'gvd', not '" + g + "'");
        sk_.gvd = g == "gvd";
    }

    void ScopePlanner::resetExploration()
    {
        graph_.reset();
        assign_.reset();
        source_.reset();
        esdf_ = nullptr;
        regions_ = RegionResult();
        probeCache_.clear();
        pairCache_.clear();
        regionChanges_ = CellBox();
        dskelCache_.clear();
        rspTarget_ = -1;
        rspRuns_ = 0;
        haveGoal_ = false;
        goalCluster_ = -1;
        goalCells_.clear();
    }

    void ScopePlanner::commitTo(const FrontierCluster &c)
    {
        goalCluster_ = c.id;
        goalCells_ = c.cells;
        std::sort(goalCells_.begin(), goalCells_.end());
        goalBox_ = c.box;
    }

    const FrontierCluster *ScopePlanner::successor(const PlanningContext &ctx) const
    {
        // The frontier stage re-makes a cluster (new id) whenever its cells change, which it does
        // while the vehicle closes in. The re-made cluster sharing the most cells with the goal's
        // carries the commitment on while it holds at least half the cells the goal was chosen for
        // (most of them still unseen) and offers a view within commit_radius of the goal.
        if (commitRadius_ <= 0.0 || goalCells_.empty())
            return nullptr;
        const FrontierCluster *best = nullptr;
        std::size_t most = 0;
        for (const FrontierCluster &c : ctx.frontier.clusters())
        {
            if ((c.box.max.array() < goalBox_.min.array()).any() || (c.box.min.array() > goalBox_.max.array()).any())
                continue;
            std::size_t shared = 0;
            for (std::size_t i : c.cells)
                shared += std::binary_search(goalCells_.begin(), goalCells_.end(), i);
            if (shared > most)
            {
                most = shared;
                best = &c;
            }
        }
        if (best == nullptr || 2 * most < goalCells_.size())
            return nullptr;
        for (const Viewpoint &vp : best->viewpoints)
            if ((vp.position - goal_).norm() <= commitRadius_ && !ctx.blacklist.contains(vp.position))
                return best;
        return nullptr;
    }

    void ScopePlanner::ensureGraph(const PlanningContext &ctx)
    {
        if (graph_ && esdf_ == ctx.esdf)
            return;
        esdf_ = ctx.esdf;
        source_ = std::make_unique<EsdfDistanceSource>(*ctx.esdf, ctx.map.geometry());
        SkeletonConfig c = sk_;
        // Nodes where the vehicle may fly: inside the task box's heights.
        c.z_min = ctx.problem.task_box.min.z();
        c.z_max = ctx.problem.task_box.max.z();
        c.min_clearance = std::max(c.min_clearance, ctx.problem.vehicle.radius + ctx.map.geometry().res);
        // Edge tests run inside plan(), where the ESDF holds the map's state: it certifies most
        // of a segment free without reading its cells.
        const MapValidityChecker *checker = &ctx.checker;
        const Esdf *field = ctx.esdf;
        graph_ = std::make_unique<SkeletonGraph>(
            *source_,
            [checker, field](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
            { return checker->segmentFreeInGrid(a, b, *field); },
            c);
        assign_ = std::make_unique<FrontierAssignment>(ctx.map, assignRange_);
        probeCache_.clear();
        dskelCache_.clear();
    }

    void ScopePlanner::updateRegions(const PlanningContext &ctx, const std::vector<int> &activated)
    {
        const GridGeometry &g = ctx.map.geometry();
        // Every change since the last analysis (the commitment's keep answers skip it).
        Box3 changed{g.center(regionChanges_.min), g.center(regionChanges_.max)};
        const double reach = reg_.probe.d_init + reg_.probe.D_max + g.res;
        std::vector<RegionInput> in;
        in.reserve(activated.size());
        auto it = probeCache_.begin();  // activated and the cache ascend: one walk finds every node
        for (int id : activated)
        {
            RegionInput r;
            r.node = id;
            r.centroid = assign_->nodes()[id].centroid();
            while (it != probeCache_.end() && it->node < id)
                ++it;
            const Eigen::Vector3d lo = r.centroid - Eigen::Vector3d(reach, reach, reg_.probe.layer_reach + g.res);
            const Eigen::Vector3d hi = r.centroid + Eigen::Vector3d(reach, reach, reg_.probe.layer_reach + g.res);
            const bool touched = !regionChanges_.empty() && (hi.array() >= changed.min.array()).all() &&
                                 (lo.array() <= changed.max.array()).all();
            // Probes only change when the map in their reach or their origin changed.
            if (it != probeCache_.end() && it->node == id && !touched && (it->centroid - r.centroid).norm() < 1e-6)
            {
                r.probes = std::move(it->probes);  // the cache is rebuilt from in below
                r.fresh = false;
            }
            else
                r.probes = castProbes(ctx.map, ctx.problem.task_box, r.centroid, reg_.probe);
            in.push_back(std::move(r));
        }
        // d_skel between activated nodes, from Dijkstra searches bounded by D_prox (one per source,
        // each costing the few nodes within D_prox, not the graph's size), kept while the graph
        // within D_prox of the source stands (forgetSearchesNear).
        // The pairs come in (i, j) order: the last source's search is at hand for the next pairs.
        int lastSource = -1;
        const std::vector<std::pair<int, double>> *lastNear = nullptr;
        auto dskel = [&](int a, int b)
        {
            if (a != lastSource)
            {
                auto it = dskelCache_.find(a);
                if (it == dskelCache_.end())
                    it = dskelCache_
                             .emplace(a, std::make_pair(graph_->nodes()[a].position,
                                                        graph_->boundedSearch(a, reg_.D_prox, searchScratch_)))
                             .first;
                lastSource = a;
                lastNear = &it->second.second;
            }
            const auto &near = *lastNear;
            const auto at = std::lower_bound(near.begin(), near.end(), std::make_pair(b, -SkeletonGraph::kInf));
            return at != near.end() && at->first == b ? at->second : SkeletonGraph::kInf;
        };
        regions_ = analyzeRegions(in, dskel, reg_, &pairCache_);
        regionChanges_ = CellBox();
        // The probes move into the cache, in the ascending order of activated.
        probeCache_.clear();
        for (RegionInput &r : in)
            probeCache_.push_back(CachedProbes{r.node, r.centroid, std::move(r.probes)});
    }

    void ScopePlanner::forgetSearchesNear(const std::vector<Eigen::Vector3d> &touched)
    {
        // A path no longer than D_prox stays within D_prox of its source: a search whose ball
        // holds no change is still exact.
        if (touched.empty())
            return;
        Eigen::Vector3d lo = touched.front(), hi = touched.front();
        for (const Eigen::Vector3d &t : touched)
        {
            lo = lo.cwiseMin(t);
            hi = hi.cwiseMax(t);
        }
        const double r = reg_.D_prox + 1e-6, r2 = r * r;
        for (auto it = dskelCache_.begin(); it != dskelCache_.end();)
        {
            const Eigen::Vector3d &p = it->second.first;
            bool hit = false;
            if ((p.array() >= lo.array() - r).all() && (p.array() <= hi.array() + r).all())
                for (const Eigen::Vector3d &t : touched)
                    if ((t - p).squaredNorm() <= r2)
                    {
                        hit = true;
                        break;
                    }
            it = hit ? dskelCache_.erase(it) : std::next(it);
        }
    }

    PlanResult ScopePlanner::plan(const PlanningContext &ctx)
    {
        if (ctx.esdf == nullptr)
            throw ompl::Exception("scope", "needs the ESDF (needsEsdf() is true but the context has none)");
        std::vector<int> activated;
        {
            ScopedStage st(ctx.timer, "skeleton");
            ensureGraph(ctx);
            if (sk_.gvd)
                graph_->rebuild();  // "w/o SG": the Voronoi graph is rebuilt over the whole map
            else if (!ctx.changes.box.empty())
            {
                // The ESDF changes up to its saturation distance beyond the changed cells.
                const GridGeometry &g = ctx.map.geometry();
                const int m = (int)std::ceil(ctx.esdf->maxDistance() / g.res) + 1;
                // Edges only break where a cell changed, within the vehicle radius of the segment.
                const int r = (int)std::ceil(ctx.problem.vehicle.radius / g.res) + 1;
                graph_->update(ctx.changes.box.inflated(Cell::Constant(m)).clipped(g),
                               ctx.changes.box.inflated(Cell::Constant(r)).clipped(g));
                forgetSearchesNear(graph_->touched());
            }
            if (sk_.gvd)
                dskelCache_.clear();
        }
        {
            ScopedStage st(ctx.timer, "assign");
            assign_->update(*graph_, ctx.frontier);
        }
        {
            ScopedStage st(ctx.timer, "node_viewpoints");
            for (int id : assign_->activatedIds())
            {
                Candidate c;  // only whether one exists: the tolerance pass is the proximal stage's
                if (bestViewpoint(ctx, id, c, false))
                    activated.push_back(id);
            }
        }
        regionChanges_.extend(ctx.changes.box);
        // Commitment: fly on while the target cluster lives. A frontier that cannot be cleared keeps its cells, so the
        // vehicle arrives and the frontier stage can retire it; switching targets before arrival
        // would circle such frontier forever.
        if (haveGoal_ && goalCluster_ >= 0 && ctx.remaining_s > getReplanBeforeEnd() && !ctx.blacklist.contains(goal_))
        {
            const FrontierCluster *cur = ctx.frontier.find(goalCluster_);
            if (cur == nullptr)
                cur = successor(ctx);
            if (cur != nullptr && !cur->viewpoints.empty())
            {
                goalCluster_ = cur->id;  // the goal's own cells stay the reference
                return PlanResult::keep(goalCluster_);
            }
        }
        {
            // Only a new choice reads the regions, so a keep answer leaves them to the next one.
            ScopedStage st(ctx.timer, "regions");
            updateRegions(ctx, activated);
        }
        if (activated.empty())
            return fallback(ctx);

        GraphSearch gs;
        std::vector<int> hops;
        std::vector<std::pair<int, double>> sources;
        Candidate best;
        bool found = false;
        {
            ScopedStage st(ctx.timer, "pp");
            // k nearest nodes within sensing range that the vehicle sees are the start points.
            const Eigen::Vector3d p =
                ctx.checker.searchStart(ctx.state.position).value_or(ctx.checker.snapToCell(ctx.state.position));
            routeStart_ = p;
            seenFromStart_.clear();
            std::vector<int> startIds;
            const std::vector<int> near = graph_->within(p, startRange_);
            for (int id : near)
            {
                if ((int)sources.size() >= kStart_)
                    break;
                if (ctx.checker.segmentFreeInGrid(p, graph_->nodes()[id].position, *ctx.esdf))
                {
                    sources.emplace_back(id, (graph_->nodes()[id].position - p).norm());
                    startIds.push_back(id);
                }
            }
            if (sources.empty() && !near.empty())
            {
                sources.emplace_back(near.front(), (graph_->nodes()[near.front()].position - p).norm());
                startIds.push_back(near.front());
            }
            if (sources.empty())
            {
                const std::vector<int> far = graph_->within(p, 4.0 * startRange_);
                if (far.empty())
                    return fallback(ctx);
                sources.emplace_back(far.front(), (graph_->nodes()[far.front()].position - p).norm());
                startIds.push_back(far.front());
            }
            hops = graph_->hopsFrom(startIds, 3);
            if (usePp_)
            {
                // The proximal planner reads the graph distances and paths of its candidates (the
                // activated nodes within h_skel < 3) only: the search stops once they are settled.
                std::vector<int> candidates;
                for (int id : activated)
                    if (hops[id] >= 0 && hops[id] < 3)
                        candidates.push_back(id);
                gs = graph_->searchUntilSettled(sources, candidates);
                found = proximal(ctx, gs, hops, activated, best);
            }
        }
        // The region-sequence planner and its standing target read every node's distance.
        if (!found)
            gs = graph_->search(sources);
        if (found)
            rspTarget_ = -1;
        else if (usePp_ && useRsp_ && rspTarget_ >= 0 && rspTarget_ < (int)gs.dist.size() &&
                 gs.dist[rspTarget_] < SkeletonGraph::kInf && bestViewpoint(ctx, rspTarget_, best))
            found = true;  // on demand: the region-sequence target stands until it is explored
        if (!found)
        {
            ScopedStage st(ctx.timer, "rsp");
            found = regionSequence(ctx, gs, activated, best);
        }
        if (!found)
            return fallback(ctx);
        return emit(ctx, gs, best, activated);
    }

    void ScopePlanner::writeOutputs(const std::string &dir) const
    {
        if (!graph_)
            return;
        std::vector<int> act(graph_->nodes().size(), 0), reg(graph_->nodes().size(), -1);
        for (int id = 0; id < (int)act.size(); ++id)
            act[id] = assign_ && assign_->activated(id) ? 1 : 0;
        for (const auto &kv : regions_.regionOf)
            if (kv.first < (int)reg.size())
                reg[kv.first] = kv.second;
        writeFileAtomically(dir + "/skeleton.graphml", [&](std::ostream &out) { graph_->writeGraphML(out, act, reg); });
    }

    void ScopePlanner::getPlannerData(ob::PlannerData &data) const
    {
        ob::Planner::getPlannerData(data);
        if (!graph_)
            return;
        std::vector<ob::State *> states;
        std::map<int, unsigned int> vid;
        for (int id = 0; id < (int)graph_->nodes().size(); ++id)
        {
            const SkeletonNode &n = graph_->nodes()[id];
            if (!n.alive)
                continue;
            states.push_back(si_->allocState());
            setState(states.back(), n.position, 0.0);
            auto r = regions_.regionOf.find(id);
            vid[id] =
                data.addVertex(ob::PlannerDataVertex(states.back(), r == regions_.regionOf.end() ? 0 : r->second + 1));
        }
        for (const auto &kv : vid)
            for (int j : graph_->nodes()[kv.first].adj)
                data.addEdge(kv.second, vid.at(j), ob::PlannerDataEdge(),
                             ob::Cost((graph_->nodes()[kv.first].position - graph_->nodes()[j].position).norm()));
        data.decoupleFromPlanner();
        for (ob::State *s : states)
            si_->freeState(s);
    }
}  // namespace ompl_scope
