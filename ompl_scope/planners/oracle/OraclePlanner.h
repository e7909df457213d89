/* ompl_scope: the known-map oracle, the reference time T_oracle of the benchmark. */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"

#include <cstdint>
#include <vector>

namespace ompl_scope
{
    /** \brief A planner that is given the true map (PlanningContext::truth). On its first
        iteration it lays a lattice over the task box's truth-free space reachable from the start,
        casts a coarse copy of the depth camera from every lattice viewpoint and yaw, picks
        viewpoints by greedy set cover of the task box's observable voxels (in blocks of 2^3
        voxels) up to cover_fraction, and orders them by an open TSP path from the start (costs:
        max(lattice distance / v_max, yaw change / yaw rate)). It then flies the tour with the
        same trajectory stage and limits as every planner: each iteration sends the longest prefix
        of the truth path to the next viewpoint that is valid in the known map (the trajectory
        stage only accepts known free space), facing along the path. A viewpoint is done when it
        is reached or its blocks are known. Deterministic; a heuristic reference, not a bound. */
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
        /** \brief Viewpoints of the tour, in order (after the first iteration). */
        std::size_t tourSize() const { return tour_.size(); }

    private:
        struct Viewpoint
        {
            Eigen::Vector3d p;
            double yaw;
            int node;
            std::vector<std::uint32_t> blocks;  // blocks it was chosen for
            std::vector<int> pred;              // shortest-path tree towards it over the lattice
        };
        void build(const PlanningContext &ctx);
        void buildSafe(const TruthGrid &truth);
        bool truthFree(const TruthGrid &truth, const Eigen::Vector3d &p) const;
        bool truthSegment(const TruthGrid &truth, const Eigen::Vector3d &a, const Eigen::Vector3d &b) const;
        bool done(const PlanningContext &ctx, const Viewpoint &v) const;
        int nearestNode(const PlanningContext &ctx, const Eigen::Vector3d &p) const;

        double spacing_{1.0};
        int yaws_{4};
        double coverFraction_{0.99};
        int minGain_{4};
        double margin_{0.1};
        double radius_{0.3};
        bool built_{false};
        std::vector<std::uint8_t> safe_;  // truth cells whose centre has radius_ clearance
        std::vector<Eigen::Vector3d> nodes_;
        std::vector<std::vector<std::pair<int, double>>> adj_;
        std::vector<Viewpoint> tour_;
        std::size_t next_{0};
        Eigen::Vector3d stallAt_{0, 0, 0};
        std::size_t stallTarget_{(std::size_t)-1};
        int stall_{0};
    };
}  // namespace ompl_scope
