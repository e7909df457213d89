#include "ompl_scope/planners/falcon/FalconZones.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace ompl_scope
{
    FalconZones::FalconZones(const ExplorationMap &map, const FalconZoneConfig &config) : map_(map), config_(config)
    {
        reset();
    }

    void FalconZones::reset()
    {
        const Box3 &task = map_.taskBox();
        const GridGeometry &g = map_.geometry();
        const double cs = config_.cell_size;
        const int step = std::max(1, config_.ccl_step);
        grid_ = Eigen::Vector3i(std::max(1, (int)std::ceil((task.max.x() - task.min.x()) / cs - 1e-9)),
                                std::max(1, (int)std::ceil((task.max.y() - task.min.y()) / cs - 1e-9)),
                                std::max(1, config_.layers));
        cells_.assign((std::size_t)grid_.prod(), CellData());
        const double dz = (task.max.z() - task.min.z()) / grid_.z();
        for (int iz = 0; iz < grid_.z(); ++iz)
            for (int iy = 0; iy < grid_.y(); ++iy)
                for (int ix = 0; ix < grid_.x(); ++ix)
                {
                    CellData &c = cells_[ix + grid_.x() * (iy + grid_.y() * iz)];
                    c.box.min = Eigen::Vector3d(task.min.x() + ix * cs, task.min.y() + iy * cs, task.min.z() + iz * dz);
                    c.box.max = Eigen::Vector3d(std::min(task.max.x(), task.min.x() + (ix + 1) * cs),
                                                std::min(task.max.y(), task.min.y() + (iy + 1) * cs),
                                                task.min.z() + (iz + 1) * dz);
                    const Eigen::Vector3d eps = Eigen::Vector3d::Constant(1e-6);
                    Cell a = g.cellOf(c.box.min + eps), b = g.cellOf(c.box.max - eps);
                    if (config_.layers <= 0)
                        a.z() = b.z() = g.cellOf(Eigen::Vector3d(0, 0, config_.slice_z)).z();
                    c.v0 = a;
                    c.n = ((b - a) / step + Cell::Ones()).cwiseMax(Cell::Ones());
                    if (config_.layers <= 0)
                        c.n.z() = 1;
                    c.label.assign((std::size_t)c.n.prod(), -1);
                }
        zones_.assign(cells_.size() * config_.max_zones, FalconZone());
        first_ = true;
    }

    int FalconZones::cellOf(const Eigen::Vector3d &p) const
    {
        const Box3 &task = map_.taskBox();
        const int ix = (int)std::floor((p.x() - task.min.x()) / config_.cell_size);
        const int iy = (int)std::floor((p.y() - task.min.y()) / config_.cell_size);
        const double dz = (task.max.z() - task.min.z()) / grid_.z();
        int iz = grid_.z() == 1 ? 0 : (int)std::floor((p.z() - task.min.z()) / dz);
        iz = std::clamp(iz, 0, grid_.z() - 1);
        if (ix < 0 || iy < 0 || ix >= grid_.x() || iy >= grid_.y())
            return -1;
        return ix + grid_.x() * (iy + grid_.y() * iz);
    }

    std::vector<int> FalconZones::relabel(const CellBox &changed)
    {
        const GridGeometry &g = map_.geometry();
        const int step = std::max(1, config_.ccl_step);
        // Clearance (cellSafe) of a sample depends on voxels within the vehicle radius of it.
        const int m = (int)std::ceil(map_.clearanceRadius() / g.res) + 1;
        const CellBox box = changed.inflated(Cell::Constant(m));
        std::vector<int> dirty;
        for (int c = 0; c < (int)cells_.size(); ++c)
        {
            const CellData &d = cells_[c];
            const Cell hi = d.v0 + (d.n - Cell::Ones()) * step;
            const bool touched =
                !box.empty() && (box.min.array() <= hi.array()).all() && (box.max.array() >= d.v0.array()).all();
            if (first_ || touched)
                dirty.push_back(c);
        }
        first_ = false;
        for (int c : dirty)
        {
            // Drop the old zones of c and every edge that points at them.
            for (int k = 0; k < config_.max_zones; ++k)
            {
                FalconZone &z = zones_[c * config_.max_zones + k];
                for (const auto &e : z.edges)
                {
                    auto &back = zones_[std::get<0>(e)].edges;
                    const int self = c * config_.max_zones + k;
                    back.erase(std::remove_if(back.begin(), back.end(),
                                              [self](const auto &x) { return std::get<0>(x) == self; }),
                               back.end());
                }
                z = FalconZone();
            }
            labelCell(c);
        }
        return dirty;
    }

    void FalconZones::reconnect(const std::vector<int> &dirty)
    {
        std::vector<char> isDirty(cells_.size(), 0);
        for (int c : dirty)
            isDirty[c] = 1;
        for (int c : dirty)
        {
            connect(c, c);
            const int ix = c % grid_.x(), iy = (c / grid_.x()) % grid_.y(), iz = c / (grid_.x() * grid_.y());
            const int nb[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
            for (const auto &o : nb)
            {
                const int jx = ix + o[0], jy = iy + o[1], jz = iz + o[2];
                if (jx < 0 || jy < 0 || jz < 0 || jx >= grid_.x() || jy >= grid_.y() || jz >= grid_.z())
                    continue;
                const int d = jx + grid_.x() * (jy + grid_.y() * jz);
                if (!isDirty[d] || d > c)  // a pair of dirty cells is connected once
                    connect(c, d);
            }
        }
    }

    void FalconZones::labelCell(int c)
    {
        CellData &d = cells_[c];
        const GridGeometry &g = map_.geometry();
        const int step = std::max(1, config_.ccl_step);
        const auto voxel = [&](int i)
        {
            const int x = i % d.n.x(), y = (i / d.n.x()) % d.n.y(), z = i / (d.n.x() * d.n.y());
            return Cell(d.v0 + step * Cell(x, y, z));
        };
        const int total = (int)d.label.size();
        std::vector<std::uint8_t> cls(total);  // 0 occupied / outside, 1 free, 2 unknown
        for (int i = 0; i < total; ++i)
        {
            const Voxel v = map_.state(voxel(i));
            cls[i] = v == Voxel::Free ? 1 : v == Voxel::Unknown ? 2 : 0;
        }
        std::vector<int> comp(total, -1);
        std::vector<std::vector<int>> members;
        for (int i = 0; i < total; ++i)
        {
            if (cls[i] == 0 || comp[i] >= 0)
                continue;
            const int id = (int)members.size();
            members.emplace_back();
            std::deque<int> q{i};
            comp[i] = id;
            while (!q.empty())
            {
                const int u = q.front();
                q.pop_front();
                members[id].push_back(u);
                const int x = u % d.n.x(), y = (u / d.n.x()) % d.n.y(), z = u / (d.n.x() * d.n.y());
                const int nb[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
                for (const auto &o : nb)
                {
                    const int a = x + o[0], b = y + o[1], e = z + o[2];
                    if (a < 0 || b < 0 || e < 0 || a >= d.n.x() || b >= d.n.y() || e >= d.n.z())
                        continue;
                    const int w = a + d.n.x() * (b + d.n.y() * e);
                    if (comp[w] < 0 && cls[w] == cls[i])
                    {
                        comp[w] = id;
                        q.push_back(w);
                    }
                }
            }
        }
        // Keep the components large enough, largest first (ties by first sample: deterministic).
        std::vector<int> keep;
        for (int k = 0; k < (int)members.size(); ++k)
        {
            const bool unk = cls[members[k][0]] == 2;
            const int sz = (int)members[k].size();
            if (unk ? sz >= config_.min_unknown_fraction * total : sz >= config_.min_free_samples)
                keep.push_back(k);
        }
        std::stable_sort(keep.begin(), keep.end(), [&](int a, int b) { return members[a].size() > members[b].size(); });
        if ((int)keep.size() > config_.max_zones)
            keep.resize(config_.max_zones);
        std::fill(d.label.begin(), d.label.end(), -1);
        const bool tracked = map_.clearanceRadius() > 0.0;
        for (int k = 0; k < (int)keep.size(); ++k)
        {
            const auto &mem = members[keep[k]];
            const int id = c * config_.max_zones + k;
            FalconZone &z = zones_[id];
            z.valid = true;
            z.unknown = cls[mem[0]] == 2;
            z.cell = c;
            z.samples = (int)mem.size();
            z.version = ++version_;
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (int i : mem)
            {
                d.label[i] = id;
                mean += g.center(voxel(i));
            }
            mean /= (double)mem.size();
            // Snap to the nearest member; a free zone prefers members the vehicle fits at.
            double best = 1e18;
            for (int pass = 0; pass < 2 && best == 1e18; ++pass)
                for (int i : mem)
                {
                    if (pass == 0 && !z.unknown && tracked && !map_.cellSafe(voxel(i)))
                        continue;
                    const double dd = (g.center(voxel(i)) - mean).squaredNorm();
                    if (dd < best)
                    {
                        best = dd;
                        z.center = g.center(voxel(i));
                    }
                }
        }
    }

    Box3 FalconZones::searchBounds(const Box3 &a, const Box3 &b) const
    {
        Box3 r{a.min.cwiseMin(b.min), a.max.cwiseMax(b.max)};
        if (config_.layers <= 0)
        {
            // 2-D: the search stays on the labelled slice.
            const double z = map_.geometry().center(map_.geometry().cellOf(Eigen::Vector3d(0, 0, config_.slice_z))).z();
            r.min.z() = z - 0.01;
            r.max.z() = z + 0.01;
        }
        return r;
    }

    void FalconZones::connect(int c, int d)
    {
        const int M = config_.max_zones;
        const Box3 bounds = searchBounds(cells_[c].box, cells_[d].box);
        for (int i = 0; i < M; ++i)
        {
            const int zi = c * M + i;
            if (!zones_[zi].valid)
                continue;
            for (int j = (c == d ? i + 1 : 0); j < M; ++j)
            {
                const int zj = d * M + j;
                if (!zones_[zj].valid)
                    continue;
                const FalconZone &a = zones_[zi], &b = zones_[zj];
                FalconEdgeType t;
                if (c == d)
                {
                    if (a.unknown == b.unknown)
                        continue;  // zones of one kind in one cell are disconnected by definition
                    t = FalconEdgeType::Portal;
                }
                else if (a.unknown != b.unknown)
                    continue;
                else
                    t = a.unknown ? FalconEdgeType::Unknown : FalconEdgeType::Free;
                const auto L = edgeLength(a.center, b.center, t, bounds);
                if (!L)
                    continue;
                zones_[zi].edges.emplace_back(zj, *L, t);
                zones_[zj].edges.emplace_back(zi, *L, t);
            }
        }
    }

    std::optional<double> FalconZones::edgeLength(const Eigen::Vector3d &a, const Eigen::Vector3d &b, FalconEdgeType t,
                                                  const Box3 &bounds)
    {
        const ExplorationMap &m = map_;
        const bool tracked = m.clearanceRadius() > 0.0;
        PointValidFn point;
        if (t == FalconEdgeType::Free)
            point = [&m, tracked](const Eigen::Vector3d &p)
            {
                const Cell c = m.geometry().cellOf(p);
                return tracked ? m.cellSafe(c) : m.state(c) == Voxel::Free;
            };
        else if (t == FalconEdgeType::Unknown)
            point = [&m](const Eigen::Vector3d &p) { return m.stateAt(p) == Voxel::Unknown; };
        else
            point = [&m](const Eigen::Vector3d &p) { return m.stateAt(p) != Voxel::Occupied; };
        const double h = 0.5 * m.geometry().res;
        SegmentValidFn seg = [point, h](const Eigen::Vector3d &p, const Eigen::Vector3d &q)
        {
            const double len = (q - p).norm();
            const int n = std::max(1, (int)std::ceil(len / h));
            for (int k = 0; k <= n; ++k)
                if (!point(p + (q - p) * ((double)k / n)))
                    return false;
            return true;
        };
        PathSearchParams prm;
        prm.step = config_.astar_step;
        prm.max_expansions = config_.astar_expansions;
        prm.time_budget = 1e6;  // bounded by expansions only: deterministic
        prm.bounds = bounds;
        PathSearch search(point, seg, prm);
        auto path = search.search(a, b);
        if (!path)
            return std::nullopt;
        return pathLength(*path);
    }

    int FalconZones::zoneAt(const Eigen::Vector3d &p, bool freeOnly) const
    {
        const int c = cellOf(p);
        if (c < 0)
            return -1;
        const CellData &d = cells_[c];
        const int step = std::max(1, config_.ccl_step);
        const Cell v = map_.geometry().cellOf(p);
        Cell s = ((v - d.v0).cast<double>() / step).array().round().cast<int>();
        if (d.n.z() == 1)
            s.z() = 0;
        s = s.cwiseMax(Cell::Zero()).cwiseMin(d.n - Cell::Ones());
        int best = -1, bestD = 1 << 30;
        const int rz = d.n.z() == 1 ? 0 : 1;
        for (int dz = -rz; dz <= rz; ++dz)
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx)
                {
                    const Cell q = s + Cell(dx, dy, dz);
                    if ((q.array() < 0).any() || (q.array() >= d.n.array()).any())
                        continue;
                    const int id = d.label[q.x() + d.n.x() * (q.y() + d.n.y() * q.z())];
                    if (id < 0 || (freeOnly && zones_[id].unknown))
                        continue;
                    const int dd = dx * dx + dy * dy + dz * dz;
                    if (dd < bestD)
                    {
                        bestD = dd;
                        best = id;
                    }
                }
        return best;
    }

    std::vector<double> FalconZones::bfsDistances(int src) const
    {
        std::vector<double> dist(zones_.size(), -1.0);
        if (src < 0 || !zones_[src].valid)
            return dist;
        std::deque<int> q{src};
        dist[src] = 0.0;
        while (!q.empty())
        {
            const int u = q.front();
            q.pop_front();
            for (const auto &e : zones_[u].edges)
            {
                const int v = std::get<0>(e);
                if (dist[v] < 0.0)
                {
                    dist[v] = dist[u] + std::get<1>(e);
                    q.push_back(v);
                }
            }
        }
        return dist;
    }

    std::size_t FalconZones::edgeCount() const
    {
        std::size_t n = 0;
        for (const auto &z : zones_)
            n += z.edges.size();
        return n / 2;
    }
}  // namespace ompl_scope
