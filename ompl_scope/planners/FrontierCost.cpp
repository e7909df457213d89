#include "ompl_scope/planners/FrontierCost.h"

#include "ompl_scope/trajectory/Trajectory.h"
#include "ompl_scope/trajectory/Validity.h"

#include <cmath>

namespace ompl_scope
{
    FrontierCost::FrontierCost(const MapValidityChecker &checker, const VehicleLimits &limits, std::size_t expansions)
      : checker_(checker)
      , limits_(limits)
      , search_([&checker](const Eigen::Vector3d &p) { return checker.isFreeInGrid(p); },
                [&checker](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
                { return checker.segmentFreeInGrid(a, b); })
    {
        // Bounded by expansions, not wall time, so that deterministic runs repeat exactly; the
        // wall budget only guards against pathological maps.
        search_.params().step = 3 * checker.resolution();
        search_.params().max_expansions = expansions;
        search_.params().time_budget = checker.searchWallBudget(expansions == kUnbounded ? 60.0 : 1.0);
        search_.params().bounds = checker.gridBounds();
    }

    std::optional<double> FrontierCost::pathLength(const Eigen::Vector3d &a, const Eigen::Vector3d &b, Waypoints *path)
    {
        if (checker_.segmentFreeInGrid(a, b))
        {
            if (path)
                *path = {a, b};
            return (b - a).norm();
        }
        // Search from a cell centre (lattice nodes are then cell centres), escaping an invalid start.
        const auto s = checker_.searchStart(a);
        if (!s)
            return std::nullopt;
        auto found = search_.search(*s, b);
        if (!found)
            return std::nullopt;
        found->insert(found->begin(), a);
        if (path)
            *path = *found;
        return ompl_scope::pathLength(*found);
    }

    double FrontierCost::cost(double L, const Eigen::Vector3d &p0, const Eigen::Vector3d &v0, double yaw0,
                              const Eigen::Vector3d &p1, double yaw1, double wDir) const
    {
        double t = L / limits_.v_max;
        const Eigen::Vector3d d = p1 - p0;
        if (v0.norm() > 1e-3 && d.norm() > 1e-6)
            t += wDir * std::acos(std::clamp(v0.normalized().dot(d.normalized()), -1.0, 1.0));
        const double tYaw = std::abs(wrapYaw(yaw1 - yaw0)) / limits_.yaw_rate_max;
        return std::max(t, tYaw);
    }
}  // namespace ompl_scope
