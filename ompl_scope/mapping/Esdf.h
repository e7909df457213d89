/* ompl_scope: incremental Euclidean distance field of the exploration map (dynamicEDT3D). */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"

#include <cstddef>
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
        slab.

        Memory follows where the map changes, too: a column farther than the reach of
        DynamicEDT3D's waves from every cell an update changes (twice the saturation distance,
        plus the obstacle references the waves read) is packed at 4 bytes a cell instead of 25,
        losslessly, and unpacked before a change comes within that reach. The window of live
        columns moves with the changes, with a hysteresis so that it moves in steps. The distances
        are the same, bit for bit, as a fully live field's. */
    class Esdf
    {
    public:
        /** \brief Field over map's grid, saturating at maxDist metres; the window of live columns
            moves in steps of at least hysteresis metres. */
        Esdf(const ExplorationMap &map, double maxDist = 2.0, double hysteresis = 2.0);
        ~Esdf();
        /** \brief Back to the map's current state (distance 0 everywhere when nothing is free). */
        void reset();
        /** \brief The box the next updates are expected to change (the sensor's reach around the
            vehicle, say): the window of live columns covers it, so that turning on the spot packs
            and unpacks nothing. A hint only: changes outside it are handled all the same. */
        void setFocus(const CellBox &cells) { focus_ = cells; }
        /** \brief Applies the cells of update and re-propagates distances. */
        void update(const MapUpdate &update);
        /** \brief Distance at cell c (0 outside the grid). */
        double distance(const Cell &c) const;
        /** \brief distance(c + (0, 0, k step)) for k < count into out[k stride] (step > 0): one
            column's cells at the cost of a few reads each. */
        void distances(const Cell &c, int step, int count, double *out, std::ptrdiff_t stride) const;
        /** \brief Distance at the cell holding p. */
        double distanceAt(const Eigen::Vector3d &p) const { return distance(map_.geometry().cellOf(p)); }
        /** \brief Saturation distance (m). */
        double maxDistance() const { return maxDist_; }
        /** \brief AABB of the cells whose distance may have changed in the last update. */
        const CellBox &changedBox() const { return changed_; }
        /** \brief Cells the field is stored for (the free cells' box with slack and its shell;
            empty while nothing is free). */
        const CellBox &storedBox() const { return grid_; }
        /** \brief Numbers of live and of packed columns (the rest are shared); O(columns). */
        Eigen::Vector2i columnCounts() const;

    private:
        /** Grows box_ to hold need (with slack) and moves the field onto the new grid_. */
        void grow(const CellBox &need);
        /** Sets box_ to hold need (with slack on the sides it grows) and grid_ to match. */
        void fit(const CellBox &need);
        /** Packs the live columns out of reach of changes and unpacks those within it. */
        void keepLive(const CellBox &changes);

        const ExplorationMap &map_;
        double maxDist_;
        double hysteresis_;
        std::unique_ptr<EsdfGrid> edt_;
        CellBox box_;   // holds every cell that has been free since reset()
        CellBox grid_;  // box_ inflated by one cell, clipped to the map: the stored cells
        CellBox changed_;
        CellBox focus_;
        CellBox live_;  // grid-local: every live column is inside, every packed one outside
    };
}  // namespace ompl_scope
