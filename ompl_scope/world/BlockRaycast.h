/* ompl_scope: ray traversal that jumps through blocks of cells in which nothing is to be done
   (the distances it jumps on: world/BlockDistance.h). */
#pragma once

#include "ompl_scope/world/Raycast.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <utility>

namespace ompl_scope
{
    /** \brief Two-level DDA over a grid and its BlockGrid: a DDA over blocks, and inside each
        block that is not skipped a DDA over its cells. traverse() asks skipDist(blockIndex) for
        each block: 0 means go through its cells, k >= 1 that nothing is to be done in it nor in
        any block within Chebyshev distance k - 1 (a BlockDistance), so the ray leaves that cube
        of blocks in one jump. A ray in open space costs a few jumps instead of a step per cell.
        The grid's constants are computed once, at construction. */
    class BlockRaycaster
    {
    public:
        /** \brief Caster over an empty grid. */
        BlockRaycaster() = default;
        /** \brief Caster over grid g. */
        explicit BlockRaycaster(const GridGeometry &g) : g_(g), blocks_(BlockGrid::of(g))
        {
            const double eps = 1e-9 * g.res, m = 1e-4 * g.res;
            for (int i = 0; i < 3; ++i)
            {
                lo_[i] = g.origin[i] + eps;
                hi_[i] = (g.origin[i] + g.res * (double)g.dims[i]) - eps;
                loIn_[i] = lo_[i] + m;
                hiIn_[i] = hi_[i] - m;
            }
        }
        /** \brief The grid. */
        const GridGeometry &geometry() const { return g_; }
        /** \brief Its blocks. */
        const BlockGrid &blocks() const { return blocks_; }

        /** \brief Visits, in order, visit(std::size_t index, const Cell &c) -> bool, the cells of
            segment a-b clipped to the grid that lie in blocks it does not skip (see the class);
            the block of b's cell is never skipped. Returns false if visit stopped it. */
        template <typename SkipDist, typename Visit>
        bool traverse(const Eigen::Vector3d &a0, const Eigen::Vector3d &b0, SkipDist &&skipDist, Visit &&visit) const;

    private:
        /** Per-ray constants: the clipped segment a + t d (t in [0, 1]), its end cells, steps. */
        struct Ray
        {
            double a[3], d[3], cDelta[3];
            int first[3], lb[3], step[3];
            std::size_t cstep[3];  // signed cell-index steps, applied with wrap-around
            std::size_t lastIdx;
        };
        enum
        {
            kStopped = 0,  // visit returned false
            kDone = 1,     // b's cell visited
            kGoOn = 2      // the ray left the block
        };

        /** Clips a0-b0 to the grid shrunk by a hair (clipSegment's arithmetic; a segment well inside
            keeps t0 = 0 and t1 = 1, which the shortcut computes) and fills r; false when it misses. */
        bool setup(const Eigen::Vector3d &a0, const Eigen::Vector3d &b0, Ray &r) const
        {
            const GridGeometry &g = g_;
            double D[3], b[3];
            bool inside = true;
            for (int i = 0; i < 3; ++i)
            {
                D[i] = b0[i] - a0[i];
                inside = inside && a0[i] > loIn_[i] && a0[i] < hiIn_[i] && b0[i] > loIn_[i] && b0[i] < hiIn_[i];
            }
            double t0 = 0.0, t1 = 1.0;
            const double pa[3] = {a0[0], a0[1], a0[2]};
            if (!inside && !detail::clipSlabs(lo_, hi_, pa, D, t0, t1))
                return false;
            int last[3];
            for (int i = 0; i < 3; ++i)
            {
                r.a[i] = inside ? a0[i] : a0[i] + D[i] * t0;
                b[i] = inside ? a0[i] + D[i] : a0[i] + D[i] * t1;
                r.d[i] = b[i] - r.a[i];
                r.first[i] = std::clamp(detail::floorInt((r.a[i] - g.origin[i]) / g.res), 0, g.dims[i] - 1);
                last[i] = std::clamp(detail::floorInt((b[i] - g.origin[i]) / g.res), 0, g.dims[i] - 1);
                r.lb[i] = last[i] / BlockGrid::kBlock;
                r.step[i] = r.d[i] > 0 ? 1 : (r.d[i] < 0 ? -1 : 0);
                r.cDelta[i] = r.d[i] > 0 ? g.res / r.d[i] :
                                           (r.d[i] < 0 ? -g.res / r.d[i] : std::numeric_limits<double>::infinity());
            }
            const std::ptrdiff_t sx = g.dims.x(), sxy = sx * g.dims.y();
            r.cstep[0] = (std::size_t)(std::ptrdiff_t)r.step[0];
            r.cstep[1] = (std::size_t)(r.step[1] * sx);
            r.cstep[2] = (std::size_t)(r.step[2] * sxy);
            r.lastIdx =
                (std::size_t)last[0] + (std::size_t)sx * (std::size_t)last[1] + (std::size_t)sxy * (std::size_t)last[2];
            return true;
        }

        /** Visits the cells of block bc between tEnter and tExit; kStopped, kDone or kGoOn. */
        template <typename Visit>
        int cells(const Ray &r, const int bc[3], double tEnter, double tExit, Visit &visit) const;

