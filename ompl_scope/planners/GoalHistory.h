/* ompl_scope: the "circling one spot" test on a planner's recent goals, shared by the simulator's
   livelock guard. */
#pragma once

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace ompl_scope
{
    /** \brief True when goals (position, coverage when it was set; oldest first) is not empty, the
        coverage grew less than gain since the first of them, and every one lies within radius of
        their mean. */
    bool goalsCircleOneSpot(const std::vector<std::pair<Eigen::Vector3d, double>> &goals, double coverage,
                            double radius, double gain);
}  // namespace ompl_scope
