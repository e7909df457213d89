/* ompl_scope: DynamicEDT3D with a movable grid, shared obstacle columns and packed columns. */
#pragma once

#include <dynamicEDT3D/dynamicEDT3D.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

namespace ompl_scope
{
    /** \brief DynamicEDT3D whose columns (the z runs of one x, y) take one of three forms.

        - Live: DynamicEDT3D's own 24-byte cells and grid flags, which its updates read and write.
        - Shared: far from every cell that has been free, the column points to one shared column of
          settled obstacles (no storage of its own).
        - Packed: a live column far from where the map changes is stored as 4 bytes a cell (the
          obstacle reference as an offset, the queueing state and the grid flag; the squared and
          real distances follow from the offset). Packing is lossless: a column whose state the
          code cannot hold is kept live, and unpack() restores the cells bit for bit.

        DynamicEDT3D reads and writes only near the cells an update changes (a raise or lower wave
        reaches no farther than about twice the saturation distance, and an inspected cell's
        obstacle reference no farther than the saturation distance beyond that), so a caller that
        unpacks every column within that reach of an update's cells before applying it gets the
        field a fully live grid would hold. Coordinates are grid-local. */
    class EsdfGrid : public DynamicEDT3D
    {
    public:
        /** \brief Empty grid saturating at maxDistSquared squared cells. */
        explicit EsdfGrid(int maxDistSquared) : DynamicEDT3D(maxDistSquared) {}
        ~EsdfGrid();

        /** \brief True when column x, y has live cells of its own. */
        bool live(int x, int y) const { return data[x][y] != settled_; }
        /** \brief True when column x, y is packed. */
        bool packed(int x, int y) const { return (bool)packed_[col(x, y)]; }

        /** \brief Gives a shared column live cells, settled obstacles (each its own obstacle). */
        void materialise(int x, int y);
        /** \brief Packs live column x, y; false (and the column stays live) when a cell's state
            does not fit the packed form. */
        bool pack(int x, int y);
        /** \brief Restores packed column x, y as a live column. */
        void unpack(int x, int y);
        /** \brief Number of live and packed columns. */
        Eigen::Vector2i columnCounts() const;

        /** \brief Distance (cells) of cell x, y, z in whichever form its column is. */
        float distanceOf(int x, int y, int z) const;
        /** \brief distanceOf(x, y, z0 + k step) for k < count into out[k], the column's form looked
            up once. */
        void distancesOf(int x, int y, int z0, int step, int count, float *out) const;

        /** \brief Re-allocates the grid as n cells with the old grid's cell 0 at off (>= 0), moving
            the old live and packed columns over one at a time (freed as they go). */
        void regrid(const Eigen::Vector3i &n, const Eigen::Vector3i &off);

        /** \brief After initializeMap: shares every column with no free cell in its 3 x 3
            neighbourhood. */
        void compact();

    private:
        std::size_t col(int x, int y) const { return (std::size_t)x * sizeY + y; }
        void makeShared(int nz);
        // The state initializeMap gives an obstacle with no free neighbour. In the shared column
        // the obstacle reference is not the cell's own, which DynamicEDT3D never reads there: its
        // cells have no free neighbour, so they are never queued, and propagation from a
        // neighbour finds distance 0 and writes the cell back unchanged.
        static dataCell settledCell(int x, int y, int z)
        {
            return dataCell{0.0f, x, y, z, 0, (char)fwProcessed, false};
        }
        bool encode(const dataCell &c, bool occupied, int x, int y, int z, std::uint32_t &out) const;
        dataCell decode(std::uint32_t v, int x, int y, int z) const;
        static bool sameCell(const dataCell &a, const dataCell &b);

        dataCell *settled_{nullptr};
        bool *settledMap_{nullptr};
        // One slot per column (x * sizeY + y); set for packed columns, whose data pointer is the
        // shared column so that DynamicEDT3D's destructor and bounds stay valid.
        std::vector<std::unique_ptr<std::uint32_t[]>> packed_;
    };
}  // namespace ompl_scope
