/* ompl_scope: incremental Euclidean distance field of the exploration map (dynamicEDT3D). */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"

#include <memory>

namespace ompl_scope
{
    class EsdfGrid;

    /** \brief Distance (m) from each cell centre to the nearest non-free cell centre (occupied or
        unknown: planning happens in known free space only), clamped at maxDist. Wraps dynamicEDT3D's
        DynamicEDT3D and feeds it only the cells each MapUpdate changed, so the brushfire work stays
        inside the changed region.

        Memory follows the known free space, not the map's box: every cell outside the bounding box
        of the free cells is an obstacle (distance 0), so the field is kept on that box (with slack)
        inflated by one cell, a shell of obstacle cells. The nearest obstacle of any cell inside
        clamps onto the shell no farther away, and cells beyond the shell are never queued by
        DynamicEDT3D (they have no free neighbour), so every cell holds exactly the state, hence the
        distance, a field over the whole map would hold. When an update frees a cell outside the
        box, the box grows by a slack (at least 0.5 m or a quarter of its extent per axis, clipped to
        the map) and the cells are moved column by column into the new grid (obstacle references
        shifted; new cells are settled obstacles, as they are in the whole-map field), so the
        field's history and its distances are unchanged and the transient cost is one column
        slab. */
    class Esdf
    {
    public:
        /** \brief Field over map's grid, saturating at maxDist metres. */
        Esdf(const ExplorationMap &map, double maxDist = 2.0);
        ~Esdf();
        /** \brief Back to the map's current state (distance 0 everywhere when nothing is free). */
        void reset();
        /** \brief Applies the cells of update and re-propagates distances. */
        void update(const MapUpdate &update);
        /** \brief Distance at cell c (0 outside the grid). */
        double distance(const Cell &c) const;
        /** \brief Distance at the cell holding p. */
        double distanceAt(const Eigen::Vector3d &p) const { return distance(map_.geometry().cellOf(p)); }
        /** \brief Saturation distance (m). */
        double maxDistance() const { return maxDist_; }
        /** \brief AABB of the cells whose distance may have changed in the last update. */
        const CellBox &changedBox() const { return changed_; }
        /** \brief Cells the field is stored for (the free cells' box with slack and its shell;
            empty while nothing is free). */
        const CellBox &storedBox() const { return grid_; }

    private:
        /** Grows box_ to hold need (with slack) and moves the field onto the new grid_. */
        void grow(const CellBox &need);
        /** Sets box_ to hold need (with slack on the sides it grows) and grid_ to match. */
        void fit(const CellBox &need);

        const ExplorationMap &map_;
        double maxDist_;
        std::unique_ptr<EsdfGrid> edt_;
        CellBox box_;   // holds every cell that has been free since reset()
        CellBox grid_;  // box_ inflated by one cell, clipped to the map: the stored cells
        CellBox changed_;
    };
}  // namespace ompl_scope
