/* ompl_scope: FALCON-style exploration planner (Zhang et al., T-RO 2025). */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/planners/falcon/FalconTour.h"
#include "ompl_scope/planners/falcon/FalconZones.h"

#include <iosfwd>
#include <memory>

namespace ompl_scope
{
    /** \brief FALCON's hierarchy: an incremental zone decomposition of the task box (5 m cells
        split into free and unknown zones) with a connectivity graph; a coverage path (open ATSP
        over the active zones with FALCON's cost encoding); a sequential ordering of the next
        zone's frontiers that keeps the coverage path's order; a FUEL-style refinement toward the
        next coverage-path zone. Costs are FALCON's path time. Parameters and the differences from
        the original: Falcon.md.

        @par External documentation
        Y. Zhang, X. Chen, C. Feng, B. Zhou and S. Shen, FALCON: Fast Autonomous Aerial Exploration
        using Coverage Path Guidance, IEEE Transactions on Robotics, 2025.
        [[arXiv]](https://arxiv.org/abs/2407.00577) */
    class FalconPlanner : public ExplorationPlanner
    {
    public:
        /** \brief Planner on si. */
        explicit FalconPlanner(const ompl::base::SpaceInformationPtr &si);
        ~FalconPlanner() override;
        /** \brief One iteration. */
        PlanResult plan(const PlanningContext &ctx) override;
        /** \brief Drops the decomposition and the current target. */
        void resetExploration() override;
        /** \brief Writes falcon_iterations.csv (per full planning iteration). */
        void writeOutputs(const std::string &dir) const override;

        /** \brief Edge of the xy cells of the zone decomposition (m) (`cell_size`). */
        void setCellSize(double v) { zoneCfg_.cell_size = v; }
        /** \brief Edge of the xy cells of the zone decomposition (m) (`cell_size`). */
        double getCellSize() const { return zoneCfg_.cell_size; }
        /** \brief 0: zones labelled in the slice at slice_z; n: n z-layers labelled in 3-D (`layers`). */
        void setLayers(int v) { zoneCfg_.layers = v; }
        /** \brief 0: zones labelled in the slice at slice_z; n: n z-layers labelled in 3-D (`layers`). */
        int getLayers() const { return zoneCfg_.layers; }
        /** \brief Height of the labelled slice (m) (`slice_z`). */
        void setSliceZ(double v) { zoneCfg_.slice_z = v; }
        /** \brief Height of the labelled slice (m) (`slice_z`). */
        double getSliceZ() const { return zoneCfg_.slice_z; }
        /** \brief Voxel stride of the connected-component labelling (`ccl_step`). */
        void setCclStep(int v) { zoneCfg_.ccl_step = v; }
        /** \brief Voxel stride of the connected-component labelling (`ccl_step`). */
        int getCclStep() const { return zoneCfg_.ccl_step; }
        /** \brief An unknown zone needs this fraction of its cell's samples (`min_unknown_fraction`). */
        void setMinUnknownFraction(double v) { zoneCfg_.min_unknown_fraction = v; }
        /** \brief An unknown zone needs this fraction of its cell's samples (`min_unknown_fraction`). */
        double getMinUnknownFraction() const { return zoneCfg_.min_unknown_fraction; }
        /** \brief Most zones per cell (the largest) (`max_zones`). */
        void setMaxZones(int v) { zoneCfg_.max_zones = v; }
        /** \brief Most zones per cell (the largest) (`max_zones`). */
        int getMaxZones() const { return zoneCfg_.max_zones; }
        /** \brief Path-time costs within this distance, graph distance beyond (m) (`hybrid_search_radius`). */
        void setSearchRadius(double v) { tourCfg_.radius = v; }
        /** \brief Path-time costs within this distance, graph distance beyond (m) (`hybrid_search_radius`). */
        double getSearchRadius() const { return tourCfg_.radius; }
        /** \brief Cost factor of paths touching unknown space (`unknown_penalty`). */
        void setUnknownPenalty(double v) { tourCfg_.unknown_penalty = v; }
        /** \brief Cost factor of paths touching unknown space (`unknown_penalty`). */
        double getUnknownPenalty() const { return tourCfg_.unknown_penalty; }
        /** \brief Coverage-path zones in the local sequential ordering (`sop_cp_nodes`). */
        void setSopCpNodes(int v) { tourCfg_.sop_cp = v; }
        /** \brief Coverage-path zones in the local sequential ordering (`sop_cp_nodes`). */
        int getSopCpNodes() const { return tourCfg_.sop_cp; }
        /** \brief Most frontiers in the local sequential ordering (`sop_frontiers`). */
        void setSopFrontiers(int v) { tourCfg_.sop_frontiers = v; }
        /** \brief Most frontiers in the local sequential ordering (`sop_frontiers`). */
        int getSopFrontiers() const { return tourCfg_.sop_frontiers; }
        /** \brief Most clusters in the refinement (`refine_num`). */
        void setRefineNum(int v) { refineCfg_.clusters = v; }
        /** \brief Most clusters in the refinement (`refine_num`). */
        int getRefineNum() const { return refineCfg_.clusters; }
        /** \brief Refinement stops after a cluster farther than this, once 2 are in (m) (`refine_radius`). */
        void setRefineRadius(double v) { refineCfg_.radius = v; }
        /** \brief Refinement stops after a cluster farther than this, once 2 are in (m) (`refine_radius`). */
        double getRefineRadius() const { return refineCfg_.radius; }
        /** \brief Most viewpoints per refined cluster (`max_views`). */
        void setMaxViews(int v) { refineCfg_.views = v; }
        /** \brief Most viewpoints per refined cluster (`max_views`). */
        int getMaxViews() const { return refineCfg_.views; }
        /** \brief Refined viewpoints keep a gain above this fraction of the best (`view_decay`). */
        void setViewDecay(double v) { refineCfg_.decay = v; }
        /** \brief Refined viewpoints keep a gain above this fraction of the best (`view_decay`). */
        double getViewDecay() const { return refineCfg_.decay; }
        /** \brief Viewpoints closer than this to the vehicle are skipped (m) (`min_goal_distance`). */
        void setMinGoalDistance(double v) { refineCfg_.min_dist = v; }
        /** \brief Viewpoints closer than this to the vehicle are skipped (m) (`min_goal_distance`). */
        double getMinGoalDistance() const { return refineCfg_.min_dist; }
        /** \brief Yaw acceleration in the path-time cost (rad/s^2) (`yaw_acceleration`). */
        void setYawAcceleration(double v) { yawAcc_ = v; }
        /** \brief Yaw acceleration in the path-time cost (rad/s^2) (`yaw_acceleration`). */
        double getYawAcceleration() const { return yawAcc_; }
        /** \brief Full replan at least this often (s) (`periodic_replan`). */
        void setPeriodicReplan(double v) { periodic_ = v; }
        /** \brief Full replan at least this often (s) (`periodic_replan`). */
        double getPeriodicReplan() const { return periodic_; }
        /** \brief Loss of this fraction of the target cluster's cells triggers a replan (`covered_fraction`). */
        void setCoveredFraction(double v) { coveredFraction_ = v; }
        /** \brief Loss of this fraction of the target cluster's cells triggers a replan (`covered_fraction`). */
        double getCoveredFraction() const { return coveredFraction_; }
        /** \brief Expansion bound of the 0.3 m known-free search (`free_expansions`). */
        void setFreeExpansions(int v) { freeExp_ = v; }
        /** \brief Expansion bound of the 0.3 m known-free search (`free_expansions`). */
        int getFreeExpansions() const { return freeExp_; }
        /** \brief Expansion bound of the 1 m known-free search (`coarse_expansions`). */
        void setCoarseExpansions(int v) { coarseExp_ = v; }
        /** \brief Expansion bound of the 1 m known-free search (`coarse_expansions`). */
        int getCoarseExpansions() const { return coarseExp_; }
        /** \brief Expansion bound of each refinement edge search (`refine_expansions`). */
        void setRefineExpansions(int v) { refineExp_ = v; }
        /** \brief Expansion bound of each refinement edge search (`refine_expansions`). */
        int getRefineExpansions() const { return refineExp_; }
        /** \brief Viewpoints this close to a reached goal are not targeted again (m) (`visited_radius`). */
        void setVisitedRadius(double v) { visitedRadius_ = v; }
        /** \brief Viewpoints this close to a reached goal are not targeted again (m) (`visited_radius`). */
        double getVisitedRadius() const { return visitedRadius_; }

