/* ompl_scope: what of a scene can be reached and seen at all, computed from the truth. */
#pragma once

#include "ompl_scope/world/Scene.h"

#include <cstdint>
#include <vector>

namespace ompl_scope
{
    /** \brief Cells of truth (by GridGeometry::index) that a vehicle starting at start can reach:
        free cells whose centres are at least clearance from every occupied cell centre,
        6-connected to the start's cell over the whole grid, or only through cells whose centres lie
        in within when it is given. Empty when the start is outside the grid or blocked. */
    std::vector<std::uint8_t> reachableCells(const TruthGrid &truth, const Eigen::Vector3d &start, double clearance,
                                             const Box3 *within = nullptr);

    /** \brief Free cells of truth inside box that are reachable (reachableCells) times cell volume. */
    double reachableFreeVolume(const TruthGrid &truth, const Box3 &box, const Eigen::Vector3d &start, double clearance);

    /** \brief Settings of the observability sweep. */
    struct ObservabilityOptions
    {
        /** \brief Vehicle radius: viewpoints are reachable cells at this clearance (m). */
        double clearance{0.2};
        /** \brief Sensor range (m). */
        double range{5.0};
        /** \brief Vertical field of view (deg): the camera yaws freely but does not pitch, so only
            rays within +-vfov/2 of the horizontal can ever be cast. */
        double vfov_deg{92.0};
        /** \brief Spacing of the viewpoint lattice over the reachable cells (m). */
        double spacing{0.5};
        /** \brief Angular step of the rays in azimuth and elevation (deg). */
        double angle_step_deg{2.0};
        /** \brief Viewpoints only inside the task box. The planners' frontiers are task-box cells,
            so they never send the vehicle to explore outside it; a scene open to the outside
            below the floor or beyond the box (the tunnel) would otherwise count the outside. */
        bool viewpoints_in_task_box{true};
    };

    /** \brief Volumes (m^3) of a problem's task box as the truth defines them. */
    struct ObservabilityReport
    {
        /** \brief Task box volume. */
        double task_box_m3{0};
        /** \brief Occupied truth cells in the task box. */
        double occupied_m3{0};
        /** \brief Free truth cells in the task box. */
        double free_m3{0};
        /** \brief Free cells of the task box the vehicle can reach. */
        double reachable_free_m3{0};
        /** \brief Cells of the task box that some ray from a reachable viewpoint crosses or hits:
            the most coverage any planner can report with a hit-only map (a sampled estimate,
            from below). */
        double observable_m3{0};
        /** \brief Viewpoints swept. */
        std::size_t viewpoints{0};
    };

    /** \brief Sweeps rays from a lattice of reachable viewpoints and counts what they see. */
    ObservabilityReport analyseObservability(const TruthGrid &truth, const Box3 &taskBox, const Eigen::Vector3d &start,
                                             const ObservabilityOptions &options = ObservabilityOptions());
}  // namespace ompl_scope
