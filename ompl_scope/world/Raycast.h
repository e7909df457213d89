/* ompl_scope: 3-D DDA (Amanatides & Woo) over the cells of a GridGeometry. */
#pragma once

#include "ompl_scope/world/Grid.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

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

        /** The DDA state of traverseCells and traverseCellsInGrid at a's cell: the cell, the
            initDda terms and the number of steps to b's cell (which bounds the walk even when
            rounding keeps it from hitting b's cell exactly). */
        struct DdaStart
        {
            Cell c;
            int step[3];
            double tMax[3], tDelta[3];
            int remaining;
            DdaStart(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b) : c(g.cellOf(a))
            {
                const Cell last = g.cellOf(b);
                initDda(g, a, b - a, c, step, tMax, tDelta);
                remaining = std::abs(last.x() - c.x()) + std::abs(last.y() - c.y()) + std::abs(last.z() - c.z());
            }
        };

        /** Liang-Barsky slab clip of a + t D, t in [t0, t1], to the box [lo, hi]; false when the
            segment misses it. One home for clipSegment and BlockRaycaster's per-ray set-up. */
        inline bool clipSlabs(const double lo[3], const double hi[3], const double a[3], const double D[3], double &t0,
                              double &t1)
        {
            for (int i = 0; i < 3; ++i)
            {
                if (std::abs(D[i]) < 1e-15)
                {
                    if (a[i] < lo[i] || a[i] > hi[i])
                        return false;
                    continue;
                }
                double ta = (lo[i] - a[i]) / D[i], tb = (hi[i] - a[i]) / D[i];
                if (ta > tb)
                    std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
                if (t0 > t1)
                    return false;
            }
            return true;
        }
    }  // namespace detail

    /** \brief Visits, in order, every cell the segment a-b passes through (a's cell first, b's last),
        calling visit(const Cell&) -> bool; stops early when visit returns false. Cells outside the
        grid are visited too: the caller decides what they mean. Returns false if stopped early. */
    template <typename Visit>
    bool traverseCells(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b, Visit &&visit)
    {
        detail::DdaStart s(g, a, b);
        while (true)
        {
            if (!visit(s.c))
                return false;
            if (s.remaining-- <= 0)
                return true;
            int axis = (s.tMax[0] < s.tMax[1]) ? (s.tMax[0] < s.tMax[2] ? 0 : 2) : (s.tMax[1] < s.tMax[2] ? 1 : 2);
            s.c[axis] += s.step[axis];
            s.tMax[axis] += s.tDelta[axis];
        }
    }
    /** \brief traverseCells for callers to whom leaving the grid ends the walk: visit(std::size_t
        index) -> bool for each cell, in traverseCells' order and with its arithmetic, the linear
        index kept incrementally. Returns false when visit stops it or a cell lies outside the
        grid, true when b's cell is reached. */
    template <typename Visit>
    bool traverseCellsInGrid(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b, Visit &&visit)
    {
        const detail::DdaStart s(g, a, b);
        if (!g.inside(s.c))
            return false;
        const Cell &c = s.c;
        const int *step = s.step;
        const double *tDelta = s.tDelta;
        int remaining = s.remaining;
        int cx = c.x(), cy = c.y(), cz = c.z();
        const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
        // Signed index steps, applied with wrap-around to size_t.
        const std::size_t ix = (std::size_t)(std::ptrdiff_t)step[0], iy = (std::size_t)((std::ptrdiff_t)step[1] * nx),
                          iz = (std::size_t)((std::ptrdiff_t)step[2] * nx * ny);
        std::size_t idx = g.index(c);
        double tx = s.tMax[0], ty = s.tMax[1], tz = s.tMax[2];
        while (true)
        {
            if (!visit(idx))
                return false;
            if (remaining-- <= 0)
                return true;
            if (tx < ty && tx < tz)
            {
                cx += step[0];
                if ((unsigned)cx >= (unsigned)nx)
                    return false;
                idx += ix;
                tx += tDelta[0];
            }
            else if (!(tx < ty) && ty < tz)
            {
                cy += step[1];
                if ((unsigned)cy >= (unsigned)ny)
                    return false;
                idx += iy;
                ty += tDelta[1];
            }
            else
            {
                cz += step[2];
                if ((unsigned)cz >= (unsigned)nz)
                    return false;
                idx += iz;
                tz += tDelta[2];
            }
        }
    }
    /** \brief Clips segment a-b to box; false when it misses the box. On success a and b are
        moved onto the box (a nudged inwards along the segment so its cell is inside). */
    inline bool clipSegment(const Box3 &box, Eigen::Vector3d &a, Eigen::Vector3d &b)
    {
        double t0 = 0.0, t1 = 1.0;
        const Eigen::Vector3d d = b - a;
        const double lo[3] = {box.min[0], box.min[1], box.min[2]}, hi[3] = {box.max[0], box.max[1], box.max[2]};
        const double pa[3] = {a[0], a[1], a[2]}, pd[3] = {d[0], d[1], d[2]};
        if (!detail::clipSlabs(lo, hi, pa, pd, t0, t1))
            return false;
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
}  // namespace ompl_scope