        /** Moves the block DDA state out of the cube of half-size h (blocks) around block bc, which
            the ray is in at tEnter: to the block beyond the face it leaves by, the crossing times
            recomputed there. False (nothing changed) when rounding puts that exit before tEnter. */
        bool jump(int h, const Ray &r, int bc[3], double btMax[3], double &tEnter) const
        {
            const double bres = g_.res * BlockGrid::kBlock;
            double T[3];
            for (int i = 0; i < 3; ++i)
                T[i] = r.step[i] == 0 ?
                           std::numeric_limits<double>::infinity() :
                           (g_.origin[i] + (bc[i] + (r.step[i] > 0 ? h + 1 : -h)) * bres - r.a[i]) / r.d[i];
            const int e = (T[0] < T[1]) ? (T[0] < T[2] ? 0 : 2) : (T[1] < T[2] ? 1 : 2);
            const double t = T[e];
            if (!(t > tEnter))
                return false;
            for (int i = 0; i < 3; ++i)
            {
                if (r.step[i] == 0)
                    continue;
                int nb;
                if (i == e)
                    nb = bc[i] + r.step[i] * (h + 1);
                else
                {
                    nb = detail::floorInt(((r.a[i] + r.d[i] * t) - g_.origin[i]) / bres);
                    nb = r.step[i] > 0 ? std::clamp(nb, bc[i], bc[i] + h) : std::clamp(nb, bc[i] - h, bc[i]);
                }
                bc[i] = nb;
                btMax[i] = (g_.origin[i] + (r.step[i] > 0 ? nb + 1 : nb) * bres - r.a[i]) / r.d[i];
            }
            tEnter = t;
            return true;
        }

        GridGeometry g_;
        BlockGrid blocks_;
        double lo_[3]{}, hi_[3]{};      // the grid shrunk by a hair: segments are clipped to it
        double loIn_[3]{}, hiIn_[3]{};  // well inside that: no clipping needed
    };

    template <typename SkipDist, typename Visit>
    bool BlockRaycaster::traverse(const Eigen::Vector3d &a0, const Eigen::Vector3d &b0, SkipDist &&skipDist,
                                  Visit &&visit) const
    {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        const double bres = g_.res * BlockGrid::kBlock;
        Ray r;
        if (!setup(a0, b0, r))
            return true;
        // Block DDA state, in scalars so that the loop over skipped blocks stays in registers.
        int bc[3];
        double btMax[3], btDelta[3];
        for (int i = 0; i < 3; ++i)
        {
            bc[i] = r.first[i] / BlockGrid::kBlock;
            if (r.step[i] > 0)
            {
                btDelta[i] = bres / r.d[i];
                btMax[i] = (g_.origin[i] + (bc[i] + 1) * bres - r.a[i]) / r.d[i];
            }
            else if (r.step[i] < 0)
            {
                btDelta[i] = -bres / r.d[i];
                btMax[i] = (g_.origin[i] + bc[i] * bres - r.a[i]) / r.d[i];
            }
            else
                btDelta[i] = btMax[i] = kInf;
        }
        const std::size_t bsx = (std::size_t)blocks_.dims.x(), bsxy = bsx * (std::size_t)blocks_.dims.y();
        const std::size_t lastBlock = (std::size_t)r.lb[0] + bsx * (std::size_t)r.lb[1] + bsxy * (std::size_t)r.lb[2];
        const std::size_t bix = (std::size_t)(std::ptrdiff_t)r.step[0],
                          biy = (std::size_t)((std::ptrdiff_t)r.step[1] * (std::ptrdiff_t)bsx),
                          biz = (std::size_t)((std::ptrdiff_t)r.step[2] * (std::ptrdiff_t)bsxy);
        const unsigned nbx = (unsigned)blocks_.dims.x(), nby = (unsigned)blocks_.dims.y(),
                       nbz = (unsigned)blocks_.dims.z();
        int bcx = bc[0], bcy = bc[1], bcz = bc[2];
        double btx = btMax[0], bty = btMax[1], btz = btMax[2];
        const double bdx = btDelta[0], bdy = btDelta[1], bdz = btDelta[2];
        std::size_t bi = (std::size_t)bcx + bsx * (std::size_t)bcy + bsxy * (std::size_t)bcz;
        double tEnter = 0.0;  // a + d * 0 is a: the first block's entry cell is a's
        while (true)
        {
            // The block boundary crossed next; ties go to the higher axis, as in traverseGrid.
            int axis;
            double bt;
            if (btx < bty)
            {
                axis = btx < btz ? 0 : 2;
                bt = btx < btz ? btx : btz;
            }
            else
            {
                axis = bty < btz ? 1 : 2;
                bt = bty < btz ? bty : btz;
            }
            const int k = bi == lastBlock ? 0 : skipDist(bi);
            if (k != 1)
            {
                bc[0] = bcx, bc[1] = bcy, bc[2] = bcz;
                if (k == 0)
                {
                    const int c = cells(r, bc, tEnter, std::min(bt, 1.0), visit);
                    if (c != kGoOn)
                        return c == kDone;
                }
                else
                {
                    // Every block within k - 1 of this one is skippable: leave that cube at
                    // once, unless b's block lies in it.
                    const int far =
                        std::max({std::abs(r.lb[0] - bcx), std::abs(r.lb[1] - bcy), std::abs(r.lb[2] - bcz)});
                    const int h = std::min(k - 1, far - 1);
                    btMax[0] = btx, btMax[1] = bty, btMax[2] = btz;
                    if (h >= 1 && jump(h, r, bc, btMax, tEnter))
                    {
                        if (tEnter >= 1.0)
                            return true;
                        if ((unsigned)bc[0] >= nbx || (unsigned)bc[1] >= nby || (unsigned)bc[2] >= nbz)
                            return true;  // left the grid
                        bcx = bc[0], bcy = bc[1], bcz = bc[2];
                        btx = btMax[0], bty = btMax[1], btz = btMax[2];
                        bi = (std::size_t)bcx + bsx * (std::size_t)bcy + bsxy * (std::size_t)bcz;
                        continue;
                    }
                }
            }
            if (bt >= 1.0)
                return true;
            tEnter = bt;
            if (axis == 0)
            {
                bcx += r.step[0];
                if ((unsigned)bcx >= nbx)
                    return true;
                btx += bdx;
                bi += bix;
            }
            else if (axis == 1)
            {
                bcy += r.step[1];
                if ((unsigned)bcy >= nby)
                    return true;
                bty += bdy;
                bi += biy;
            }
            else
            {
                bcz += r.step[2];
                if ((unsigned)bcz >= nbz)
                    return true;
                btz += bdz;
                bi += biz;
            }
        }
    }

