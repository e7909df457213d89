/* ompl_scope: 3-D DDA (Amanatides & Woo) over the cells of a GridGeometry. */
#pragma once

#include "ompl_scope/world/Grid.h"

#include <cmath>
#include <limits>

namespace ompl_scope
{
    namespace detail
    {
        /** Amanatides & Woo set-up for the ray a + t d starting in cell c: per-axis step, the t of
            the first boundary crossing and the t between crossings. */
        inline void initDda(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &d, const Cell &c,
                            int step[3], double tMax[3], double tDelta[3])
        {
            for (int i = 0; i < 3; ++i)
            {
                if (d[i] > 0)
                {
                    step[i] = 1;
                    tDelta[i] = g.res / d[i];
                    tMax[i] = (g.origin[i] + (c[i] + 1) * g.res - a[i]) / d[i];
                }
                else if (d[i] < 0)
                {
                    step[i] = -1;
                    tDelta[i] = -g.res / d[i];
                    tMax[i] = (g.origin[i] + c[i] * g.res - a[i]) / d[i];
                }
                else
                {
                    step[i] = 0;
                    tDelta[i] = tMax[i] = std::numeric_limits<double>::infinity();
                }
            }
        }
    }  // namespace detail

    /** \brief Visits, in order, every cell the segment a-b passes through (a's cell first, b's last),
        calling visit(const Cell&) -> bool; stops early when visit returns false. Cells outside the
        grid are visited too: the caller decides what they mean. Returns false if stopped early. */
    template <typename Visit>
    bool traverseCells(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b, Visit &&visit)
    {
        Cell c = g.cellOf(a);
        const Cell last = g.cellOf(b);
        const Eigen::Vector3d d = b - a;
        int step[3];
        double tMax[3], tDelta[3];
        detail::initDda(g, a, d, c, step, tMax, tDelta);
        // The cell count bounds the loop even when rounding keeps us from hitting `last` exactly.
        int remaining = std::abs(last.x() - c.x()) + std::abs(last.y() - c.y()) + std::abs(last.z() - c.z());
        while (true)
        {
            if (!visit(c))
                return false;
            if (remaining-- <= 0)
                return true;
            int axis = (tMax[0] < tMax[1]) ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
            c[axis] += step[axis];
            tMax[axis] += tDelta[axis];
        }
    }
    /** \brief Clips segment a-b to box; false when it misses the box. On success a and b are
        moved onto the box (a nudged inwards along the segment so its cell is inside). */
    inline bool clipSegment(const Box3 &box, Eigen::Vector3d &a, Eigen::Vector3d &b)
    {
        double t0 = 0.0, t1 = 1.0;
        const Eigen::Vector3d d = b - a;
        for (int i = 0; i < 3; ++i)
        {
            if (std::abs(d[i]) < 1e-15)
            {
                if (a[i] < box.min[i] || a[i] > box.max[i])
                    return false;
                continue;
            }
            double ta = (box.min[i] - a[i]) / d[i], tb = (box.max[i] - a[i]) / d[i];
            if (ta > tb)
                std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            if (t0 > t1)
                return false;
        }
        const Eigen::Vector3d a0 = a;
        a = a0 + d * t0;
        b = a0 + d * t1;
        return true;
    }

    /** \brief Hot-path DDA for segments inside the grid: visit(std::size_t index, const Cell &c) -> bool
        for every cell from a's to b's, keeping the linear index incrementally (no bounds or index
        arithmetic per cell). The segment is clipped to the grid first; cells outside are never
        visited. Returns false if visit stopped it. */
    template <typename Visit>
    bool traverseGrid(const GridGeometry &g, Eigen::Vector3d a, Eigen::Vector3d b, Visit &&visit)
    {
        Box3 inner = g.bounds();
        const Eigen::Vector3d eps = Eigen::Vector3d::Constant(1e-9 * g.res);
        inner.min += eps;
        inner.max -= eps;
        if (!clipSegment(inner, a, b))
            return true;
        Cell c = g.cellOf(a).cwiseMax(Cell::Zero()).cwiseMin(g.dims - Cell::Ones());
        const Cell last = g.cellOf(b).cwiseMax(Cell::Zero()).cwiseMin(g.dims - Cell::Ones());
        const Eigen::Vector3d d = b - a;
        const std::ptrdiff_t stride[3] = {1, (std::ptrdiff_t)g.dims.x(), (std::ptrdiff_t)g.dims.x() * g.dims.y()};
        int step[3];
        double tMax[3], tDelta[3];
        detail::initDda(g, a, d, c, step, tMax, tDelta);
        std::size_t idx = g.index(c);
        int remaining = std::abs(last.x() - c.x()) + std::abs(last.y() - c.y()) + std::abs(last.z() - c.z());
        while (true)
        {
            if (!visit(idx, c))
                return false;
            if (remaining-- <= 0)
                return true;
            const int axis = (tMax[0] < tMax[1]) ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
            c[axis] += step[axis];
            // Rounding can step out of the grid on the last cells: stop there.
            if (c[axis] < 0 || c[axis] >= g.dims[axis])
                return true;
            idx += step[axis] * stride[axis];
            tMax[axis] += tDelta[axis];
        }
    }
    /** \brief Blocks of kBlock^3 cells over a grid, for skipping empty space in ray casts. */
    struct BlockGrid
    {
        /** \brief Cells per block edge. */
        static constexpr int kBlock = 4;
        /** \brief Number of blocks along x, y, z. */
        Eigen::Vector3i dims{0, 0, 0};
        /** \brief Blocks covering grid g. */
        static BlockGrid of(const GridGeometry &g)
        {
            BlockGrid b;
            b.dims = (g.dims + Cell::Constant(kBlock - 1)) / kBlock;
            return b;
        }
        /** \brief Number of blocks. */
        std::size_t size() const { return (std::size_t)dims.x() * dims.y() * dims.z(); }
        /** \brief Linear index of the block holding cell c (c inside the grid). */
        std::size_t indexOfCell(const Cell &c) const
        {
            return (std::size_t)(c.x() / kBlock) +
                   (std::size_t)dims.x() * ((std::size_t)(c.y() / kBlock) + (std::size_t)dims.y() * (c.z() / kBlock));
        }
    };

