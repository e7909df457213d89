#include "ompl_scope/mapping/Esdf.h"

#include "ompl_scope/mapping/EsdfGrid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ompl_scope
{
    Esdf::Esdf(const ExplorationMap &map, double maxDist, double hysteresis)
      : map_(map), maxDist_(maxDist), hysteresis_(hysteresis)
    {
        if (!(maxDist > 0.0) || !(hysteresis >= 0.0))
            throw std::invalid_argument("Esdf: maxDist must be > 0 and hysteresis >= 0");
        reset();
    }

    Esdf::~Esdf() = default;

    void Esdf::reset()
    {
        const GridGeometry &g = map_.geometry();
        const int cells = (int)std::ceil(maxDist_ / g.res) + 1;
        edt_ = std::make_unique<EsdfGrid>(cells * cells);
        box_ = grid_ = changed_ = live_ = CellBox();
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
        live_ = CellBox{Cell::Zero(), n - Cell::Ones()};
    }

    void Esdf::grow(const CellBox &need)
    {
        const CellBox old = grid_;
        fit(need);
        const Cell off = old.empty() ? Cell::Zero() : Cell(old.min - grid_.min);
        edt_->regrid(grid_.max - grid_.min + Cell::Ones(), off);
        // New columns are shared: every live column is still inside the shifted window.
        const Cell n = grid_.max - grid_.min + Cell::Ones();
        live_ = old.empty() ? CellBox{Cell::Zero(), n - Cell::Ones()} : CellBox{live_.min + off, live_.max + off};
        live_.min.z() = 0;
        live_.max.z() = n.z() - 1;
    }

    void Esdf::keepLive(const CellBox &changes)
    {
        const GridGeometry &g = map_.geometry();
        const Cell n = grid_.max - grid_.min + Cell::Ones();
        const CellBox local{Cell::Zero(), n - Cell::Ones()};
        auto clip = [&](CellBox b)
        {
            b.min = b.min.cwiseMax(local.min);
            b.max = b.max.cwiseMin(local.max);
            b.min.z() = 0;
            b.max.z() = n.z() - 1;
            return b;
        };
        // What DynamicEDT3D may touch for these changes: raise and lower waves within twice the
        // saturation distance, and the obstacle references of the cells they inspect.
        const int m = (int)std::ceil(maxDist_ / g.res) + 1;
        const int reach = 2 * m + 5;
        CellBox around = changes;
        around.extend(focus_.clipped(g));
        const CellBox need =
            clip(CellBox{around.min - grid_.min, around.max - grid_.min}.inflated(Cell(reach, reach, 0)));
        if (need.empty())
            return;
        // The window moves when the need leaves it and shrinks when it is 3 steps wider than the
        // need, so that a step of h cells is taken at most once per h cells of motion.
        const int h = (int)std::ceil(hysteresis_ / g.res);
        const CellBox loose = clip(need.inflated(Cell(3 * h, 3 * h, 0)));
        auto inside = [](const CellBox &a, const CellBox &b) { return b.contains(a.min) && b.contains(a.max); };
        if (inside(need, live_) && inside(live_, loose))
            return;
        const CellBox next = clip(need.inflated(Cell(h, h, 0)));
        for (int x = live_.min.x(); x <= live_.max.x(); ++x)
            for (int y = live_.min.y(); y <= live_.max.y(); ++y)
                if (!next.contains(Cell(x, y, 0)))
                    edt_->pack(x, y);
        for (int x = next.min.x(); x <= next.max.x(); ++x)
            for (int y = next.min.y(); y <= next.max.y(); ++y)
                if (!live_.contains(Cell(x, y, 0)))
                    edt_->unpack(x, y);
        live_ = next;
    }

    Eigen::Vector2i Esdf::columnCounts() const
    {
        return grid_.empty() ? Eigen::Vector2i(0, 0) : edt_->columnCounts();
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
        if (!grid_.empty() && !update.box.empty())
            keepLive(update.box);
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
            if (!edt_->live(l.x(), l.y()))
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
        const float d = edt_->distanceOf(l.x(), l.y(), l.z());
        if (d < 0)
            return 0.0;
        return std::min<double>(d * map_.geometry().res, maxDist_);
    }

    void Esdf::distances(const Cell &c, int step, int count, double *out, std::ptrdiff_t stride) const
    {
        // The cells inside the stored box along the column are k in [k0, k1).
        int k0 = count, k1 = count;
        if (c.x() >= grid_.min.x() && c.x() <= grid_.max.x() && c.y() >= grid_.min.y() && c.y() <= grid_.max.y())
        {
            k0 = c.z() >= grid_.min.z() ? 0 : (grid_.min.z() - c.z() + step - 1) / step;
            k1 = c.z() > grid_.max.z() ? 0 : std::min(count, (grid_.max.z() - c.z()) / step + 1);
            k0 = std::min(k0, k1);
        }
        for (int k = 0; k < k0; ++k)
            out[k * stride] = 0.0;
        // The cells' distances in chunks of floats, then metres as distance() makes them.
        const Cell l = c - grid_.min;
        const double res = map_.geometry().res;
        float buf[64];
        for (int k = k0; k < k1; k += 64)
        {
            const int m = std::min(64, k1 - k);
            edt_->distancesOf(l.x(), l.y(), l.z() + k * step, step, m, buf);
            for (int i = 0; i < m; ++i)
                out[(k + i) * stride] = buf[i] < 0 ? 0.0 : std::min<double>(buf[i] * res, maxDist_);
        }
        for (int k = k1; k < count; ++k)
            out[k * stride] = 0.0;
    }
}  // namespace ompl_scope