    template <typename Visit>
    int BlockRaycaster::cells(const Ray &r, const int bc[3], double tEnter, double tExit, Visit &visit) const
    {
        constexpr int B = BlockGrid::kBlock;
        constexpr double kInf = std::numeric_limits<double>::infinity();
        const GridGeometry &g = g_;
        const double res = g.res;
        int c[3];
        double tm[3];
        for (int i = 0; i < 3; ++i)
        {
            c[i] = detail::floorInt(((r.a[i] + r.d[i] * tEnter) - g.origin[i]) / res);
            c[i] = std::clamp(c[i], bc[i] * B, std::min(bc[i] * B + B, g.dims[i]) - 1);
            if (r.d[i] > 0)
                tm[i] = (g.origin[i] + (c[i] + 1) * res - r.a[i]) / r.d[i];
            else if (r.d[i] < 0)
                tm[i] = (g.origin[i] + c[i] * res - r.a[i]) / r.d[i];
            else
                tm[i] = kInf;
        }
        const std::size_t sx = (std::size_t)g.dims.x(), sxy = sx * (std::size_t)g.dims.y();
        std::size_t idx = (std::size_t)c[0] + sx * (std::size_t)c[1] + sxy * (std::size_t)c[2];
        // The loop in scalars (an axis index into arrays kept them in memory): the same
        // comparisons and sums as traverseGrid's axis choice, so the same cells.
        int cx = c[0], cy = c[1], cz = c[2];
        double tx = tm[0], ty = tm[1], tz = tm[2];
        const int sX = r.step[0], sY = r.step[1], sZ = r.step[2];
        const std::size_t iX = r.cstep[0], iY = r.cstep[1], iZ = r.cstep[2];
        const double dX = r.cDelta[0], dY = r.cDelta[1], dZ = r.cDelta[2];
        const std::size_t lastIdx = r.lastIdx;
        while (true)
        {
            if (!visit(idx, Cell(cx, cy, cz)))
                return kStopped;
            if (idx == lastIdx)
                return kDone;
            // The next cell is in the next block (or past b) once the crossing reaches tExit.
            if (tx < ty && tx < tz)
            {
                if (tx >= tExit)
                    return kGoOn;
                cx += sX;
                idx += iX;
                tx += dX;
            }
            else if (!(tx < ty) && ty < tz)
            {
                if (ty >= tExit)
                    return kGoOn;
                cy += sY;
                idx += iY;
                ty += dY;
            }
            else
            {
                if (tz >= tExit)
                    return kGoOn;
                cz += sZ;
                idx += iZ;
                tz += dZ;
            }
        }
    }

    /** \brief traverseGrid that jumps over every block for which skip(blockIndex) is true: cells
        in such blocks are not visited (the caller promises nothing happens there). The block of
        b's cell is never skipped. BlockRaycaster without jumps; build one and a BlockDistance
        where many rays are cast. */
    template <typename Skip, typename Visit>
    bool traverseGridSkipping(const GridGeometry &g, const BlockGrid &blocks, const Eigen::Vector3d &a,
                              const Eigen::Vector3d &b, Skip &&skip, Visit &&visit)
    {
        (void)blocks;  // BlockGrid::of(g), rebuilt by the caster
        return BlockRaycaster(g).traverse(
            a, b, [&](std::size_t bi) { return skip(bi) ? 1 : 0; }, std::forward<Visit>(visit));
    }
}  // namespace ompl_scope
