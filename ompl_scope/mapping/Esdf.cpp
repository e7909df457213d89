#include "ompl_scope/mapping/Esdf.h"

#include <dynamicEDT3D/dynamicEDT3D.h>

#include <cmath>

namespace ompl_scope
{
    Esdf::Esdf(const ExplorationMap &map, double maxDist) : map_(map), maxDist_(maxDist)
    {
        reset();
    }

    Esdf::~Esdf() = default;

    void Esdf::reset()
    {
        const GridGeometry &g = map_.geometry();
        const int cells = (int)std::ceil(maxDist_ / g.res) + 1;
        edt_ = std::make_unique<DynamicEDT3D>(cells * cells);
        // Non-free cells are obstacles. initializeMap marks obstacles with no free neighbour as
        // settled without queueing them, so an all-unknown start costs one pass; occupyCell on
        // each cell would queue millions. DynamicEDT3D takes ownership of the new[]-ed grid.
        const int sx = g.dims.x(), sy = g.dims.y(), sz = g.dims.z();
        bool ***grid = new bool **[sx];
        for (int x = 0; x < sx; ++x)
        {
            grid[x] = new bool *[sy];
            for (int y = 0; y < sy; ++y)
            {
                grid[x][y] = new bool[sz];
                for (int z = 0; z < sz; ++z)
                    grid[x][y][z] = map_.state(Cell(x, y, z)) != Voxel::Free;
            }
        }
        edt_->initializeMap(sx, sy, sz, grid);
        edt_->update(true);
        changed_ = CellBox();
    }

    void Esdf::update(const MapUpdate &update)
    {
        const GridGeometry &g = map_.geometry();
        for (std::size_t i : update.changed)
        {
            const Cell c = g.cellOfIndex(i);
            if (map_.state(i) == Voxel::Free)
                edt_->clearCell(c.x(), c.y(), c.z());
            else
                edt_->occupyCell(c.x(), c.y(), c.z());
        }
        edt_->update(true);
        const int m = (int)std::ceil(maxDist_ / g.res) + 1;
        changed_ = update.box.inflated(Cell::Constant(m)).clipped(g);
    }

    double Esdf::distance(const Cell &c) const
    {
        if (!map_.geometry().inside(c))
            return 0.0;
        const float d = edt_->getDistance(c.x(), c.y(), c.z());
        if (d < 0)
            return 0.0;
        return std::min<double>(d * map_.geometry().res, maxDist_);
    }
}  // namespace ompl_scope
