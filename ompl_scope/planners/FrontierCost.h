/* ompl_scope: FUEL's viewpoint-to-viewpoint cost, shared by the frontier planners. */
#pragma once

#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/trajectory/PathSearch.h"
#include "ompl_scope/world/Problem.h"

#include <optional>

namespace ompl_scope
{
    /** \brief Path lengths on the known map (straight line when the segment is free, else A* on a
        0.3 m lattice with a bounded number of expansions, as FUEL bounds its A*) and FUEL's cost
        max(L / v_max + w_dir * angle(v0, p1 - p0), |dyaw| / yaw_rate). */
    class FrontierCost
    {
    public:
        /** \brief Expansion bound that makes the search complete (it ends when the lattice is exhausted). */
        static constexpr std::size_t kUnbounded = static_cast<std::size_t>(-1);
        /** \brief Cost model on checker with the vehicle limits. */
        FrontierCost(const MapValidityChecker &checker, const VehicleLimits &limits, std::size_t expansions = 20000);
        /** \brief Length of a known-free path a-b, or nullopt when none was found. */
        std::optional<double> pathLength(const Eigen::Vector3d &a, const Eigen::Vector3d &b, Waypoints *path = nullptr);
        /** \brief FUEL's cost for a known length L (v0 may be zero). */
        double cost(double L, const Eigen::Vector3d &p0, const Eigen::Vector3d &v0, double yaw0,
                    const Eigen::Vector3d &p1, double yaw1, double wDir) const;
        /** \brief Lower bound of cost() with L = |p1 - p0|. */
        double lowerBound(const Eigen::Vector3d &p0, const Eigen::Vector3d &v0, double yaw0, const Eigen::Vector3d &p1,
                          double yaw1, double wDir) const
        {
            return cost((p1 - p0).norm(), p0, v0, yaw0, p1, yaw1, wDir);
        }

    private:
        const MapValidityChecker &checker_;
        VehicleLimits limits_;
        PathSearch search_;
    };
}  // namespace ompl_scope
