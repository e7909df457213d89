#include "ompl_scope/planners/falcon/FalconCost.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    namespace
    {
        double wrap(double a)
        {
            return std::atan2(std::sin(a), std::cos(a));
        }
    }  // namespace

    double falconAccelerationPenalty(double u, double v, double a)
    {
        const double s = std::min(std::abs(u), v);
        double t = (v - s) * (v - s) / (2.0 * v * a);
        // Reversing: first brake the opposite velocity to rest, then accelerate.
        if (u < 0.0)
            t += 2.0 * s / a;
        return t;
    }

    double falconYawTime(double dyaw, double yd, double ydd)
    {
        const double d = std::abs(wrap(dyaw));
        // Peak rate reached only when the turn is longer than the two ramps (yd^2 / ydd).
        if (d >= yd * yd / ydd)
            return d / yd + yd / ydd;
        return 2.0 * std::sqrt(d / ydd);
    }

    double falconPathTime(const Waypoints &path, const Eigen::Vector3d &v0, double yaw0, double yaw1,
                          const FalconCostLimits &lim)
    {
        const double tYaw = falconYawTime(yaw1 - yaw0, lim.yd, lim.ydd);
        if (path.size() < 2)
            return tYaw;
        double t = 0.0;
        Eigen::Vector3d vin = v0;
        bool first = true;
        for (std::size_t i = 1; i < path.size(); ++i)
        {
            const Eigen::Vector3d seg = path[i] - path[i - 1];
            const double len = seg.norm();
            if (len < 1e-9)
                continue;
            const Eigen::Vector3d d = seg / len;
            t += len / lim.v + std::abs(seg.z()) / lim.vz;
            // The start (from v0) and every corner (from cruise along the previous leg).
            t += falconAccelerationPenalty(first ? vin.dot(d) : lim.v * vin.dot(d), lim.v, lim.a);
            vin = d;
            first = false;
        }
        return std::max(t, tYaw);
    }
}  // namespace ompl_scope