    /** \brief traverseGrid that jumps over every block for which skip(blockIndex) is true: cells
        in such blocks are not visited (the caller promises nothing happens there). Two-level DDA:
        a DDA over blocks, and inside each block that is not skipped a DDA over its cells, so a
        ray in open space costs a few instructions per block instead of per cell. The block of
        b's cell is never skipped. */
    template <typename Skip, typename Visit>
    bool traverseGridSkipping(const GridGeometry &g, const BlockGrid &blocks, Eigen::Vector3d a, Eigen::Vector3d b,
                              Skip &&skip, Visit &&visit)
    {
        Box3 inner = g.bounds();
        const Eigen::Vector3d eps = Eigen::Vector3d::Constant(1e-9 * g.res);
        inner.min += eps;
        inner.max -= eps;
        if (!clipSegment(inner, a, b))
            return true;
        constexpr int B = BlockGrid::kBlock;
        const Eigen::Vector3d d = b - a;
        const Cell last = g.cellOf(b).cwiseMax(Cell::Zero()).cwiseMin(g.dims - Cell::Ones());
        const Cell first = g.cellOf(a).cwiseMax(Cell::Zero()).cwiseMin(g.dims - Cell::Ones());
        const std::size_t lastBlock = blocks.indexOfCell(last);
        const double bres = g.res * B;
        // Block-level DDA state.
        int bc[3], bstep[3];
        double btMax[3], btDelta[3], cDelta[3];
        for (int i = 0; i < 3; ++i)
        {
            bc[i] = first[i] / B;
            if (d[i] > 0)
            {
                bstep[i] = 1;
                btDelta[i] = bres / d[i];
                cDelta[i] = g.res / d[i];
                btMax[i] = (g.origin[i] + (bc[i] + 1) * bres - a[i]) / d[i];
            }
            else if (d[i] < 0)
            {
                bstep[i] = -1;
                btDelta[i] = -bres / d[i];
                cDelta[i] = -g.res / d[i];
                btMax[i] = (g.origin[i] + bc[i] * bres - a[i]) / d[i];
            }
            else
            {
                bstep[i] = 0;
                btDelta[i] = cDelta[i] = btMax[i] = std::numeric_limits<double>::infinity();
            }
        }
        const std::size_t bsx = blocks.dims.x(), bsxy = (std::size_t)blocks.dims.x() * blocks.dims.y();
        double tEnter = 0.0;
        bool firstBlock = true;
        while (true)
        {
            const std::size_t bi = bc[0] + bsx * bc[1] + bsxy * bc[2];
            const int baxis = (btMax[0] < btMax[1]) ? (btMax[0] < btMax[2] ? 0 : 2) : (btMax[1] < btMax[2] ? 1 : 2);
            const double tExit = std::min(btMax[baxis], 1.0);
            if (bi == lastBlock || !skip(bi))
            {
                // Cells of this block between tEnter and tExit.
                int c[3];
                double tMax[3];
                const Eigen::Vector3d pe = a + d * tEnter;
                for (int i = 0; i < 3; ++i)
                {
                    c[i] = firstBlock ? first[i] : (int)std::floor((pe[i] - g.origin[i]) / g.res);
                    c[i] = std::clamp(c[i], bc[i] * B, std::min(bc[i] * B + B, g.dims[i]) - 1);
                    if (d[i] > 0)
                        tMax[i] = (g.origin[i] + (c[i] + 1) * g.res - a[i]) / d[i];
                    else if (d[i] < 0)
                        tMax[i] = (g.origin[i] + c[i] * g.res - a[i]) / d[i];
                    else
                        tMax[i] = std::numeric_limits<double>::infinity();
                }
                std::size_t idx = g.index(Cell(c[0], c[1], c[2]));
                const std::ptrdiff_t stride[3] = {1, (std::ptrdiff_t)g.dims.x(),
                                                  (std::ptrdiff_t)g.dims.x() * g.dims.y()};
                while (true)
                {
                    const Cell cell(c[0], c[1], c[2]);
                    if (!visit(idx, cell))
                        return false;
                    if (cell == last)
                        return true;
                    const int axis = (tMax[0] < tMax[1]) ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
                    if (tMax[axis] >= tExit)
                        break;  // the next cell is in the next block (or past b)
                    c[axis] += bstep[axis];
                    idx += bstep[axis] * stride[axis];
                    tMax[axis] += cDelta[axis];
                }
            }
            if (btMax[baxis] >= 1.0)
                return true;
            tEnter = btMax[baxis];
            bc[baxis] += bstep[baxis];
            if (bc[baxis] < 0 || bc[baxis] >= blocks.dims[baxis])
                return true;
            btMax[baxis] += btDelta[baxis];
            firstBlock = false;
        }
    }
}  // namespace ompl_scope
