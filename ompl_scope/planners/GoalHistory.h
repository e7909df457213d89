/* ompl_scope: the "circling one spot" and "alternating between two spots" tests on a planner's
   recent goals, shared by the simulator's livelock guard. */
#pragma once

#include <Eigen/Core>

#include <optional>
#include <utility>
#include <vector>

namespace ompl_scope
{
    /** \brief The spot (the goals' mean) when goals (position, coverage when it was set; oldest
        first) is not empty, the coverage grew less than gain since the first of them, and every one
        lies within radius of their mean. Else nullopt. */
    std::optional<Eigen::Vector3d> goalsCircleOneSpot(const std::vector<std::pair<Eigen::Vector3d, double>> &goals,
                                                      double coverage, double radius, double gain);

    /** \brief The spot of goalsCircleOneSpot when the vehicle lies within twice radius of it both
        now (vehicleNow) and when the first of the goals came (vehicleAtFirst). Goals that shift
        about a spot while the vehicle is still far off, a viewpoint re-picked at each replan of a
        long flight towards it, are that flight, not a loop; the vehicle near the spot all along
        the window is. Else nullopt. */
    std::optional<Eigen::Vector3d> goalsLoiter(const std::vector<std::pair<Eigen::Vector3d, double>> &goals,
                                               const Eigen::Vector3d &vehicleAtFirst, const Eigen::Vector3d &vehicleNow,
                                               double coverage, double radius, double gain);

    /** \brief The two spots, the last goal's first, when goals (as above; at least 4) alternate
        between them: the coverage grew less than gain since the first goal, the goals at even and
        at odd places each lie within radius of their mean, and the two means lie more than twice
        radius apart (closer ones are one spot). Else nullopt. */
    std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> goalsAlternate(
        const std::vector<std::pair<Eigen::Vector3d, double>> &goals, double coverage, double radius, double gain);
}  // namespace ompl_scope
