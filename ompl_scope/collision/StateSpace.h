/* ompl_scope: the exploration state space, position + yaw. */
#pragma once

#include "ompl_scope/world/Grid.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/StateSpace.h>

namespace ompl_scope
{
    /** \brief R^3 (bounded by the map) x SO(2) compound space; yaw weighted 0.2 so that distances
        are dominated by position. */
    ompl::base::StateSpacePtr makeExplorationStateSpace(const Box3 &mapBounds);

    /** \brief Position of a state of the exploration space. */
    Eigen::Vector3d statePosition(const ompl::base::State *s);
    /** \brief Yaw of a state of the exploration space. */
    double stateYaw(const ompl::base::State *s);
    /** \brief Writes position and yaw into a state of the exploration space. */
    void setState(ompl::base::State *s, const Eigen::Vector3d &p, double yaw);
}  // namespace ompl_scope
