#include "ompl_scope/mapping/ExplorationMap.h"

#include "ompl_scope/mapping/Stencil.h"
#include "ompl_scope/world/Raycast.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    namespace
    {
        // Cap of the map's block distances: 1 (a step per fully known block, no jumps), for the
        // camera's reason (sensing/DepthCamera.cpp); cap 4 takes 17 % more instructions per frame
        // in integrate() over the same flight, its wider refresh included.
        constexpr int kKnownCap = 1;
    }  // namespace

    ExplorationMap::ExplorationMap(const GridGeometry &geom, const Box3 &task)
      : geom_(geom)
      , task_(task)
      , cells_(geom.size(), (std::uint8_t)Voxel::Unknown)
      , stamp_(geom.size(), 0)
      , caster_(geom)
      , knownDist_(caster_.blocks(), kKnownCap)
    {
        resetBlocks();
        // A cell counts for coverage when its centre lies in the task box (boundary included):
        // centre_i = origin + (i + 0.5) res, so i ranges over [ceil(lo), floor(hi)].
        for (int a = 0; a < 3; ++a)
        {
            taskCells_.min[a] = (int)std::ceil((task.min[a] - geom.origin[a]) / geom.res - 0.5 - 1e-9);
            taskCells_.max[a] = (int)std::floor((task.max[a] - geom.origin[a]) / geom.res - 0.5 + 1e-9);
        }
        taskCells_ = taskCells_.clipped(geom);
    }

    void ExplorationMap::reset()
    {
        std::fill(cells_.begin(), cells_.end(), (std::uint8_t)Voxel::Unknown);
        std::fill(stamp_.begin(), stamp_.end(), 0);
        mark_ = 1;
        knownInTask_ = 0;
        resetBlocks();
        update_ = MapUpdate();
        pending_ = MapUpdate();
        if (clearR_ > 0)
        {
            std::fill(clear8_.begin(), clear8_.end(), (std::uint8_t)stencil_.size());
            std::fill(clear16_.begin(), clear16_.end(), (std::uint16_t)stencil_.size());
        }
    }

    void ExplorationMap::resetBlocks()
    {
        // Every inside cell unknown (blocks on the far faces of the grid hold fewer than 64).
        const BlockGrid &blocks = caster_.blocks();
        constexpr int B = BlockGrid::kBlock;
        blockUnknown_.resize(blocks.size());
        for (int z = 0; z < blocks.dims.z(); ++z)
            for (int y = 0; y < blocks.dims.y(); ++y)
                for (int x = 0; x < blocks.dims.x(); ++x)
                    blockUnknown_[blocks.indexOfCell(Cell(x * B, y * B, z * B))] =
                        (std::uint8_t)(std::min(B, geom_.dims.x() - x * B) * std::min(B, geom_.dims.y() - y * B) *
                                       std::min(B, geom_.dims.z() - z * B));
        knownDist_.clear();
        newlyKnown_ = CellBox();
    }

    void ExplorationMap::trackClearance(double r)
    {
        clearR_ = r;
        stencil_ = sphereStencil(r, geom_.res);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                {
                    const Cell d(dx, dy, dz);
                    stepStencil_[stepIndex(d)] =
                        d.isZero() ? std::vector<Cell>() : stepStencil(d, r, geom_.res, stencil_);
                }
        // The stencil as index steps, for cells far enough from the faces that no bounds check is needed.
        stencilIndex_.clear();
        Cell ext = Cell::Zero();
        for (const Cell &o : stencil_)
        {
            stencilIndex_.push_back((std::ptrdiff_t)o.x() +
                                    (std::ptrdiff_t)geom_.dims.x() * (o.y() + (std::ptrdiff_t)geom_.dims.y() * o.z()));
            ext = ext.cwiseMax(o.cwiseAbs());
        }
        stencilInner_ = CellBox{ext, geom_.dims - Cell::Ones() - ext};
        // Counts over the current states (cells outside the grid count as non-free forever): every
        // stencil cell non-free, less one per free cell in it. A new map has no free cell, so this
        // costs one pass instead of one stencil per cell.
        // One byte a count when the stencil has at most 255 cells, else two.
        clear8_.clear();
        clear16_.clear();
        if (stencil_.size() <= 255)
            initCounts(clear8_);
        else
            initCounts(clear16_);
    }

    template <typename C>
    void ExplorationMap::initCounts(std::vector<C> &counts)
    {
        counts.assign(geom_.size(), (C)stencil_.size());
        for (std::size_t i = 0; i < geom_.size(); ++i)
            if ((Voxel)cells_[i] == Voxel::Free)
            {
                const Cell c = geom_.cellOfIndex(i);
                for (const Cell &o : stencil_)
                {
                    const Cell q = c - o;
                    if (geom_.inside(q))
                        --counts[geom_.index(q)];
                }
            }
    }

    template <typename C>
    void ExplorationMap::addToStencils(std::vector<C> &counts, std::size_t i, const Cell &c, int delta)
    {
        if (stencilInner_.contains(c))
        {
            C *base = counts.data() + i;
            for (std::ptrdiff_t o : stencilIndex_)
                base[-o] += delta;
        }
        else
            for (const Cell &o : stencil_)
            {
                const Cell q = c - o;
                if (geom_.inside(q))
                    counts[geom_.index(q)] += delta;
            }
    }

    void ExplorationMap::record(std::size_t i, Voxel before, Voxel after, const Cell &c)
    {
        cells_[i] = (std::uint8_t)after;
        if (clearR_ > 0 && (before == Voxel::Free) != (after == Voxel::Free))
        {
            // The cell entered or left the stencils of the cells around it.
            const int delta = after == Voxel::Free ? -1 : 1;
            if (clear16_.empty())
                addToStencils(clear8_, i, c, delta);
            else
                addToStencils(clear16_, i, c, delta);
        }
        if ((before == Voxel::Unknown) != (after == Voxel::Unknown))
        {
            std::uint8_t &unknown = blockUnknown_[caster_.blocks().indexOfCell(c)];
            if (before == Voxel::Unknown)
            {
                if (--unknown == 0)
                    newlyKnown_.extend(Cell(c / BlockGrid::kBlock));
            }
            else if (unknown++ == 0)
                knownDist_.block(Cell(c / BlockGrid::kBlock));
            if (taskCells_.contains(c))
            {
                if (before == Voxel::Unknown)
                    ++knownInTask_;
                else
                    --knownInTask_;
            }
        }
        if (stamp_[i] != mark_)
        {
            stamp_[i] = mark_;
            pending_.changed.push_back(i);
            pending_.box.extend(c);
        }
    }

    void ExplorationMap::set(const Cell &c, Voxel v)
    {
        if (!geom_.inside(c))
            return;
        const std::size_t i = geom_.index(c);
        const Voxel before = (Voxel)cells_[i];
        if (before != v)
            record(i, before, v, c);
    }

    template <typename Emit>
    void ExplorationMap::castRays(const DepthFrame &frame, std::size_t r0, std::size_t r1, Emit &&emit) const
    {
        const std::uint8_t *cells = cells_.data();
        for (std::size_t r = r0; r < r1; ++r)
        {
            const Eigen::Vector3d end = frame.ends[r].cast<double>();
            const Cell endCell = geom_.cellOf(end);
            // Linear index of the end cell; no inside cell has it when the end lies outside.
            const std::size_t endIdx = geom_.inside(endCell) ? geom_.index(endCell) : (std::size_t)-1;
            const bool hit = frame.hit[r] != 0;
            // All-free blocks are jumped over: marking their cells free again would change nothing.
            caster_.traverse(
                frame.origin, end, [&](std::size_t b) { return knownDist_[b]; },
                [&](std::size_t i, const Cell &c)
                {
                    if (hit && i == endIdx)
                    {
                        emit(i, c, true);
                        return false;
                    }
                    // Only unknown cells can change: known ones stay known within a frame.
                    if (cells[i] == (std::uint8_t)Voxel::Unknown)
                        emit(i, c, false);
                    return true;
                });
        }
    }

    template <typename CellOf>
    void ExplorationMap::apply(std::size_t i, bool hitEnd, CellOf &&cellOf)
    {
        // A hit wins over free; a pass frees unknown cells only.
        const Voxel before = (Voxel)cells_[i];
        if (hitEnd ? before != Voxel::Occupied : before == Voxel::Unknown)
            record(i, before, hitEnd ? Voxel::Occupied : Voxel::Free, cellOf());
    }

    const MapUpdate &ExplorationMap::integrate(const DepthFrame &frame)
    {
        const std::size_t n = frame.ends.size();
        if (!workers_ || workers_->size() <= 1)
        {
            castRays(frame, 0, n,
                     [this](std::size_t i, const Cell &c, bool hitEnd)
                     {
                         apply(i, hitEnd, [&c]() -> const Cell & { return c; });
                     });
            return commit();
        }
        // Two passes with the same result: the rays are traversed in parallel against the map as
        // it was before the frame (nothing a ray changes alters another's traversal: the skip
        // distances change only at commit()), each part collecting the cells it may change; then
        // the parts are applied in ray order, as one thread would have. A cell several rays pass
        // is collected by each of them and applied once.
        touches_.resize(workers_->size());
        workers_->parallelFor(n,
                              [&](unsigned part, std::size_t r0, std::size_t r1)
                              {
                                  std::vector<std::size_t> &out = touches_[part];
                                  out.clear();
                                  castRays(frame, r0, r1,
                                           [&out](std::size_t i, const Cell &, bool hitEnd)
                                           { out.push_back(hitEnd ? (i | kHitEndBit) : i); });
                              });
        for (const std::vector<std::size_t> &part : touches_)
            for (std::size_t t : part)
            {
                const std::size_t i = t & ~kHitEndBit;
                apply(i, (t & kHitEndBit) != 0, [&]() { return geom_.cellOfIndex(i); });
            }
        return commit();
    }

    const MapUpdate &ExplorationMap::commit()
    {
        if (!newlyKnown_.empty())
        {
            // Distances grow around blocks that became fully known (cells within the cap of them).
            const Cell m = Cell::Constant(knownDist_.cap() - 1);
            knownDist_.refresh(newlyKnown_.min - m, newlyKnown_.max + m,
                               [&](std::size_t b) { return blockUnknown_[b] == 0; });
            newlyKnown_ = CellBox();
        }
        update_ = std::move(pending_);
        pending_ = MapUpdate();
        if (++mark_ == 0)
        {
            std::fill(stamp_.begin(), stamp_.end(), 0);
            mark_ = 1;
        }
        return update_;
    }

    bool ExplorationMap::segmentFree(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
    {
        const std::uint8_t *cells = cells_.data();
        return traverseCellsInGrid(geom_, a, b,
                                   [cells](std::size_t i) { return cells[i] == (std::uint8_t)Voxel::Free; });
    }

    bool ExplorationMap::sphereFree(const Eigen::Vector3d &p, double r) const
    {
        if (r == clearR_ && r > 0)
        {
            const Cell c = geom_.cellOf(p);
            if ((geom_.center(c) - p).squaredNorm() < 1e-12)
                return cellSafe(c);
        }
        const Cell lo = geom_.cellOf(p - Eigen::Vector3d::Constant(r));
        const Cell hi = geom_.cellOf(p + Eigen::Vector3d::Constant(r));
        const double r2 = r * r;
        // Squared distance from p to cell c's box: only cells the sphere overlaps count.
        const auto overlaps = [&](const Cell &c)
        {
            const Eigen::Vector3d cmin = geom_.origin + geom_.res * c.cast<double>();
            const Eigen::Vector3d q = p.cwiseMax(cmin).cwiseMin(cmin + Eigen::Vector3d::Constant(geom_.res));
            return (q - p).squaredNorm() < r2;
        };
        if (geom_.inside(lo) && geom_.inside(hi))
        {
            // The whole box is inside the grid: read the rows directly, the same cells in the same
            // order as below (most are free, and a free cell needs no distance).
            const std::size_t nx = (std::size_t)geom_.dims.x(), nxy = nx * (std::size_t)geom_.dims.y();
            for (int z = lo.z(); z <= hi.z(); ++z)
                for (int y = lo.y(); y <= hi.y(); ++y)
                {
                    const std::uint8_t *row = cells_.data() + (std::size_t)z * nxy + (std::size_t)y * nx;
                    for (int x = lo.x(); x <= hi.x(); ++x)
                        if (row[x] != (std::uint8_t)Voxel::Free && overlaps(Cell(x, y, z)))
                            return false;
                }
            return true;
        }
        for (int z = lo.z(); z <= hi.z(); ++z)
            for (int y = lo.y(); y <= hi.y(); ++y)
                for (int x = lo.x(); x <= hi.x(); ++x)
                {
                    const Cell c(x, y, z);
                    // Most cells are free: their state is cheaper to read than their distance.
                    if (state(c) == Voxel::Free)
                        continue;
                    if (overlaps(c))
                        return false;
                }
        return true;
    }

    bool ExplorationMap::stepSafe(const Cell &c, const Cell &d) const
    {
        for (const Cell &o : stepStencil_[stepIndex(d)])
            if (state(Cell(c + o)) != Voxel::Free)
                return false;
        return true;
    }
}  // namespace ompl_scope