    private:
        struct Record
        {
            double t, ms;
            int cells, zones, edges, active, cpLen, sopNodes, mode, z1, next, target;
            Eigen::Vector3d goal;
        };
        bool keepCurrent(const PlanningContext &ctx) const;
        std::vector<FalconFrontier> frontiers(const PlanningContext &ctx, int keepTarget) const;
        PlanResult finish(const PlanningContext &ctx, FalconPaths &paths, const FrontierCluster &c,
                          const Viewpoint &vp);
        int greedyChoice(FalconPaths &paths, const FalconCostLimits &lim, const VehicleState &s,
                         const std::vector<FalconFrontier> &fr, const Eigen::Vector3d *toward) const;
        void writeRecords(std::ostream &out) const;

        FalconZoneConfig zoneCfg_;
        FalconTourConfig tourCfg_;
        FalconRefineConfig refineCfg_;
        double yawAcc_{1.57};
        double periodic_{3.0};
        double coveredFraction_{0.25};
        int freeExp_{2000};
        int coarseExp_{60};
        int refineExp_{500};
        double visitedRadius_{0.5};
        // Goals reached whose cluster was not cleared: their viewpoints are not targeted again.
        std::vector<Eigen::Vector3d> visited_;
        std::unique_ptr<FalconZones> zones_;
        // Current target: its cluster's cells (for FALCON's "covered" check) and the goal.
        int target_{-1};
        std::vector<std::size_t> targetCells_;
        Eigen::Vector3d goal_{0, 0, 0};
        double lastFull_{-1e9};
        std::vector<Record> records_;
    };
}  // namespace ompl_scope
