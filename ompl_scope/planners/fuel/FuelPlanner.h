/* ompl_scope: FUEL (Zhou et al., RA-L 2021) on the shared frontier stage. */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/planners/fuel/FuelFrontierInfo.h"
#include "ompl_scope/planners/fuel/FuelRefine.h"
#include "ompl_scope/planners/fuel/FuelSettings.h"

#include <string>
#include <vector>

namespace ompl_scope
{
    /** \brief FUEL's hierarchical planner: the frontier information
        structure with incrementally updated pairwise costs (FuelFrontierInfo), an open ATSP tour
        from the current state through every cluster's top viewpoint at every replan (the TSP
        stage's solveOpenPath, i.e. a zero return column), then the local refinement: Dijkstra on
        a layered graph over several viewpoints of the next tour clusters. The first refined
        viewpoint is the goal. Triggers as FUEL's FSM: less than replan_before_end left, a cluster
        lost covered_fraction of its cells, or periodic_replan elapsed; otherwise Keep.
        Stages: trigger, viewpoints, cost_matrix, tsp, refine (the simulator adds trajectory).
        Differences from FUEL and why: Fuel.md.

        @par External documentation
        B. Zhou, Y. Zhang, X. Chen and S. Shen, FUEL: Fast UAV Exploration Using Incremental
        Frontier Structure and Hierarchical Planning, IEEE Robotics and Automation Letters 6(2),
        779-786, 2021. [[DOI]](https://doi.org/10.1109/LRA.2021.3051563) */
    class FuelPlanner : public ExplorationPlanner, public FuelSettings
    {
    public:
        /** \brief Planner on si, named name (FAEP derives from it). */
        explicit FuelPlanner(const ompl::base::SpaceInformationPtr &si, const std::string &name = "fuel");
        /** \brief One iteration. */
        PlanResult plan(const PlanningContext &ctx) override;
        /** \brief Clears the FIS and the target. */
        void resetExploration() override;
        /** \brief Writes fuel_iterations.csv (the full replans, per stage). */
        void writeOutputs(const std::string &dir) const override;

        /** \brief Cluster ids of the last global tour, in visiting order. */
        const std::vector<int> &lastTour() const { return tour_; }

    protected:
        /** \brief The layered-graph result: the chosen viewpoint per refined cluster. */
        struct Refined
        {
            /** \brief FIS slots of the refined clusters, in tour order. */
            std::vector<std::size_t> slots;
            /** \brief Chosen viewpoint per slot. */
            std::vector<Viewpoint> views;
        };
        /** \brief Extra cost of the first leg to e's viewpoint vp (FAEP's terms; FUEL: 0). */
        virtual double firstLegExtra(const PlanningContext & /*ctx*/, const FuelFrontierInfo::Entry & /*e*/,
                                     const Viewpoint & /*vp*/, double /*L*/)
        {
            return 0.0;
        }
        /** \brief Last chance to change the goal from the refined tour (FAEP's two-stage yaw). */
        virtual void finishGoal(const PlanningContext & /*ctx*/, const Refined & /*refined*/, PlanResult & /*r*/) {}
        /** \brief True when a full replan is due (FUEL's FSM triggers). */
        bool replanDue(const PlanningContext &ctx) const;
        /** \brief The full pipeline (viewpoints, cost matrix, TSP, refinement). */
        PlanResult replan(const PlanningContext &ctx);

        /** \brief The FIS. */
        FuelFrontierInfo fis_;
        /** \brief Id of the cluster targeted, -1 when none. */
        int target_{-1};
        /** \brief Last goal issued. */
        Eigen::Vector3d lastGoal_{0, 0, 0};
        /** \brief Simulated time of the last full replan. */
        double lastReplan_{-1e9};

    private:
        Refined refine(const PlanningContext &ctx, FuelPathCost &cost, const std::vector<int> &tour);
        std::vector<int> tour_;
        std::vector<std::string> log_;
    };
}  // namespace ompl_scope
