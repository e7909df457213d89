/* ompl_scope: the known-map oracle, the reference time T_oracle of the benchmark. */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace ompl_scope
{
    /** \brief A planner that is given the true map (PlanningContext::truth). On its first
        iteration it builds a tour in five steps: (1) the truth cells with the vehicle's clearance;
        (2) a lattice over the task box's clearance space, 26-connected by truth-free segments;
        (3) candidate views: a coarse copy of the depth camera cast from every reachable lattice
        viewpoint and yaw, recording the task box's blocks (2^3 voxels, 4^3 in large task boxes)
        each view sees; (4) greedy set cover of the observable blocks up to cover_fraction;
        (5) an open TSP path from the start through the chosen views (costs: max(lattice distance
        / v_max, yaw change / yaw rate)). It then flies the tour with the same trajectory stage and
        limits as every planner: each iteration sends the longest prefix of the truth path to the
        next viewpoint that is valid in the known map (the trajectory stage only accepts known free
        space), facing along the path. A viewpoint is done when it is reached or its blocks are
        known. Like every planner it skips what the simulator's blacklist holds (goals the
        trajectory stage failed, places the livelock guard marked) and leaves a viewpoint it cannot
        get nearer to; such viewpoints are tried once more after the tour. Where no known free way
        leads on (a climb into space above the camera's field of view), it asks the trajectory stage
        for a search to the farthest known-valid node ahead, or backs off to a node from which the
        camera sees the blocked way. A hovering vehicle from which no search can start (its sphere
        touching a cell one radius away) steps 2 cm clear, or turns in place, before
        it leaves any viewpoint. Deterministic; a
        heuristic reference, not a bound.

        @par External documentation
        The greedy set cover is the classic ln(n)-approximation: V. Chvatal, A greedy heuristic for
        the set-covering problem, Mathematics of Operations Research 4(3):233-235, 1979. */
    class OraclePlanner : public ExplorationPlanner
    {
    public:
        /** \brief Planner on si. */
        explicit OraclePlanner(const ompl::base::SpaceInformationPtr &si);
        /** \brief One iteration (builds the tour on the first). */
        PlanResult plan(const PlanningContext &ctx) override;
        /** \brief Forgets the tour. */
        void resetExploration() override;

        /** \brief Spacing of candidate viewpoints (m); the path lattice is twice as fine. */
        void setViewpointSpacing(double s) { spacing_ = s; }
        /** \brief Spacing of candidate viewpoints (m). */
        double getViewpointSpacing() const { return spacing_; }
        /** \brief Yaws tried per candidate position. */
        void setYawCount(int n) { yaws_ = n; }
        /** \brief Yaws tried per candidate position. */
        int getYawCount() const { return yaws_; }
        /** \brief Stop the set cover at this fraction of the observable blocks. */
        void setCoverFraction(double f) { coverFraction_ = f; }
        /** \brief Stop the set cover at this fraction of the observable blocks. */
        double getCoverFraction() const { return coverFraction_; }
        /** \brief Viewpoints that add fewer new blocks are not taken. */
        void setMinGain(int n) { minGain_ = n; }
        /** \brief Viewpoints that add fewer new blocks are not taken. */
        int getMinGain() const { return minGain_; }
        /** \brief Extra clearance over the vehicle radius on the truth (m). */
        void setMargin(double m) { margin_ = m; }
        /** \brief Extra clearance over the vehicle radius on the truth (m). */
        double getMargin() const { return margin_; }
        /** \brief Viewpoints of the tour as planned (after the first iteration). */
        std::size_t tourSize() const { return planned_; }
        /** \brief Viewpoints left because they could not be reached (after a run). */
        std::size_t abandonedCount() const { return abandoned_; }

    private:
        struct Viewpoint
        {
            Eigen::Vector3d p;
            double yaw;
            int node;
            std::vector<std::uint32_t> blocks;  // blocks it was chosen for
        };
        struct Candidate
        {
            int node;
            double yaw;
            std::size_t gain;                   // blocks it sees
            bool cached;                        // blocks holds what it sees (or has left to add)
            std::vector<std::uint32_t> blocks;  // kept while the cache's budget lasts
        };
        struct Lattice
        {
            Eigen::Vector3i lo, dim;
            std::vector<int> id;               // lattice index -> node (-1: not free)
            std::vector<Eigen::Vector3i> ijk;  // node -> lattice coordinates
        };

        // Tour construction (OracleTour.cpp), in the order build() runs them.
        void build(const PlanningContext &ctx);
        void buildSafe(const TruthGrid &truth);
        Lattice buildLattice(const PlanningContext &ctx);
        std::vector<Candidate> candidateViews(const PlanningContext &ctx, const Lattice &lat,
                                              const std::vector<double> &distStart, std::size_t &observable) const;
        std::vector<Viewpoint> coverBlocks(const PlanningContext &ctx, std::vector<Candidate> &cands,
                                           std::size_t observable) const;
        void orderTour(const PlanningContext &ctx, std::vector<Viewpoint> vps, const std::vector<double> &distStart);
        void shortestPaths(int src, std::vector<double> &dist, std::vector<int> *pred) const;
        int blockEdge(const PlanningContext &ctx) const;

        // Flight (OraclePlanner.cpp).
        bool truthFree(const TruthGrid &truth, const Eigen::Vector3d &p) const;
        bool truthSegment(const TruthGrid &truth, const Eigen::Vector3d &a, const Eigen::Vector3d &b) const;
        bool done(const PlanningContext &ctx, const Viewpoint &v) const;
        int nearestNode(const PlanningContext &ctx, const Eigen::Vector3d &p) const;
        std::vector<Eigen::Vector3d> knownPrefix(const PlanningContext &ctx, const std::vector<Eigen::Vector3d> &path,
                                                 bool &whole) const;
        int detourNode(const PlanningContext &ctx, const std::vector<Eigen::Vector3d> &path, int n0) const;
        int lookoutNode(const PlanningContext &ctx, const Eigen::Vector3d &b) const;
        std::optional<PlanResult> unstick(const PlanningContext &ctx);
        Eigen::Vector3d escapeStep(const PlanningContext &ctx, const Eigen::Vector3d &pos) const;
        void leave(bool retry);

        double spacing_{1.0};
        int yaws_{4};
        double coverFraction_{0.99};
        int minGain_{4};
        double margin_{0.1};
        double radius_{0.3};
        bool built_{false};
        std::vector<bool> safe_;  // truth cells whose centre has radius_ clearance (a bit each: scenes grow)
        std::vector<Eigen::Vector3d> nodes_;
        std::vector<std::vector<std::pair<int, float>>> adj_;
        std::vector<Viewpoint> tour_;
        std::vector<Viewpoint> retry_;  // left unreached, tried once more after the tour
        bool retrying_{false};
        std::size_t next_{0};
        std::vector<int> pred_;  // shortest-path tree towards tour_[predFor_]
        std::size_t predFor_{(std::size_t)-1};
        Eigen::Vector3d stallAt_{0, 0, 0};
        std::size_t stallTarget_{(std::size_t)-1};
        int stall_{0};
        Eigen::Vector3d turnAt_{Eigen::Vector3d::Constant(1e300)};  // where the vehicle turns in place
        int turns_{0};                                              // turns in place there so far
        std::size_t abandoned_{0};
        std::size_t planned_{0};
    };
}  // namespace ompl_scope
