/* ompl_scope: one depth frame as rays, the sensing stage's output and the mapping stage's input. */
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ompl_scope
{
    /** \brief One depth frame as rays: origin and end points; hit[i] says the ray ended on a
        surface (its end cell becomes occupied) rather than at maximum range (free up to the end). */
    struct DepthFrame
    {
        /** \brief Sensor origin (world, m). */
        Eigen::Vector3d origin{0, 0, 0};
        /** \brief Ray end points (world, m). */
        std::vector<Eigen::Vector3f> ends;
        /** \brief Per ray: 1 if it hit a surface, 0 if it reached max range. */
        std::vector<std::uint8_t> hit;
    };
}  // namespace ompl_scope
