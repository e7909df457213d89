/* ompl_scope: the live exploration map: a dense unknown/free/occupied grid with per-frame change sets. */
#pragma once

#include "ompl_scope/sensing/DepthFrame.h"
#include "ompl_scope/util/WorkerPool.h"
#include "ompl_scope/world/BlockDistance.h"
#include "ompl_scope/world/BlockRaycast.h"
#include "ompl_scope/world/Grid.h"
#include "ompl_scope/world/Raycast.h"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace ompl_scope
{
    /** \brief State of one voxel of the exploration map. */
    enum class Voxel : std::uint8_t
    {
        Unknown = 0,
        Free = 1,
        Occupied = 2
    };

    /** \brief What one integrate() call changed. */
    struct MapUpdate
    {
        /** \brief Linear indices of the cells whose state changed in this frame. */
        std::vector<std::size_t> changed;
        /** \brief AABB of the changed cells (empty when nothing changed). */
        CellBox box;
        /** \brief Adds u's cells and box: the changes of several frames as one update (a cell
            changed twice is listed twice, which every consumer reads as one change). */
        void append(const MapUpdate &u)
        {
            changed.insert(changed.end(), u.changed.begin(), u.changed.end());
            box.extend(u.box);
        }
    };

    /** \brief Dense voxel map of unknown / free / occupied over fixed bounds. Integration casts
        every ray with a 3-D DDA: cells passed become free unless already occupied, the end cell of
        a hit becomes occupied (a hit wins over free within and across frames, so perfect-sensor
        surfaces are never erased). Coverage counts known cells in the task box. */
    class ExplorationMap
    {
    public:
        /** \brief Empty (all unknown) map over geom; task is the coverage/frontier box. */
        ExplorationMap(const GridGeometry &geom, const Box3 &task);

        /** \brief Grid geometry. */
        const GridGeometry &geometry() const { return geom_; }
        /** \brief Task box (m). */
        const Box3 &taskBox() const { return task_; }
        /** \brief Task box as cells (inclusive, clipped to the grid). */
        const CellBox &taskCells() const { return taskCells_; }

        /** \brief State of c; cells outside the grid read as Occupied (the map edge is a wall). */
        Voxel state(const Cell &c) const { return geom_.inside(c) ? (Voxel)cells_[geom_.index(c)] : Voxel::Occupied; }
        /** \brief State by linear index (inside cells only). */
        Voxel state(std::size_t i) const { return (Voxel)cells_[i]; }
        /** \brief State of the cell holding p. */
        Voxel stateAt(const Eigen::Vector3d &p) const { return state(geom_.cellOf(p)); }
        /** \brief Sets one cell (recorded in the pending change set until commit()). */
        void set(const Cell &c, Voxel v);
        /** \brief Ends a batch of set() calls: the pending changes become lastUpdate(). */
        const MapUpdate &commit();
        /** \brief Back to all unknown. */
        void reset();

        /** \brief Casts the rays of a frame; returns the cells it changed and their AABB. */
        const MapUpdate &integrate(const DepthFrame &frame);
        /** \brief Traverses the rays of integrate() on these threads (null: the caller's only); the
            map and the order of the change set do not depend on it. The pool must outlive the map
            or be reset to null. */
        void setWorkers(WorkerPool *workers) { workers_ = workers; }
        /** \brief The last update (as returned by integrate). */
        const MapUpdate &lastUpdate() const { return update_; }

        /** \brief Known (free or occupied) cells inside the task box. */
        std::size_t knownInTask() const { return knownInTask_; }
        /** \brief Coverage in m^3: known cells in the task box times the voxel volume. */
        double coverage() const { return knownInTask_ * geom_.res * geom_.res * geom_.res; }
        /** \brief Raw states, indexed by GridGeometry::index. */
        const std::vector<std::uint8_t> &data() const { return cells_; }

        /** \brief True when the segment a-b crosses only free cells (DDA over every cell touched). */
        bool segmentFree(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const;
        /** \brief True when every cell within radius r of p is free (unknown and occupied are not). */
        bool sphereFree(const Eigen::Vector3d &p, double r) const;

        /** \brief Keeps, for every cell, the number of non-free cells a sphere of radius r at its
            centre overlaps, updated with every change; makes cellSafe() O(1). Call before use. */
        void trackClearance(double r);
        /** \brief Radius given to trackClearance (0 when not tracking). */
        double clearanceRadius() const { return clearR_; }
        /** \brief True when a sphere of clearanceRadius() at c's centre overlaps only free cells. */
        bool cellSafe(const Cell &c) const
        {
            if (!geom_.inside(c))
                return false;
            const std::size_t i = geom_.index(c);
            return (clear16_.empty() ? clear8_[i] : clear16_[i]) == 0;
        }
        /** \brief With cellSafe(c) and cellSafe(c + d): true when the whole capsule of
            clearanceRadius() from c's centre to the centre of its neighbour c + d (d in
            {-1, 0, 1}^3) overlaps only free cells (the cells the two spheres miss, on diagonal
            steps, are checked here). */
        bool stepSafe(const Cell &c, const Cell &d) const;

    private:
        void record(std::size_t i, Voxel before, Voxel after, const Cell &c);
        /** Traverses rays [r0, r1) of frame, calling emit(index, cell, hitEnd) for each cell the
            ray may change (unknown ones it passes, and a hit's end cell); reads the map only. */
        template <typename Emit>
        void castRays(const DepthFrame &frame, std::size_t r0, std::size_t r1, Emit &&emit) const;
        /** Applies one emitted cell to the map as a sequential cast would. */
        template <typename CellOf>
        void apply(std::size_t i, bool hitEnd, CellOf &&cellOf);

        GridGeometry geom_;
        Box3 task_;
        CellBox taskCells_;
        std::vector<std::uint8_t> cells_;
        // stamp_[i] == mark_: cell i is in the pending change set. One byte a cell: mark_ runs
        // through 1..255 with the frames, and stamp_ is cleared when it wraps.
        std::vector<std::uint8_t> stamp_;
        std::uint8_t mark_{1};
        std::size_t knownInTask_{0};
        MapUpdate update_;
        MapUpdate pending_;
        double clearR_{0.0};
        std::vector<Cell> stencil_;                      // offsets a sphere at a cell centre overlaps
        std::array<std::vector<Cell>, 27> stepStencil_;  // per lattice step: the swept cells the end spheres miss
        std::vector<std::ptrdiff_t> stencilIndex_;       // the same offsets as linear index steps
        CellBox stencilInner_;                           // cells whose whole stencil lies in the grid
        // Non-free cells in each cell's stencil: clear8_ when the stencil has at most 255 cells,
        // else clear16_ (the other one empty).
        std::vector<std::uint8_t> clear8_;
        std::vector<std::uint16_t> clear16_;
        template <typename C>
        void initCounts(std::vector<C> &counts);
        template <typename C>
        void addToStencils(std::vector<C> &counts, std::size_t i, const Cell &c, int delta);
        void resetBlocks();

        // Rays skip blocks without unknown cells: casting through them would change nothing.
        BlockRaycaster caster_;
        std::vector<std::uint8_t> blockUnknown_;  // unknown inside cells per block
        BlockDistance knownDist_;                 // per block: distance to the nearest one with unknown cells
        CellBox newlyKnown_;                      // blocks (block coordinates) that became fully known since commit()

        WorkerPool *workers_{nullptr};
        static constexpr std::size_t kHitEndBit = std::size_t(1) << (8 * sizeof(std::size_t) - 1);
        std::vector<std::vector<std::size_t>> touches_;  // per part: cells to apply (hit ends flagged)
    };
}  // namespace ompl_scope
