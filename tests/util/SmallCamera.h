/* Test helper: a small depth camera for pipelines over rooms a few metres across. */
#pragma once

#include "ompl_scope/sensing/DepthCamera.h"

namespace ompl_scope::fixtures
{
    /** \brief 90 x 60 deg, 3 m, 64 x 48 rays: few rays, so a frame of a real pipeline is cheap,
        and short range, so the map grows over many frames. */
    inline SensorConfig smallCamera()
    {
        SensorConfig sc;
        sc.hfov_deg = 90;
        sc.vfov_deg = 60;
        sc.range = 3.0;
        sc.width = 64;
        sc.height = 48;
        return sc;
    }
}  // namespace ompl_scope::fixtures
