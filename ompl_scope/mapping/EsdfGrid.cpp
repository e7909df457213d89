#include "ompl_scope/mapping/EsdfGrid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace ompl_scope
{
    namespace
    {
        // Packed cell: bits 0-1 the queueing state less one (1..4), bit 2 the grid flag, bit 3 "no
        // obstacle", bits 4-27 the obstacle's offset per axis plus 128.
        constexpr std::uint32_t kNoObstacle = 1u << 3;
        constexpr int kOffsetBias = 128;
    }  // namespace

    EsdfGrid::~EsdfGrid()
    {
        // The base class deletes every column; the shared one is deleted here, once.
        for (int x = 0; data && x < sizeX; ++x)
            for (int y = 0; y < sizeY; ++y)
                if (data[x][y] == settled_)
                {
                    data[x][y] = nullptr;
                    gridMap[x][y] = nullptr;
                }
        delete[] settled_;
        delete[] settledMap_;
    }

    void EsdfGrid::materialise(int x, int y)
    {
        if (live(x, y))
            return;
        if (packed(x, y))
            throw std::logic_error("EsdfGrid::materialise: the column is packed (unpack it first)");
        data[x][y] = new dataCell[sizeZ];
        gridMap[x][y] = new bool[sizeZ];
        for (int z = 0; z < sizeZ; ++z)
        {
            data[x][y][z] = settledCell(x, y, z);
            gridMap[x][y][z] = true;
        }
    }

    bool EsdfGrid::sameCell(const dataCell &a, const dataCell &b)
    {
        return std::memcmp(&a.dist, &b.dist, sizeof a.dist) == 0 && a.obstX == b.obstX && a.obstY == b.obstY &&
               a.obstZ == b.obstZ && a.sqdist == b.sqdist && a.queueing == b.queueing && a.needsRaise == b.needsRaise;
    }

    bool EsdfGrid::encode(const dataCell &c, bool occupied, int x, int y, int z, std::uint32_t &out) const
    {
        if (c.needsRaise || c.queueing < 1 || c.queueing > 4)
            return false;
        out = (std::uint32_t)(c.queueing - 1) | (occupied ? 4u : 0u);
        if (c.obstX == invalidObstData)
            out |= kNoObstacle;
        else
        {
            const int d[3] = {c.obstX - x, c.obstY - y, c.obstZ - z};
            for (int a = 0; a < 3; ++a)
            {
                if (d[a] < -kOffsetBias || d[a] >= kOffsetBias)
                    return false;
                out |= (std::uint32_t)(d[a] + kOffsetBias) << (4 + 8 * a);
            }
        }
        // Lossless or not at all: the distances must be the ones the offset implies.
        return sameCell(decode(out, x, y, z), c);
    }

    EsdfGrid::dataCell EsdfGrid::decode(std::uint32_t v, int x, int y, int z) const
    {
        dataCell c;
        c.queueing = (char)((v & 3u) + 1);
        c.needsRaise = false;
        if (v & kNoObstacle)
        {
            c.obstX = c.obstY = c.obstZ = invalidObstData;
            c.sqdist = maxDist_squared;
            c.dist = (float)maxDist;
            return c;
        }
        const int dx = (int)((v >> 4) & 255u) - kOffsetBias, dy = (int)((v >> 12) & 255u) - kOffsetBias,
                  dz = (int)((v >> 20) & 255u) - kOffsetBias;
        c.obstX = x + dx;
        c.obstY = y + dy;
        c.obstZ = z + dz;
        c.sqdist = std::min(dx * dx + dy * dy + dz * dz, maxDist_squared);
        // As DynamicEDT3D computes it (a double square root stored as float).
        c.dist = (float)std::sqrt((double)c.sqdist);
        return c;
    }

    bool EsdfGrid::pack(int x, int y)
    {
        if (!live(x, y))
            return false;
        std::unique_ptr<std::uint32_t[]> p(new std::uint32_t[sizeZ]);
        for (int z = 0; z < sizeZ; ++z)
            if (!encode(data[x][y][z], gridMap[x][y][z], x, y, z, p[z]))
                return false;
        delete[] data[x][y];
        delete[] gridMap[x][y];
        data[x][y] = settled_;
        gridMap[x][y] = settledMap_;
        packed_[col(x, y)] = std::move(p);
        return true;
    }

    void EsdfGrid::unpack(int x, int y)
    {
        std::unique_ptr<std::uint32_t[]> p = std::move(packed_[col(x, y)]);
        if (!p)
            return;
        data[x][y] = new dataCell[sizeZ];
        gridMap[x][y] = new bool[sizeZ];
        for (int z = 0; z < sizeZ; ++z)
        {
            data[x][y][z] = decode(p[z], x, y, z);
            gridMap[x][y][z] = (p[z] & 4u) != 0;
        }
    }

    Eigen::Vector2i EsdfGrid::columnCounts() const
    {
        Eigen::Vector2i n(0, 0);
        for (int x = 0; data && x < sizeX; ++x)
            for (int y = 0; y < sizeY; ++y)
            {
                n[0] += live(x, y);
                n[1] += packed(x, y);
            }
        return n;
    }

    float EsdfGrid::distanceOf(int x, int y, int z) const
    {
        const std::uint32_t *p = packed_[col(x, y)].get();
        if (p == nullptr)
            return data[x][y][z].dist;
        return decode(p[z], x, y, z).dist;
    }

    void EsdfGrid::distancesOf(int x, int y, int z0, int step, int count, float *out) const
    {
        const std::uint32_t *p = packed_[col(x, y)].get();
        if (p == nullptr)
        {
            const dataCell *c = data[x][y];
            for (int k = 0, z = z0; k < count; ++k, z += step)
                out[k] = c[z].dist;
            return;
        }
        for (int k = 0, z = z0; k < count; ++k, z += step)
            out[k] = decode(p[z], x, y, z).dist;
    }

    void EsdfGrid::regrid(const Eigen::Vector3i &n, const Eigen::Vector3i &off)
    {
        dataCell *oldSettled = settled_;
        bool *oldSettledMap = settledMap_;
        std::vector<std::unique_ptr<std::uint32_t[]>> oldPacked = std::move(packed_);
        const int oldSizeY = sizeY;
        makeShared(n.z());
        packed_.clear();
        packed_.resize((std::size_t)n.x() * n.y());
        // A settled obstacle packs the same in every cell (its offset to itself is zero).
        std::uint32_t settledCode = 0;
        encode(settledCell(0, 0, 0), true, 0, 0, 0, settledCode);
        dataCell ***nd = new dataCell **[n.x()];
        bool ***ng = new bool **[n.x()];
        for (int x = 0; x < n.x(); ++x)
        {
            nd[x] = new dataCell *[n.y()];
            ng[x] = new bool *[n.y()];
            const int xo = x - off.x();
            const bool oldX = data && xo >= 0 && xo < sizeX;
            for (int y = 0; y < n.y(); ++y)
            {
                nd[x][y] = settled_;
                ng[x][y] = settledMap_;
                const int yo = y - off.y();
                if (!oldX || yo < 0 || yo >= sizeY)
                    continue;
                if (std::uint32_t *op = oldPacked[(std::size_t)xo * oldSizeY + yo].get())
                {
                    // Offsets are relative: only the new cells above and below are written.
                    std::unique_ptr<std::uint32_t[]> p(new std::uint32_t[n.z()]);
                    for (int z = 0; z < n.z(); ++z)
                        p[z] = settledCode;
                    std::copy(op, op + sizeZ, p.get() + off.z());
                    oldPacked[(std::size_t)xo * oldSizeY + yo].reset();
                    packed_[(std::size_t)x * n.y() + y] = std::move(p);
                    continue;
                }
                if (data[xo][yo] == oldSettled)
                    continue;
                nd[x][y] = new dataCell[n.z()];
                ng[x][y] = new bool[n.z()];
                for (int z = 0; z < n.z(); ++z)
                {
                    nd[x][y][z] = settledCell(x, y, z);
                    ng[x][y][z] = true;
                }
                for (int zo = 0; zo < sizeZ; ++zo)
                {
                    dataCell c = data[xo][yo][zo];
                    if (c.obstX != invalidObstData)
                    {
                        c.obstX += off.x();
                        c.obstY += off.y();
                        c.obstZ += off.z();
                    }
                    nd[x][y][zo + off.z()] = c;
                    ng[x][y][zo + off.z()] = gridMap[xo][yo][zo];
                }
                delete[] data[xo][yo];
                delete[] gridMap[xo][yo];
            }
            if (oldX)
            {
                delete[] data[xo];
                delete[] gridMap[xo];
            }
        }
        delete[] data;
        delete[] gridMap;
        delete[] oldSettled;
        delete[] oldSettledMap;
        data = nd;
        gridMap = ng;
        sizeX = n.x();
        sizeY = n.y();
        sizeZ = n.z();
        sizeXm1 = sizeX - 1;
        sizeYm1 = sizeY - 1;
        sizeZm1 = sizeZ - 1;
    }

    void EsdfGrid::compact()
    {
        makeShared(sizeZ);
        packed_.clear();
        packed_.resize((std::size_t)sizeX * sizeY);
        std::vector<char> freeCol((std::size_t)sizeX * sizeY, 0);
        for (int x = 0; x < sizeX; ++x)
            for (int y = 0; y < sizeY; ++y)
                for (int z = 0; z < sizeZ && !freeCol[col(x, y)]; ++z)
                    freeCol[col(x, y)] = !gridMap[x][y][z];
        for (int x = 0; x < sizeX; ++x)
            for (int y = 0; y < sizeY; ++y)
            {
                bool near = false;
                for (int i = std::max(0, x - 1); i <= std::min(sizeXm1, x + 1); ++i)
                    for (int j = std::max(0, y - 1); j <= std::min(sizeYm1, y + 1); ++j)
                        near = near || freeCol[col(i, j)];
                if (near)
                    continue;
                delete[] data[x][y];
                delete[] gridMap[x][y];
                data[x][y] = settled_;
                gridMap[x][y] = settledMap_;
            }
    }

    void EsdfGrid::makeShared(int nz)
    {
        settled_ = new dataCell[nz];
        settledMap_ = new bool[nz];
        for (int z = 0; z < nz; ++z)
        {
            settled_[z] = settledCell(-1, -1, z);
            settledMap_[z] = true;
        }
    }
}  // namespace ompl_scope
