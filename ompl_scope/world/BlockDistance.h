/* ompl_scope: per block, the distance to the nearest block a ray must go through (what
   BlockRaycaster jumps on). */
#pragma once

#include "ompl_scope/world/Raycast.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace ompl_scope
{
    /** \brief Per block of a BlockGrid, the Chebyshev distance in blocks (capped at cap()) to the
        nearest block a ray must go through: 0 for such a block, k >= 1 when every block within
        distance k - 1 may be skipped. BlockRaycaster::traverse (world/BlockRaycast.h) jumps on it. A lower bound is as
        good as the exact value, so when blocks only ever become skippable the field may be
        refreshed lazily, only where they did (refresh()); block() handles the other way. */
    class BlockDistance
    {
    public:
        /** \brief Empty field. */
        BlockDistance() = default;
        /** \brief Field over blocks with every block to be traversed (all 0); cap in [1, 255]. */
        BlockDistance(const BlockGrid &blocks, int cap) : blocks_(blocks), cap_(cap), dist_(blocks.size(), 0) {}
        /** \brief Distance of block bi. */
        int operator[](std::size_t bi) const { return dist_[bi]; }
        /** \brief The cap. */
        int cap() const { return cap_; }
        /** \brief Every block must be traversed again. */
        void clear() { std::fill(dist_.begin(), dist_.end(), 0); }
        /** \brief Block b (block coordinates) must be traversed from now on: lowers the field around it. */
        void block(const Eigen::Vector3i &b)
        {
            const Eigen::Vector3i lo = (b - Eigen::Vector3i::Constant(cap_ - 1)).cwiseMax(0);
            const Eigen::Vector3i hi =
                (b + Eigen::Vector3i::Constant(cap_ - 1)).cwiseMin(blocks_.dims - Eigen::Vector3i::Ones());
            for (int z = lo.z(); z <= hi.z(); ++z)
                for (int y = lo.y(); y <= hi.y(); ++y)
                    for (int x = lo.x(); x <= hi.x(); ++x)
                    {
                        const int c = std::max({std::abs(x - b.x()), std::abs(y - b.y()), std::abs(z - b.z())});
                        std::uint8_t &v = dist_[index(x, y, z)];
                        v = (std::uint8_t)std::min<int>(v, c);
                    }
        }
        /** \brief Recomputes the exact field of the blocks in [lo, hi] (block coordinates, inclusive,
            clipped to the grid) from skippable(blockIndex); blocks outside the grid count as skippable.
            Separable: distances along x by two sweeps, then min-max filters along y and z. */
        template <typename Skippable>
        void refresh(Eigen::Vector3i lo, Eigen::Vector3i hi, Skippable &&skippable)
        {
            const Eigen::Vector3i top = blocks_.dims - Eigen::Vector3i::Ones();
            lo = lo.cwiseMax(0);
            hi = hi.cwiseMin(top);
            if ((lo.array() > hi.array()).any())
                return;
            const int C = cap_;
            // Padded box: every block closer than the cap to one in [lo, hi].
            const Eigen::Vector3i plo = (lo - Eigen::Vector3i::Constant(C)).cwiseMax(0);
            const Eigen::Vector3i phi = (hi + Eigen::Vector3i::Constant(C)).cwiseMin(top);
            const Eigen::Vector3i n = phi - plo + Eigen::Vector3i::Ones();
            auto at = [&](int x, int y, int z)
            { return (std::size_t)x + (std::size_t)n.x() * (y + (std::size_t)n.y() * z); };
            dx_.assign((std::size_t)n.x() * n.y() * n.z(), (std::uint8_t)C);
            for (int z = 0; z < n.z(); ++z)
                for (int y = 0; y < n.y(); ++y)
                {
                    int run = C;
                    for (int x = 0; x < n.x(); ++x)
                    {
                        run = skippable(index(plo.x() + x, plo.y() + y, plo.z() + z)) ? std::min(run + 1, C) : 0;
                        dx_[at(x, y, z)] = (std::uint8_t)run;
                    }
                    run = C;
                    for (int x = n.x() - 1; x >= 0; --x)
                    {
                        std::uint8_t &v = dx_[at(x, y, z)];
                        run = v == 0 ? 0 : std::min(run + 1, C);
                        v = (std::uint8_t)std::min<int>(v, run);
                    }
                }
            // Along y, for the x and y of [lo, hi] and every padded z.
            dxy_.assign(dx_.size(), (std::uint8_t)C);
            for (int z = 0; z < n.z(); ++z)
                for (int y = lo.y() - plo.y(); y <= hi.y() - plo.y(); ++y)
                    for (int x = lo.x() - plo.x(); x <= hi.x() - plo.x(); ++x)
                    {
                        int m = C;
                        for (int k = std::max(0, y - C + 1); k <= std::min(n.y() - 1, y + C - 1) && m > 0; ++k)
                            m = std::min(m, std::max(std::abs(k - y), (int)dx_[at(x, k, z)]));
                        dxy_[at(x, y, z)] = (std::uint8_t)m;
                    }
            // Along z, written back for [lo, hi].
            for (int z = lo.z() - plo.z(); z <= hi.z() - plo.z(); ++z)
                for (int y = lo.y() - plo.y(); y <= hi.y() - plo.y(); ++y)
                    for (int x = lo.x() - plo.x(); x <= hi.x() - plo.x(); ++x)
                    {
                        int m = C;
                        for (int k = std::max(0, z - C + 1); k <= std::min(n.z() - 1, z + C - 1) && m > 0; ++k)
                            m = std::min(m, std::max(std::abs(k - z), (int)dxy_[at(x, y, k)]));
                        dist_[index(plo.x() + x, plo.y() + y, plo.z() + z)] = (std::uint8_t)m;
                    }
        }

    private:
        std::size_t index(int x, int y, int z) const
        {
            return (std::size_t)x + (std::size_t)blocks_.dims.x() * (y + (std::size_t)blocks_.dims.y() * z);
        }

        BlockGrid blocks_;
        int cap_{1};
        std::vector<std::uint8_t> dist_;
        std::vector<std::uint8_t> dx_, dxy_;  // scratch of refresh()
    };

}  // namespace ompl_scope
