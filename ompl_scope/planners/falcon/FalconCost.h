/* ompl_scope: FALCON's path-time cost (FALCON's path_cost_evaluator). */
#pragma once

#include "ompl_scope/trajectory/PathSearch.h"

#include <Eigen/Core>

namespace ompl_scope
{
    /** \brief Limits the path-time cost is evaluated with (FALCON's uav_model_simulator.yaml,
        adapted to this project's vehicle: see Falcon.md). */
    struct FalconCostLimits
    {
        /** \brief Cruise speed (m/s). */
        double v{2.0};
        /** \brief Acceleration (m/s^2). */
        double a{3.0};
        /** \brief Yaw rate (rad/s). */
        double yd{1.57};
        /** \brief Yaw acceleration (rad/s^2). */
        double ydd{1.57};
        /** \brief Vertical speed of the altitude term (m/s). */
        double vz{1.0};
    };

    /** \brief Time lost accelerating from speed u (the velocity component along the new
        direction, negative when the motion reverses) to the cruise speed v at acceleration a,
        compared with flying at v: (v - |u|)^2 / (2 v a), plus 2 |u| / a when u < 0. */
    double falconAccelerationPenalty(double u, double v, double a);

    /** \brief Time of a rest-to-rest yaw turn of |dyaw| (wrapped) with a trapezoidal rate
        profile of peak yd and acceleration ydd (triangular when the turn is short). */
    double falconYawTime(double dyaw, double yd, double ydd);

    /** \brief FALCON's path-time cost of a polyline from the start velocity v0 and yaw0 to
        yaw1: L / v, plus the acceleration penalty at the start (u = v0 . d of the first leg)
        and at every corner (u = v d_in . d_out), plus sum |dz| / vz; the result is the larger
        of that and the yaw time. A path of fewer than two points costs the yaw time. */
    double falconPathTime(const Waypoints &path, const Eigen::Vector3d &v0, double yaw0, double yaw1,
                          const FalconCostLimits &lim);
}  // namespace ompl_scope
