#include "ompl_scope/sim/ExplorationSetup.h"

#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/util/Angle.h"

#include <ompl/base/ScopedState.h>

#include <cmath>

namespace ob = ompl::base;

namespace ompl_scope
{
    namespace
    {
        ob::SpaceInformationPtr makeSi(const Problem &p)
        {
            return std::make_shared<ExplorationSpaceInformation>(makeExplorationStateSpace(p.map_bounds));
        }

        /** The problem with its start yaw wrapped into [-pi, pi): the first flown state has it. */
        Problem wrapped(Problem p)
        {
            p.start_yaw = wrapYaw(p.start_yaw);
            return p;
        }
    }  // namespace

    ExplorationSetup::ExplorationSetup(const Problem &problem, const SimOptions &options) : SimpleSetup(makeSi(problem))
    {
        auto scene = std::make_shared<Scene>(buildScene(problem));
        sim_ = std::make_shared<Simulator>(wrapped(problem), scene, options);
        init();
    }

    ExplorationSetup::ExplorationSetup(const std::string &problemFile, const std::string &mapsDir,
                                       const SimOptions &options)
      : ExplorationSetup(loadProblem(problemFile, mapsDir), options)
    {
    }

    void ExplorationSetup::init()
    {
        sim_->attach(si_);
        static_cast<ExplorationSpaceInformation *>(si_.get())->setLoop(sim_);
        const Problem &p = sim_->problem();
        // Resolution only matters to OMPL code that uses DiscreteMotionValidator; ours is exact.
        const double extent = si_->getMaximumExtent();
        si_->setStateValidityCheckingResolution(std::min(0.01, 0.5 * p.resolution / std::max(extent, 1e-9)));
        ob::ScopedState<> start(si_);
        setState(start.get(), p.start, p.start_yaw);
        pdef_->clearStartStates();
        pdef_->addStartState(start);
        setGoal(std::make_shared<ExplorationGoal>(si_, *sim_));
    }

    ob::PlannerPtr ExplorationSetup::setPlannerByName(const std::string &name, const PlannerRegistry &registry)
    {
        auto planner = registry.allocate(name, si_);
        setPlanner(planner);
        return planner;
    }
}  // namespace ompl_scope
