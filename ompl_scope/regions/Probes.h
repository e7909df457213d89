/* ompl_scope: geometric probes into unknown space (paper III-B, Algorithm 1 line 1). */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"

#include <vector>

namespace ompl_scope
{
    /** \brief Probe settings. */
    struct ProbeConfig
    {
        /** \brief A ray must enter unknown space within this distance of its origin (m). */
        double d_init{1.0};
        /** \brief Depths are clamped at this (m). */
        double D_max{5.0};
        /** \brief Vertical spacing of the (global) probe layers (m). */
        double layer_dz{0.6};
        /** \brief Layers farther than this from the origin's height are not cast (m). */
        double layer_reach{0.7};
    };

    /** \brief One 2-D probe in a horizontal layer. */
    struct Probe
    {
        /** \brief Global layer index (layer l lies at bounds.min.z + (l + 0.5) * layer_dz). */
        int layer{0};
        /** \brief Direction 0..7 (multiples of 45 deg from +x). */
        int dir{0};
        /** \brief False when the ray met an obstacle first or found no unknown within d_init. */
        bool valid{false};
        /** \brief Unknown depth (m) from the entry point to the exit point. */
        double depth{0.0};
        /** \brief Entry point (x, y). */
        Eigen::Vector2d a{0, 0};
        /** \brief Exit point (x, y). */
        Eigen::Vector2d b{0, 0};
    };

    /** \brief Casts 8 directions in every layer within layer_reach of origin.z. Along a ray (sampled
        every half voxel): an occupied cell before any unknown one makes it invalid, as does no
        unknown cell within d_init; the depth runs from the first unknown sample to the first known
        one again or to the edge of bounds (the region that is to be explored), clamped at D_max. */
    std::vector<Probe> castProbes(const ExplorationMap &map, const Box3 &bounds, const Eigen::Vector3d &origin,
                                  const ProbeConfig &config);

    /** \brief True when the closed 2-D segments p1-p2 and q1-q2 intersect. */
    bool segmentsIntersect(const Eigen::Vector2d &p1, const Eigen::Vector2d &p2, const Eigen::Vector2d &q1,
                           const Eigen::Vector2d &q2);

    /** \brief C_ij: pairs of valid probes, one of each set, in the same layer, that intersect. */
    int countIntersections(const std::vector<Probe> &a, const std::vector<Probe> &b);
}  // namespace ompl_scope
