/* ompl_scope: RACER-style exploration planner (Zhou et al., T-RO 2023), its single-UAV part. */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/planners/fuel/FuelFrontierInfo.h"
#include "ompl_scope/planners/fuel/FuelRefine.h"
#include "ompl_scope/planners/fuel/FuelSettings.h"
#include "ompl_scope/planners/racer/RacerGrid.h"
#include "ompl_scope/tsp/CostMatrix.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ompl_scope
{
    /** \brief Settings of RACER's grid tour costs (hgrid.cpp's getCostDroneToGrid and
        getCostGridToGrid). */
    struct RacerTourCosts
    {
        /** \brief Added to an arc that keeps the previous first / second cells or joins level-1
            siblings (RACER's consistent_cost: negative, a bonus). */
        double consistency{-5.0};
        /** \brief Added to straight-line estimates (RACER's consistent_cost2). */
        double penalty{8.0};
        /** \brief Vehicle-to-cell arcs use the A* length within this distance (m). */
        double near{5.0};
    };

    /** \brief The grid tour's cost matrix (node 0: the vehicle at from, node i: cells[i - 1],
        column 0 zero: an open tour). Vehicle to cell: the path length when the centre is within
        c.near (the straight-line distance + c.penalty when no path is found), else 1.5 d +
        c.penalty, plus c.consistency for the previous first cells. Cell to cell (symmetric):
        neighbours (adjacent level-1 cells) the path length (d + c.penalty without one), plus
        c.consistency for level-1 siblings and for a previous first / second pair; others
        1.5 d + c.penalty. length returns a path length or a negative value when none is found.
        Row 0 and the cell block are each shifted to be non-negative: every open tour has exactly
        one arc from row 0 and n - 1 in the block, so the optimum does not change. */
    tsp::CostMatrix racerGridCosts(
        const RacerGrid &grid, const std::vector<int> &cells, const Eigen::Vector3d &from,
        const std::vector<int> &first, const std::vector<int> &second, const RacerTourCosts &c,
        const std::function<double(const Eigen::Vector3d &, const Eigen::Vector3d &)> &length);

    /** \brief RACER's consistency sets (HGrid::getConsistentGrid): from the previous tour last,
        the cells of cur that are (or lie in) its first level-1 cell, and those of the next
        level-1 cell after it; when the first level-1 cell is gone, its successor's cells are
        first. */
    void racerConsistentCells(const RacerGrid &grid, const std::vector<int> &last, const std::vector<int> &cur,
                              std::vector<int> &first, std::vector<int> &second);

    /** \brief RACER's single-UAV decision logic on the shared perception core: the hgrid
        (RacerGrid) kept from the map's change sets; an open ATSP from the vehicle over the relevant
        cells with RACER's costs and consistency bonus (racerGridCosts); an ATSP over the FIS
        clusters in the first cell (or in its level-2 siblings on the tour) from the vehicle to
        the next level-1 cell's centre; FUEL's viewpoint refinement (fuelRefine) over that tour.
        FUEL's frontier information structure supplies the cluster costs, FUEL's FSM triggers the
        replans (RACER's thresholds). Stages: trigger, hgrid, viewpoints, grid_cost, grid_tsp,
        cost_matrix, tsp, refine (the simulator adds trajectory). Racer.md: the differences from
        RACER; its multi-UAV coordination is not reproduced.

        @par External documentation
        B. Zhou, H. Xu, S. Shen, "RACER: Rapid Collaborative Exploration with a Decentralized
        Multi-UAV System", IEEE Transactions on Robotics, 2023. */
    class RacerPlanner : public ExplorationPlanner, public FuelSettings
    {
    public:
        /** \brief Planner on si. */
        explicit RacerPlanner(const ompl::base::SpaceInformationPtr &si);
        ~RacerPlanner() override;
        /** \brief One iteration. */
        PlanResult plan(const PlanningContext &ctx) override;
        /** \brief Drops the hgrid, the FIS and the last tours. */
        void resetExploration() override;
        /** \brief Writes racer_iterations.csv (the full replans, per stage). */
        void writeOutputs(const std::string &dir) const override;

        /** \brief The hgrid (nullptr before the first replan). */
        const RacerGrid *grid() const { return grid_.get(); }
        /** \brief Cell ids of the last grid tour, in visiting order. */
        const std::vector<int> &lastGridTour() const { return gridTour_; }

        /** \brief Level-1 cell edge (m) (`grid_size`). */
        void setGridSize(double v) { gridCfg_.cell_size = v; }
        /** \brief Level-1 cell edge (m) (`grid_size`). */
        double getGridSize() const { return gridCfg_.cell_size; }
        /** \brief Free voxels that split a level-1 cell (`min_free`). */
        void setMinFree(int v) { gridCfg_.min_free = v; }
        /** \brief Free voxels that split a level-1 cell (`min_free`). */
        int getMinFree() const { return gridCfg_.min_free; }
        /** \brief Unknown voxels that keep a cell relevant (`min_unknown`). */
        void setMinUnknown(int v) { gridCfg_.min_unknown = v; }
        /** \brief Unknown voxels that keep a cell relevant (`min_unknown`). */
        int getMinUnknown() const { return gridCfg_.min_unknown; }
        /** \brief Consistency term of the grid tour (`consistent_cost`). */
        void setConsistentCost(double v) { tourCosts_.consistency = v; }
        /** \brief Consistency term of the grid tour (`consistent_cost`). */
        double getConsistentCost() const { return tourCosts_.consistency; }
        /** \brief Penalty of straight-line grid costs (`consistent_cost2`). */
        void setStraightPenalty(double v) { tourCosts_.penalty = v; }
        /** \brief Penalty of straight-line grid costs (`consistent_cost2`). */
        double getStraightPenalty() const { return tourCosts_.penalty; }
        /** \brief Vehicle-to-cell A* radius (m) (`near_radius`). */
        void setNearRadius(double v) { tourCosts_.near = v; }
        /** \brief Vehicle-to-cell A* radius (m) (`near_radius`). */
        double getNearRadius() const { return tourCosts_.near; }

    private:
        struct Record;
        bool replanDue(const PlanningContext &ctx) const;
        PlanResult replan(const PlanningContext &ctx);
        PlanResult attempt(const PlanningContext &ctx, FuelPathCost &cost, Record &rec);
        std::vector<int> gridTour(const PlanningContext &ctx, FuelPathCost &cost, Record &rec);
        std::vector<int> frontierTour(const PlanningContext &ctx, FuelPathCost &cost, const std::vector<int> &slots,
                                      const Eigen::Vector3d *next);
        PlanResult choose(const PlanningContext &ctx, FuelPathCost &cost, const std::vector<int> &slots,
                          const Eigen::Vector3d *next, Record &rec);
        PlanResult goal(const PlanningContext &ctx, FuelPathCost &cost, std::size_t slot, const Viewpoint &vp);
        double knownLength(const PlanningContext &ctx, FuelPathCost &cost, const Eigen::Vector3d &a,
                           const Eigen::Vector3d &b) const;
        double endCost(const PlanningContext &ctx, FuelPathCost &cost, const Eigen::Vector3d &a,
                       const Eigen::Vector3d &b) const;

        RacerGridConfig gridCfg_;
        RacerTourCosts tourCosts_;
        std::unique_ptr<RacerGrid> grid_;
        FuelFrontierInfo fis_;
        std::vector<int> gridTour_;
        std::vector<int> skip_;  // clusters found out of reach in this replan
        int target_{-1};
        Eigen::Vector3d lastGoal_{0, 0, 0};
        double lastReplan_{-1e9};
        std::vector<std::string> log_;
    };
}  // namespace ompl_scope
