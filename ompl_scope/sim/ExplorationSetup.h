/* ompl_scope: an exploration problem as an OMPL SimpleSetup. */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/planners/Registry.h"
#include "ompl_scope/sim/Simulator.h"

#include <ompl/base/Goal.h>
#include <ompl/geometric/SimpleSetup.h>

namespace ompl_scope
{
    /** \brief Goal satisfied only once exploration has completed. It is not sampleable, so nothing
        in OMPL tries to improve the end of the flown path. */
    class ExplorationGoal : public ompl::base::Goal
    {
    public:
        /** \brief Goal that asks sim whether the last run completed. */
        ExplorationGoal(const ompl::base::SpaceInformationPtr &si, const Simulator &sim) : Goal(si), sim_(sim) {}
        /** \brief True when the last run explored everything reachable. */
        bool isSatisfied(const ompl::base::State * /*st*/) const override { return sim_.completed(); }

    private:
        const Simulator &sim_;
    };

    /** \brief SimpleSetup on the exploration state space (position + yaw), with the FCL validity
        checker on the live map, the start pose, an ExplorationGoal, and the simulator as the
        loop every ExplorationPlanner on its SpaceInformation runs in. */
    class ExplorationSetup : public ompl::geometric::SimpleSetup
    {
    public:
        /** \brief Setup of problem (the scene is built here; throws InputError on bad input). */
        explicit ExplorationSetup(const Problem &problem, const SimOptions &options = SimOptions());
        /** \brief Setup of a problem file. */
        ExplorationSetup(const std::string &problemFile, const std::string &mapsDir,
                         const SimOptions &options = SimOptions());

        /** \brief Allocates planner name from registry and sets it. */
        ompl::base::PlannerPtr setPlannerByName(const std::string &name,
                                                const PlannerRegistry &registry = PlannerRegistry::builtin());
        /** \brief The problem. */
        const Problem &problem() const { return sim_->problem(); }
        /** \brief The simulator (map, mirror, options). */
        Simulator &simulator() { return *sim_; }
        /** \brief The exploration planner set, or nullptr. */
        ExplorationPlanner *explorationPlanner() const { return dynamic_cast<ExplorationPlanner *>(planner_.get()); }

    private:
        void init();
        std::shared_ptr<Simulator> sim_;
    };
}  // namespace ompl_scope
