#include "ompl_scope/mapping/Esdf.h"

#include <dynamicEDT3D/dynamicEDT3D.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ompl_scope
{
    /** DynamicEDT3D whose grid can be moved onto a larger box without losing its state, and whose
        columns (the z runs of one x, y) far from every free cell all point to one shared column of
        settled obstacles. */
    class EsdfGrid : public DynamicEDT3D
    {
    public:
        explicit EsdfGrid(int maxDistSquared) : DynamicEDT3D(maxDistSquared) {}

        ~EsdfGrid()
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

        /** True when column x, y has its own cells (it is near a cell that has been free). */
        bool materialised(int x, int y) const { return data[x][y] != settled_; }

        /** Gives column x, y its own cells, settled obstacles (each its own obstacle). */
        void materialise(int x, int y)
        {
            if (materialised(x, y))
                return;
            data[x][y] = new dataCell[sizeZ];
            gridMap[x][y] = new bool[sizeZ];
            for (int z = 0; z < sizeZ; ++z)
            {
                data[x][y][z] = settledCell(x, y, z);
                gridMap[x][y][z] = true;
            }
        }

        /** Re-allocates the grid as n cells with the old grid's cell 0 at off (>= 0), moving the
            old own columns over one at a time (freed as they go); every other column is shared. */
        void regrid(const Cell &n, const Cell &off)
        {
            dataCell *oldSettled = settled_;
            bool *oldSettledMap = settledMap_;
            makeShared(n.z());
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
                    if (!oldX || yo < 0 || yo >= sizeY || data[xo][yo] == oldSettled)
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

        /** After initializeMap: shares every column with no free cell in its 3 x 3 neighbourhood. */
        void compact()
        {
            makeShared(sizeZ);
            std::vector<char> freeCol((std::size_t)sizeX * sizeY, 0);
            for (int x = 0; x < sizeX; ++x)
                for (int y = 0; y < sizeY; ++y)
                    for (int z = 0; z < sizeZ && !freeCol[x * sizeY + y]; ++z)
                        freeCol[x * sizeY + y] = !gridMap[x][y][z];
            for (int x = 0; x < sizeX; ++x)
                for (int y = 0; y < sizeY; ++y)
                {
                    bool near = false;
                    for (int i = std::max(0, x - 1); i <= std::min(sizeXm1, x + 1); ++i)
                        for (int j = std::max(0, y - 1); j <= std::min(sizeYm1, y + 1); ++j)
                            near = near || freeCol[i * sizeY + j];
                    if (near)
                        continue;
                    delete[] data[x][y];
                    delete[] gridMap[x][y];
                    data[x][y] = settled_;
                    gridMap[x][y] = settledMap_;
                }
        }

    private:
        // The state initializeMap gives an obstacle with no free neighbour. In the shared column
        // the obstacle reference is not the cell's own, which DynamicEDT3D never reads there: its
        // cells have no free neighbour, so they are never queued, and propagation from a
        // neighbour finds distance 0 and writes the cell back unchanged.
        static dataCell settledCell(int x, int y, int z)
        {
            return dataCell{0.0f, x, y, z, 0, (char)fwProcessed, false};
        }

        void makeShared(int nz)
        {
            settled_ = new dataCell[nz];
            settledMap_ = new bool[nz];
            for (int z = 0; z < nz; ++z)
            {
                settled_[z] = settledCell(-1, -1, z);
                settledMap_[z] = true;
            }
        }

        dataCell *settled_{nullptr};
        bool *settledMap_{nullptr};
    };

    Esdf::Esdf(const ExplorationMap &map, double maxDist) : map_(map), maxDist_(maxDist)
    {
        reset();
    }

    Esdf::~Esdf() = default;

    void Esdf::reset()
    {
        const GridGeometry &g = map_.geometry();
        const int cells = (int)std::ceil(maxDist_ / g.res) + 1;
        edt_ = std::make_unique<EsdfGrid>(cells * cells);
        box_ = grid_ = changed_ = CellBox();
        CellBox free;
        for (std::size_t i = 0; i < map_.data().size(); ++i)
            if (map_.state(i) == Voxel::Free)
                free.extend(g.cellOfIndex(i));
        if (free.empty())
            return;
        fit(free);
        // Non-free cells are obstacles. initializeMap marks obstacles with no free neighbour as
        // settled without queueing them, so the start costs one pass; occupyCell on each cell
        // would queue them all. DynamicEDT3D takes ownership of the new[]-ed grid.
        const Cell n = grid_.max - grid_.min + Cell::Ones();
        bool ***grid = new bool **[n.x()];
        for (int x = 0; x < n.x(); ++x)
        {
            grid[x] = new bool *[n.y()];
            for (int y = 0; y < n.y(); ++y)
            {
                grid[x][y] = new bool[n.z()];
                for (int z = 0; z < n.z(); ++z)
                    grid[x][y][z] = map_.state(grid_.min + Cell(x, y, z)) != Voxel::Free;
            }
        }
        edt_->initializeMap(n.x(), n.y(), n.z(), grid);
        edt_->update(true);
        edt_->compact();
    }

    void Esdf::grow(const CellBox &need)
    {
        const CellBox old = grid_;
        fit(need);
        edt_->regrid(grid_.max - grid_.min + Cell::Ones(), old.empty() ? Cell::Zero() : Cell(old.min - grid_.min));
    }

    void Esdf::fit(const CellBox &need)
    {
        const GridGeometry &g = map_.geometry();
        CellBox b = box_;
        b.extend(need);
        const int minSlack = (int)std::ceil(0.5 / g.res);
        for (int a = 0; a < 3; ++a)
        {
            const int slack = std::max(minSlack, (b.max[a] - b.min[a] + 1) / 4);
            if (box_.empty() || b.min[a] < box_.min[a])
                b.min[a] -= slack;
            if (box_.empty() || b.max[a] > box_.max[a])
                b.max[a] += slack;
        }
        box_ = b.clipped(g);
        grid_ = box_.inflated(Cell::Ones()).clipped(g);
    }

    void Esdf::update(const MapUpdate &update)
    {
        const GridGeometry &g = map_.geometry();
        CellBox freed;
        for (std::size_t i : update.changed)
            if (map_.state(i) == Voxel::Free && !box_.contains(g.cellOfIndex(i)))
                freed.extend(g.cellOfIndex(i));
        if (!freed.empty())
            grow(freed);
        // Columns next to a free cell get their own cells before any cell changes.
        for (std::size_t i : update.changed)
        {
            if (map_.state(i) != Voxel::Free)
                continue;
            const Cell l = g.cellOfIndex(i) - grid_.min;
            for (int x = std::max(0, l.x() - 1); x <= std::min((int)edt_->getSizeX() - 1, l.x() + 1); ++x)
                for (int y = std::max(0, l.y() - 1); y <= std::min((int)edt_->getSizeY() - 1, l.y() + 1); ++y)
                    edt_->materialise(x, y);
        }
        // Cells outside grid_ or in a shared column are non-free and have never been free:
        // obstacles before and after, which the whole-map field's occupyCell would leave untouched.
        for (std::size_t i : update.changed)
        {
            const Cell c = g.cellOfIndex(i);
            if (!grid_.contains(c))
                continue;
            const Cell l = c - grid_.min;
            if (!edt_->materialised(l.x(), l.y()))
                continue;
            if (map_.state(i) == Voxel::Free)
                edt_->clearCell(l.x(), l.y(), l.z());
            else
                edt_->occupyCell(l.x(), l.y(), l.z());
        }
        if (!grid_.empty())
            edt_->update(true);
        const int m = (int)std::ceil(maxDist_ / g.res) + 1;
        changed_ = update.box.inflated(Cell::Constant(m)).clipped(g);
    }

    double Esdf::distance(const Cell &c) const
    {
        if (!grid_.contains(c))
            return 0.0;
        const Cell l = c - grid_.min;
        const float d = edt_->getDistance(l.x(), l.y(), l.z());
        if (d < 0)
            return 0.0;
        return std::min<double>(d * map_.geometry().res, maxDist_);
    }
}  // namespace ompl_scope
