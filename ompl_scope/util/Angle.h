/* ompl_scope: yaw in the range of OMPL's SO(2) space. */
#pragma once

#include <cmath>

namespace ompl_scope
{
    /** \brief a wrapped into [-pi, pi): the range ompl::base::SO2StateSpace::satisfiesBounds()
        accepts (pi itself is out of bounds there, and SO2StateSpace::distance() asserts the bounds).
        Every yaw a planner answers with is made through this. */
    inline double wrapYaw(double a)
    {
        const double r = std::remainder(a, 2.0 * M_PI);  // in [-pi, pi]
        return r >= M_PI ? r - 2.0 * M_PI : r;
    }
}  // namespace ompl_scope
