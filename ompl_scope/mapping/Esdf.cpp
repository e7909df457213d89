#include "ompl_scope/mapping/Esdf.h"

#include <dynamicEDT3D/dynamicEDT3D.h>

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    /** DynamicEDT3D whose grid can be moved onto a larger box without losing its state. */
    class EsdfGrid : public DynamicEDT3D
    {
    public:
        explicit EsdfGrid(int maxDistSquared) : DynamicEDT3D(maxDistSquared) {}

        /** Re-allocates the grid as n cells with the old grid's cell 0 at off (>= 0), moving the
            old cells over one column at a time (freed as they go) and making every new cell a
            settled obstacle, the state initializeMap gives an obstacle with no free neighbour. */
        void regrid(const Cell &n, const Cell &off)
        {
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
                    nd[x][y] = new dataCell[n.z()];
                    ng[x][y] = new bool[n.z()];
                    for (int z = 0; z < n.z(); ++z)
                    {
                        nd[x][y][z] = dataCell{0.0f, x, y, z, 0, (char)fwProcessed, false};
                        ng[x][y][z] = true;
                    }
                    const int yo = y - off.y();
                    if (!oldX || yo < 0 || yo >= sizeY)
                        continue;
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
            data = nd;
            gridMap = ng;
            sizeX = n.x();
            sizeY = n.y();
            sizeZ = n.z();
            sizeXm1 = sizeX - 1;
            sizeYm1 = sizeY - 1;
            sizeZm1 = sizeZ - 1;
        }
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
        const int minSlack = (int)std::ceil(2.0 / g.res);
        for (int a = 0; a < 3; ++a)
        {
            const int slack = std::max(minSlack, (b.max[a] - b.min[a] + 1) / 8);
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
        // Cells outside grid_ are non-free and were never free: obstacles before and after, which
        // the whole-map field's occupyCell would leave untouched.
        for (std::size_t i : update.changed)
        {
            const Cell c = g.cellOfIndex(i);
            if (!grid_.contains(c))
                continue;
            const Cell l = c - grid_.min;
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
