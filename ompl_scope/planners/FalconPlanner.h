/* ompl_scope: FALCON-style exploration planner (Zhang et al., T-RO; baselines.md section 2). */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/planners/FalconTour.h"
#include "ompl_scope/planners/FalconZones.h"

#include <memory>

namespace ompl_scope
{
    /** \brief FALCON's hierarchy: an incremental zone decomposition of the task box (5 m cells
        split into free and unknown zones) with a connectivity graph; a coverage path (open ATSP
        over the active zones with FALCON's cost encoding); a sequential ordering of the next
        zone's frontiers that keeps the coverage path's order; a FUEL-style refinement toward the
        next coverage-path zone. Costs are FALCON's path time. Parameters and the differences from
        the original: Falcon.md. */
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

#define OMPL_SCOPE_FALCON_PARAM(Type, Name, member)         \
    /** \brief Parameter Name (see Falcon.md). */            \
    void set##Name(Type v) { member = v; }                   \
    /** \brief Parameter Name (see Falcon.md). */            \
    Type get##Name() const { return member; }
        OMPL_SCOPE_FALCON_PARAM(double, CellSize, zoneCfg_.cell_size)
        OMPL_SCOPE_FALCON_PARAM(int, Layers, zoneCfg_.layers)
        OMPL_SCOPE_FALCON_PARAM(double, SliceZ, zoneCfg_.slice_z)
        OMPL_SCOPE_FALCON_PARAM(int, CclStep, zoneCfg_.ccl_step)
        OMPL_SCOPE_FALCON_PARAM(double, MinUnknownFraction, zoneCfg_.min_unknown_fraction)
        OMPL_SCOPE_FALCON_PARAM(int, MaxZones, zoneCfg_.max_zones)
        OMPL_SCOPE_FALCON_PARAM(double, SearchRadius, tourCfg_.radius)
        OMPL_SCOPE_FALCON_PARAM(double, UnknownPenalty, tourCfg_.unknown_penalty)
        OMPL_SCOPE_FALCON_PARAM(int, SopCpNodes, tourCfg_.sop_cp)
        OMPL_SCOPE_FALCON_PARAM(int, SopFrontiers, tourCfg_.sop_frontiers)
        OMPL_SCOPE_FALCON_PARAM(int, RefineNum, refineCfg_.clusters)
        OMPL_SCOPE_FALCON_PARAM(double, RefineRadius, refineCfg_.radius)
        OMPL_SCOPE_FALCON_PARAM(int, MaxViews, refineCfg_.views)
        OMPL_SCOPE_FALCON_PARAM(double, ViewDecay, refineCfg_.decay)
        OMPL_SCOPE_FALCON_PARAM(double, MinGoalDistance, refineCfg_.min_dist)
        OMPL_SCOPE_FALCON_PARAM(double, YawAcceleration, yawAcc_)
        OMPL_SCOPE_FALCON_PARAM(double, PeriodicReplan, periodic_)
        OMPL_SCOPE_FALCON_PARAM(double, CoveredFraction, coveredFraction_)
        OMPL_SCOPE_FALCON_PARAM(int, FreeExpansions, freeExp_)
        OMPL_SCOPE_FALCON_PARAM(int, CoarseExpansions, coarseExp_)
        OMPL_SCOPE_FALCON_PARAM(int, RefineExpansions, refineExp_)
        OMPL_SCOPE_FALCON_PARAM(double, VisitedRadius, visitedRadius_)
#undef OMPL_SCOPE_FALCON_PARAM

    private:
        struct Record
        {
            double t, ms;
            int cells, zones, edges, active, cpLen, sopNodes, mode, z1, next, target;
            Eigen::Vector3d goal;
        };
        bool keepCurrent(const PlanningContext &ctx) const;
        std::vector<FalconFrontier> frontiers(const PlanningContext &ctx, int keepTarget) const;
        PlanResult finish(const PlanningContext &ctx, FalconPaths &paths, const FrontierCluster &c, const Viewpoint &vp);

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
