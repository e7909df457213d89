/* ompl_scope: SCOPE (skeleton graph, implicit unknown-region analysis, proximal planner,
   on-demand region-sequence planner). */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/regions/RegionAnalysis.h"
#include "ompl_scope/skeleton/FrontierAssignment.h"
#include "ompl_scope/skeleton/SkeletonGraph.h"

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace ompl_scope
{
    /** \brief t_init of the paper: time to turn velocity v onto the unit direction d0 at v_max, a_max. */
    double scopeInitTime(const Eigen::Vector3d &v, const Eigen::Vector3d &d0, double vMax, double aMax);

    /** \brief C_pos = L / v_max + t_init + sum_i t_vel,i + dz / v_z,max along polyline path (path[0]
        is the vehicle), with v0 its velocity; t_vel,i is t_init at turning point i for a vehicle
        arriving at v_max along the previous segment; dz sums |height changes|. */
    double scopePositionCost(const std::vector<Eigen::Vector3d> &path, const Eigen::Vector3d &v0, double vMax,
                             double aMax, double vzMax);

    /** \brief The part [first, last) of a skeleton route of n nodes (start node first, candidate node
        last) that the proximal planner costs and flies: leading nodes are skipped while the next one
        is seen from the vehicle (at most 3 skipped); with trim, the candidate node is dropped when
        the viewpoint is seen from the node before it (seesViewpoint(i)), and a last remaining node
        when the vehicle sees the viewpoint. */
    std::pair<std::size_t, std::size_t> scopeRouteSpan(std::size_t n,
                                                       const std::function<bool(std::size_t)> &seenFromVehicle,
                                                       const std::function<bool(std::size_t)> &seesViewpoint,
                                                       const std::function<bool()> &viewpointSeenFromVehicle,
                                                       bool trim);

    /** \brief scopeNextLegTimes() for viewpoint i alone, arrived at along the unit direction arrive. */
    double scopeNextLegTime(const std::vector<Eigen::Vector3d> &vp, std::size_t i, const Eigen::Vector3d &arrive,
                            double vMax, double aMax);

    /** \brief Second leg of a two-viewpoint sequence: for each viewpoint i, the time on to the nearest
        other one (straight line at vMax plus t_init for turning from the unit arrival direction
        arrive[i] flown at vMax); 0 when there is no other. */
    std::vector<double> scopeNextLegTimes(const std::vector<Eigen::Vector3d> &vp,
                                          const std::vector<Eigen::Vector3d> &arrive, double vMax, double aMax);

    /** \brief Shortest time from pts[from] on through every other point (any order, an open path):
        each leg at vMax along the straight line plus t_init for turning onto it, the first from the
        unit direction arrive, the later ones from the leg before. 0 when pts has one point. */
    double scopeOpenPathTime(const std::vector<Eigen::Vector3d> &pts, std::size_t from, const Eigen::Vector3d &arrive,
                             double vMax, double aMax, std::size_t *first = nullptr);

    /** \brief Algorithm 2: C_ij = min over node pairs of d_skel (C_0j from the vehicle's search gs),
        an open symmetric TSP from the vehicle (node 0), the tour's first region and its node nearest
        to the vehicle by d_skel. Returns (region index into regs, node id), or (-1, -1). */
    std::pair<int, int> regionSequenceTarget(const SkeletonGraph &graph, const GraphSearch &gs,
                                             const std::vector<std::vector<int>> &regs);

    /** \brief SCOPE (see ScopePlanner.md for parameters and their defaults). Each iteration: the
        skeleton graph is updated inside the AABB of the map change (inflated by the ESDF range), the
        frontier is assigned to nodes, the activated nodes are probed and clustered into regions;
        then the proximal planner picks the cheapest activated node within 2 hops of the start
        nodes (isolated regions first), or, only when it finds none, the region-sequence planner
        solves an open TSP over the regions and targets the first one.

        @par External documentation
        K. Li, S. Zheng, L. Xiu, Y. Sheng, X.-P. Zhang, D. Huang and X. Chen, SCOPE: Skeleton
        Graph-Based Computation-Efficient Framework for Autonomous UAV Exploration, IEEE Robotics
        and Automation Letters (to appear). */
    class ScopePlanner : public ExplorationPlanner
    {
    public:
        /** \brief Planner on si. */
        explicit ScopePlanner(const ompl::base::SpaceInformationPtr &si);
        ~ScopePlanner() override;

        /** \brief One iteration. */
        PlanResult plan(const PlanningContext &ctx) override;
        /** \brief Drops the graph, assignment, regions and targets. */
        void resetExploration() override;
        /** \brief SCOPE reads the ESDF. */
        bool needsEsdf() const override { return true; }
        /** \brief Writes skeleton.graphml. */
        void writeOutputs(const std::string &dir) const override;
        /** \brief The skeleton graph (both directions per edge, weights = lengths; tag = region + 1). */
        void getPlannerData(ompl::base::PlannerData &data) const override;

        /** \brief The graph of the current run (nullptr before the first iteration). */
        const SkeletonGraph *graph() const { return graph_.get(); }
        /** \brief Regions of the last iteration that made a choice (an iteration that keeps the
            committed goal skips the analysis; the next one takes in the changes since). */
        const RegionResult &regions() const { return regions_; }
        /** \brief Times the region-sequence planner ran in this run. */
        int rspRuns() const { return rspRuns_; }

        // Parameters (declared with declareParam; see ScopePlanner.md).
        /** \brief N: the distance field is downsampled N times for node detection. */
        void setDownsample(int n) { sk_.downsample = n; }
        /** \brief See setDownsample(). */
        int getDownsample() const { return sk_.downsample; }
        /** \brief d_thr: minimum distance between two skeleton nodes (m). */
        void setDThr(double v) { sk_.d_thr = v; }
        /** \brief See setDThr(). */
        double getDThr() const { return sk_.d_thr; }
        /** \brief d_conn: longest skeleton edge (m). */
        void setDConn(double v) { sk_.d_conn = v; }
        /** \brief See setDConn(). */
        double getDConn() const { return sk_.d_conn; }
        /** \brief θ_thr: smallest angle between a new edge and the node's other edges (deg). */
        void setThetaThr(double v) { sk_.theta_thr_deg = v; }
        /** \brief See setThetaThr(). */
        double getThetaThr() const { return sk_.theta_thr_deg; }
        /** \brief Nodes need at least this clearance (m). */
        void setMinClearance(double v) { sk_.min_clearance = v; }
        /** \brief See setMinClearance(). */
        double getMinClearance() const { return sk_.min_clearance; }
        /** \brief d_init: how far from its origin a probe may enter unknown space (m). */
        void setDInit(double v) { reg_.probe.d_init = v; }
        /** \brief See setDInit(). */
        double getDInit() const { return reg_.probe.d_init; }
        /** \brief D_max: deepest unknown a probe measures (m). */
        void setDMax(double v) { reg_.probe.D_max = v; }
        /** \brief See setDMax(). */
        double getDMax() const { return reg_.probe.D_max; }
        /** \brief D_prox: node pairs farther apart on the graph are never merged (m). */
        void setDProx(double v) { reg_.D_prox = v; }
        /** \brief See setDProx(). */
        double getDProx() const { return reg_.D_prox; }
        /** \brief N_thr: crossing probes that join two nodes into one region. */
        void setNThr(int v) { reg_.N_thr = v; }
        /** \brief See setNThr(). */
        int getNThr() const { return reg_.N_thr; }
        /** \brief T_size: regions with more nodes are split by k-means. */
        void setTSize(int v) { reg_.T_size = v; }
        /** \brief See setTSize(). */
        int getTSize() const { return reg_.T_size; }
        /** \brief α: weight of external connections in S_iso. */
        void setAlpha(double v) { reg_.alpha = v; }
        /** \brief See setAlpha(). */
        double getAlpha() const { return reg_.alpha; }
        /** \brief β: weight of the unknown depth in S_iso (1/m). */
        void setBeta(double v) { reg_.beta = v; }
        /** \brief See setBeta(). */
        double getBeta() const { return reg_.beta; }
        /** \brief S_iso above which a region is an isolated pocket to finish first. */
        void setIsoThreshold(double v) { isoThr_ = v; }
        /** \brief See setIsoThreshold(). */
        double getIsoThreshold() const { return isoThr_; }
        /** \brief k: start nodes are the k nearest visible nodes. */
        void setK(int v) { kStart_ = v; }
        /** \brief See setK(). */
        int getK() const { return kStart_; }
        /** \brief Start nodes lie within this distance (m). */
        void setStartRange(double v) { startRange_ = v; }
        /** \brief See setStartRange(). */
        double getStartRange() const { return startRange_; }
        /** \brief Frontier samples are assigned to nodes within this distance (m). */
        void setAssignRange(double v) { assignRange_ = v; }
        /** \brief See setAssignRange(). */
        double getAssignRange() const { return assignRange_; }
        /** \brief Cost cut of a candidate within 1 m of the current goal (goal stability). */
        void setSwitchMargin(double v) { switchMargin_ = v; }
        /** \brief See setSwitchMargin(). */
        double getSwitchMargin() const { return switchMargin_; }
        /** \brief Viewpoints closer than this to the vehicle are skipped (m). */
        void setMinGoalDistance(double v) { minGoalDist_ = v; }
        /** \brief See setMinGoalDistance(). */
        double getMinGoalDistance() const { return minGoalDist_; }
        /** \brief The goal the vehicle is closing in on stays a usable viewpoint inside
            min_goal_distance, so a replan before arrival does not leave it unvisited (false: it is
            skipped like any near viewpoint). */
        void setApproachGoal(bool v) { approachGoal_ = v; }
        /** \brief See setApproachGoal(). */
        bool getApproachGoal() const { return approachGoal_; }
        /** \brief Cost and fly the route the vehicle will take: skip leading skeleton nodes it sees
            past and the candidate node when the viewpoint is seen from the node before it (false:
            the whole node chain). */
        void setTrimRoute(bool v) { trimRoute_ = v; }
        /** \brief See setTrimRoute(). */
        bool getTrimRoute() const { return trimRoute_; }
        /** \brief Secondary targets turn the viewpoint's yaw towards the activated nodes one hop
            from the primary (the paper's III-C; false: the viewpoint's own yaw, most gain). */
        void setSecondaryYaw(bool v) { secondaryYaw_ = v; }
        /** \brief See setSecondaryYaw(). */
        bool getSecondaryYaw() const { return secondaryYaw_; }
        /** \brief A candidate's viewpoint: of those with at least (1 - tolerance) of the most gain
            its clusters offer, the quickest to reach in a straight line (0: the most gain, the paper's rule). */
        void setViewpointTolerance(double v) { viewpointTolerance_ = v; }
        /** \brief See setViewpointTolerance(). */
        double getViewpointTolerance() const { return viewpointTolerance_; }
        /** \brief The goal stands while its cluster, or the re-made cluster sharing the most of its
            cells (at least half of them), offers a viewpoint within this distance of the goal (m;
            0: while the cluster's id lives, which ends whenever its cells change). */
        void setCommitRadius(double r) { commitRadius_ = r; }
        /** \brief See setCommitRadius(). */
        double getCommitRadius() const { return commitRadius_; }
        /** \brief Weight of the flight after the candidate's viewpoint in the proximal cost: with
            sequence_length >= 2, the open path on through the other cheapest candidates, else the
            leg on to the nearest other candidate's viewpoint (0: the paper's one-step rule). */
        void setLookahead(double v) { lookahead_ = v; }
        /** \brief See setLookahead(). */
        double getLookahead() const { return lookahead_; }
        /** \brief Viewpoint sequence: with n >= 2, the n candidates of least C_pos are ordered as an
            open path and each is scored by its C_pos plus lookahead times the shortest path on
            through the other n - 1 (scopeOpenPathTime); the nearest-other rule of setLookahead()
            when below 2. */
        void setSequenceLength(int n) { sequenceLength_ = n; }
        /** \brief See setSequenceLength(). */
        int getSequenceLength() const { return sequenceLength_; }
        /** \brief Isolation priority (false: the "w/o PIR" ablation). */
        void setUsePir(bool v) { usePir_ = v; }
        /** \brief See setUsePir(). */
        bool getUsePir() const { return usePir_; }
        /** \brief Region-sequence planner (false: greedy, "w/o RSP"). */
        void setUseRsp(bool v) { useRsp_ = v; }
        /** \brief See setUseRsp(). */
        bool getUseRsp() const { return useRsp_; }
        /** \brief Proximal planner (false: the region-sequence planner every iteration, "w/o PP"). */
        void setUsePp(bool v) { usePp_ = v; }
        /** \brief See setUsePp(). */
        bool getUsePp() const { return usePp_; }
        /** \brief "skeleton", or "gvd" (the "w/o SG" ablation); throws on anything else. */
        void setGraph(std::string g);
        /** \brief See setGraph(). */
        std::string getGraph() const { return sk_.gvd ? "gvd" : "skeleton"; }

    private:
        struct Candidate
        {
            int node{-1};
            const FrontierCluster *cluster{nullptr};
            const Viewpoint *vp{nullptr};
            double cost{0.0};
            bool routed{false};                  // route holds route(): costed with trim_route
            std::vector<Eigen::Vector3d> route;  // skeleton nodes flown to vp (the flight hint)
            const Viewpoint *next{nullptr};      // the sequence's next viewpoint after vp, if any
        };
        void ensureGraph(const PlanningContext &ctx);
        void updateRegions(const PlanningContext &ctx, const std::vector<int> &activated);
        /** Drops the cached bounded searches whose source is within D_prox of a graph change. */
        void forgetSearchesNear(const std::vector<Eigen::Vector3d> &touched);
        // refine false: the most gain only (enough to know whether the node has a target).
        bool bestViewpoint(const PlanningContext &ctx, int node, Candidate &c, bool refine = true) const;
        std::vector<Eigen::Vector3d> nodePath(const GraphSearch &gs, int node) const;
        std::vector<Eigen::Vector3d> route(const PlanningContext &ctx, const GraphSearch &gs, const Candidate &c);
        bool proximal(const PlanningContext &ctx, const GraphSearch &gs, const std::vector<int> &hops,
                      const std::vector<int> &activated, Candidate &out);
        bool regionSequence(const PlanningContext &ctx, const GraphSearch &gs, const std::vector<int> &activated,
                            Candidate &out);
        bool nearGoal(const Candidate &c) const;  // within 1 m of the current goal: switch_margin applies
        std::size_t bestOfSequence(const PlanningContext &ctx, std::vector<Candidate> &cands,
                                   const std::vector<Eigen::Vector3d> &vps, const std::vector<Eigen::Vector3d> &arrive,
                                   const std::vector<std::size_t> &costed, std::size_t best) const;
        double refineYaw(const PlanningContext &ctx, const Candidate &c, const std::vector<int> &activated) const;
        PlanResult fallback(const PlanningContext &ctx);
        void commitTo(const FrontierCluster &c);                             // the goal's cluster
        const FrontierCluster *successor(const PlanningContext &ctx) const;  // its re-made successor
        PlanResult emit(const PlanningContext &ctx, const GraphSearch &gs, const Candidate &c,
                        const std::vector<int> &activated);

        SkeletonConfig sk_;
        RegionConfig reg_;
        double isoThr_{0.4};
        int kStart_{3};
        double startRange_{5.0};
        double assignRange_{5.0};
        double switchMargin_{0.25};
        double minGoalDist_{0.75};
        bool approachGoal_{true};
        bool usePir_{true}, useRsp_{true}, usePp_{true};
        bool trimRoute_{true};   // 10 seeds: octa_maze -11 s, darpa_tunnel -9 s with lookahead 0.5 (ScopePlanner.md)
        double lookahead_{1.0};  // with sequence_length 4: 20 seeds, faster on every scene (ScopePlanner.md)
        int sequenceLength_{4};
        bool secondaryYaw_{true};
        double viewpointTolerance_{0.2};  // faster on every EPEE scene (ScopePlanner.md)
        double commitRadius_{1.0};        // 25 paired runs on 6 scenes: -2.5 % mean, 16 faster (RESULTS.md)

        // Per iteration: the search start and which nodes are seen from it (segment checks are
        // the costly part of a route; candidates share their first nodes).
        Eigen::Vector3d routeStart_{0, 0, 0};
        std::map<int, bool> seenFromStart_;

        const Esdf *esdf_{nullptr};
        std::unique_ptr<DistanceSource> source_;
        std::unique_ptr<SkeletonGraph> graph_;
        std::unique_ptr<FrontierAssignment> assign_;
        RegionResult regions_;
        // Probes of the last analysis's nodes, ascending by node id: the centroid they were cast from.
        struct CachedProbes
        {
            int node;
            Eigen::Vector3d centroid;
            std::vector<Probe> probes;
        };
        std::vector<CachedProbes> probeCache_;
        IntersectionCache pairCache_;
        CellBox regionChanges_;        // map changes since the last region analysis
        SearchScratch searchScratch_;  // marks of the region analysis's bounded searches
        // Bounded searches by source node: its position and the nodes within D_prox with d_skel.
        std::map<int, std::pair<Eigen::Vector3d, std::vector<std::pair<int, double>>>> dskelCache_;
        int rspTarget_{-1};
        int rspRuns_{0};
        bool haveGoal_{false};
        int goalCluster_{-1};
        std::vector<std::size_t> goalCells_;  // the goal cluster's cells, sorted
        CellBox goalBox_;
        Eigen::Vector3d goal_{0, 0, 0};
        double goalYaw_{0.0};
    };
}  // namespace ompl_scope
