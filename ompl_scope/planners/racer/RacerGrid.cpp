#include "ompl_scope/planners/racer/RacerGrid.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    RacerGrid::RacerGrid(const ExplorationMap &map, const RacerGridConfig &config) : map_(map), config_(config)
    {
        const Box3 &box = map.taskBox();
        const Eigen::Vector2d size = (box.max - box.min).head<2>();
        for (int a = 0; a < 2; ++a)
        {
            // Equal cells of about cell_size (RACER: ceil(size / grid_size) cells per axis).
            dims_[a] = std::max(1, (int)std::ceil(size[a] / config.cell_size - 1e-9));
            step_[a] = size[a] / dims_[a];
        }
        n1_ = dims_.x() * dims_.y();
        cells_.resize((std::size_t)n1_ * 5);
        qUnknown_.assign((std::size_t)n1_ * 4, 0);
        qFree_.assign((std::size_t)n1_ * 4, 0);
        qSum_.assign((std::size_t)n1_ * 4, Eigen::Matrix<std::int64_t, 3, 1>::Zero());
        for (int c = 0; c < n1_; ++c)
        {
            const Eigen::Vector2i ix(c % dims_.x(), c / dims_.x());
            CellInfo &L1 = cells_[c];
            L1.level = 1;
            L1.parent = c;
            L1.index = ix;
            L1.min = box.min.head<2>() + step_.cwiseProduct(ix.cast<double>());
            L1.max = L1.min + step_;
            L1.active = true;
            for (int k = 0; k < 4; ++k)
            {
                CellInfo &L2 = cells_[n1_ + 4 * c + k];
                L2.level = 2;
                L2.parent = c;
                L2.index = ix;
                L2.min = L1.min + 0.5 * step_.cwiseProduct(Eigen::Vector2d(k % 2, k / 2));
                L2.max = L2.min + 0.5 * step_;
            }
        }
        // The one full count; afterwards only change sets are applied. Voxels outside the task
        // box keep "occupied" in seen_, which counts for nothing.
        const GridGeometry &g = map.geometry();
        seen_.assign(g.size(), (std::uint8_t)Voxel::Occupied);
        const CellBox &tc = map.taskCells();
        for (int z = tc.min.z(); z <= tc.max.z(); ++z)
            for (int y = tc.min.y(); y <= tc.max.y(); ++y)
                for (int x = tc.min.x(); x <= tc.max.x(); ++x)
                {
                    const std::size_t i = g.index(Cell(x, y, z));
                    move(i, Voxel::Occupied, map.state(i));
                }
        std::vector<int> all(4 * (std::size_t)n1_);
        for (int q = 0; q < 4 * n1_; ++q)
            all[q] = q;
        refresh(all);
    }

    int RacerGrid::quarterOf(const Cell &c) const
    {
        const Eigen::Vector3d p = map_.geometry().center(c);
        const Box3 &box = map_.taskBox();
        int q[2];
        for (int a = 0; a < 2; ++a)
            q[a] = std::clamp((int)std::floor((p[a] - box.min[a]) / (0.5 * step_[a])), 0, 2 * dims_[a] - 1);
        const int c1 = (q[0] / 2) + dims_.x() * (q[1] / 2);
        return 4 * c1 + (q[0] % 2) + 2 * (q[1] % 2);
    }

    void RacerGrid::move(std::size_t voxel, Voxel from, Voxel to)
    {
        const Cell c = map_.geometry().cellOfIndex(voxel);
        const int q = quarterOf(c);
        const Eigen::Matrix<std::int64_t, 3, 1> ci = c.cast<std::int64_t>();
        if (from == Voxel::Unknown)
        {
            --qUnknown_[q];
            qSum_[q] -= ci;
        }
        else if (from == Voxel::Free)
            --qFree_[q];
        if (to == Voxel::Unknown)
        {
            ++qUnknown_[q];
            qSum_[q] += ci;
        }
        else if (to == Voxel::Free)
            ++qFree_[q];
        seen_[voxel] = (std::uint8_t)to;
    }

    void RacerGrid::refreshQuarter(int quarter)
    {
        const GridGeometry &g = map_.geometry();
        const Box3 &box = map_.taskBox();
        const double zMid = 0.5 * (box.min.z() + box.max.z());
        auto finish =
            [&](CellInfo &ci, std::int64_t unknown, std::int64_t free, const Eigen::Matrix<std::int64_t, 3, 1> &sum)
        {
            ci.unknown = (std::size_t)unknown;
            ci.free = (std::size_t)free;
            if (unknown > 0)
                ci.center = g.origin + g.res * (sum.cast<double>() / (double)unknown + Eigen::Vector3d::Constant(0.5));
            else
                ci.center = Eigen::Vector3d(0.5 * (ci.min.x() + ci.max.x()), 0.5 * (ci.min.y() + ci.max.y()), zMid);
        };
        finish(cells_[n1_ + quarter], qUnknown_[quarter], qFree_[quarter], qSum_[quarter]);
        const int c1 = quarter / 4;
        std::int64_t u = 0, f = 0;
        Eigen::Matrix<std::int64_t, 3, 1> s = Eigen::Matrix<std::int64_t, 3, 1>::Zero();
        for (int k = 0; k < 4; ++k)
        {
            u += qUnknown_[4 * c1 + k];
            f += qFree_[4 * c1 + k];
            s += qSum_[4 * c1 + k];
        }
        finish(cells_[c1], u, f, s);
    }

    void RacerGrid::refresh(const std::vector<int> &quarters)
    {
        for (int q : quarters)
            refreshQuarter(q);
        // Splits are for good, as in RACER (a split cell is not merged back).
        for (int q : quarters)
        {
            CellInfo &L1 = cells_[q / 4];
            if (L1.active && L1.free > (std::size_t)config_.min_free)
            {
                L1.active = false;
                for (int k = 0; k < 4; ++k)
                    cells_[n1_ + 4 * (q / 4) + k].active = true;
            }
        }
    }

    void RacerGrid::update(const std::vector<std::size_t> &changed)
    {
        const GridGeometry &g = map_.geometry();
        const CellBox &tc = map_.taskCells();
        std::vector<int> touched;
        for (std::size_t i : changed)
        {
            const Voxel now = map_.state(i);
            if ((Voxel)seen_[i] == now || !tc.contains(g.cellOfIndex(i)))
                continue;
            move(i, (Voxel)seen_[i], now);
            touched.push_back(quarterOf(g.cellOfIndex(i)));
        }
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        refresh(touched);
    }

    void RacerGrid::setFrontiers(const std::vector<std::pair<int, Eigen::Vector3d>> &clusters)
    {
        for (auto &c : cells_)
            c.frontiers.clear();
        for (const auto &kv : clusters)
            cells_[activeCellAt(kv.second)].frontiers.push_back(kv.first);
    }

    int RacerGrid::activeCellAt(const Eigen::Vector3d &p) const
    {
        const Box3 &box = map_.taskBox();
        int q[2];
        for (int a = 0; a < 2; ++a)
            q[a] = std::clamp((int)std::floor((p[a] - box.min[a]) / (0.5 * step_[a])), 0, 2 * dims_[a] - 1);
        const int c1 = (q[0] / 2) + dims_.x() * (q[1] / 2);
        return cells_[c1].active ? c1 : n1_ + 4 * c1 + (q[0] % 2) + 2 * (q[1] % 2);
    }

    bool RacerGrid::relevant(int id) const
    {
        const CellInfo &c = cells_[id];
        return c.unknown >= (std::size_t)config_.min_unknown || !c.frontiers.empty();
    }

    std::vector<int> RacerGrid::relevantCells() const
    {
        std::vector<int> out;
        for (int i = 0; i < (int)cells_.size(); ++i)
            if (cells_[i].active && relevant(i))
                out.push_back(i);
        return out;
    }

    bool RacerGrid::neighbours(int a, int b) const
    {
        const Eigen::Vector2i d = cells_[a].index - cells_[b].index;
        return std::abs(d.x()) <= 1 && std::abs(d.y()) <= 1;
    }

    bool RacerGrid::siblings(int a, int b) const
    {
        return a != b && cells_[a].level == 2 && cells_[b].level == 2 && cells_[a].parent == cells_[b].parent;
    }

    RacerGrid RacerGrid::recount() const
    {
        RacerGrid r(map_, config_);
        for (std::size_t i = 0; i < cells_.size(); ++i)
        {
            r.cells_[i].active = cells_[i].active;
            r.cells_[i].frontiers = cells_[i].frontiers;
        }
        return r;
    }
}  // namespace ompl_scope
