#include "ompl_scope/frontier/Frontier.h"

#include "ompl_scope/util/Angle.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace ompl_scope
{
    namespace
    {
        const int kN6[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    }

    FrontierManager::FrontierManager(const ExplorationMap &map, const DepthCamera &camera, double radius,
                                     const FrontierConfig &config)
      : map_(map)
      , camera_(camera)
      , radius_(radius)
      , config_(config)
      , flag_(map.geometry().size(), 0)
      , label_(map.geometry().dims, -1)
    {
    }

    void FrontierManager::reset()
    {
        std::fill(flag_.begin(), flag_.end(), 0);
        label_.reset();
        nFrontier_ = 0;
        clusters_.clear();
        indexOfId_.clear();
        removed_.clear();
        added_.clear();
        groupOf_.clear();
        updates_ = 0;
        nextId_ = 0;
        nextGroup_ = 0;
    }

    const FrontierCluster *FrontierManager::find(int id) const
    {
        if (id < 0 || id >= (int)indexOfId_.size() || indexOfId_[id] < 0)
            return nullptr;
        return &clusters_[indexOfId_[id]];
    }

    const FrontierCluster *FrontierManager::clusterWithViewpointNear(const Eigen::Vector3d &p, double r) const
    {
        for (const auto &c : clusters_)
            for (const auto &vp : c.viewpoints)
                if ((vp.position - p).squaredNorm() < r * r)
                    return &c;
        return nullptr;
    }

    bool FrontierManager::computeFlag(const Cell &c) const
    {
        if (!map_.taskCells().contains(c) || map_.state(c) != Voxel::Free)
            return false;
        const GridGeometry &g = map_.geometry();
        for (const auto &d : kN6)
        {
            const Cell n(c.x() + d[0], c.y() + d[1], c.z() + d[2]);
            if (g.inside(n) && map_.state(n) == Voxel::Unknown)
                return true;
        }
        return false;
    }

    int FrontierManager::markVisited(const Eigen::Vector3d &p, double yaw, std::size_t minAge)
    {
        int n = 0;
        for (auto &c : clusters_)
        {
            if (c.viewpoints.empty() || c.born + minAge > updates_)
                continue;
            const bool near = std::any_of(c.viewpoints.begin(), c.viewpoints.end(),
                                          [&](const Viewpoint &v) { return (v.position - p).squaredNorm() < 0.25; });
            // A cluster the camera did not face from the pose reached was not sensed: not hopeless.
            // (The ray casts last: only the few clusters with a viewpoint here pay for them.)
            if (near && visibleCount(p, yaw, c.samples) > 0)
            {
                c.viewpoints.clear();
                ++n;
            }
        }
        return n;
    }

    void FrontierManager::update(const MapUpdate &upd)
    {
        ++updates_;
        removed_.clear();
        added_.clear();
        const std::vector<std::size_t> dirty = reflag(upd);
        if (dirty.empty())
            return;
        std::vector<FrontierCluster> old;
        const std::vector<std::size_t> seeds = releaseGroups(touchedGroups(dirty), dirty, old);
        adopt(old, scanComponents(seeds));
        // The released clusters left gaps and the kept and new ones were appended: index them anew.
        indexOfId_.resize(nextId_, -1);
        for (int id : removed_)
            indexOfId_[id] = -1;
        for (std::size_t k = 0; k < clusters_.size(); ++k)
            indexOfId_[clusters_[k].id] = (int)k;
    }

    std::vector<std::size_t> FrontierManager::reflag(const MapUpdate &upd)
    {
        // 1. Flags change only at changed cells and their 6-neighbours.
        const GridGeometry &g = map_.geometry();
        std::vector<std::size_t> dirty;
        seenList_.clear();
        for (std::size_t i : upd.changed)
        {
            const Cell c = g.cellOfIndex(i);
            for (int k = -1; k < 6; ++k)
            {
                const Cell n = k < 0 ? c : Cell(c.x() + kN6[k][0], c.y() + kN6[k][1], c.z() + kN6[k][2]);
                if (!g.inside(n))
                    continue;
                const std::size_t j = g.index(n);
                if (flag_[j] & kSeen)
                    continue;
                seenList_.push_back(j);
                const std::uint8_t f = computeFlag(n) ? 1 : 0;
                const bool flip = f != flag_[j];
                flag_[j] = f | kSeen;
                if (flip)
                {
                    nFrontier_ += f ? 1 : -1;
                    dirty.push_back(j);
                }
            }
        }
        for (std::size_t j : seenList_)
            flag_[j] &= ~kSeen;
        return dirty;
    }

    std::unordered_set<int> FrontierManager::touchedGroups(const std::vector<std::size_t> &dirty) const
    {
        // 2. Groups touched: owners of dirty cells and of frontier cells next to new frontier.
        const GridGeometry &g = map_.geometry();
        std::unordered_set<int> groups;
        auto ownerGroup = [&](std::size_t j)
        {
            if (label_.get(j) >= 0)
                groups.insert(groupOf_.at(label_.get(j)));
        };
        for (std::size_t j : dirty)
        {
            ownerGroup(j);
            if (!flag_[j])
                continue;
            const Cell c = g.cellOfIndex(j);
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                    {
                        const Cell n(c.x() + dx, c.y() + dy, c.z() + dz);
                        if (g.inside(n))
                            ownerGroup(g.index(n));
                    }
        }
        return groups;
    }

    std::vector<std::size_t> FrontierManager::releaseGroups(const std::unordered_set<int> &groups,
                                                            const std::vector<std::size_t> &dirty,
                                                            std::vector<FrontierCluster> &old)
    {
        // 3. Remove those groups; their still-frontier cells and the dirty ones seed the rescan.
        std::vector<std::size_t> seeds;
        for (auto it = clusters_.begin(); it != clusters_.end();)
        {
            if (groups.count(it->group))
            {
                for (std::size_t j : it->cells)
                {
                    label_.set(j, -1);
                    if (flag_[j])
                        seeds.push_back(j);
                }
                groupOf_.erase(it->id);
                old.push_back(std::move(*it));
                it = clusters_.erase(it);
            }
            else
                ++it;
        }
        for (std::size_t j : dirty)
            if (flag_[j] && label_.get(j) < 0)
                seeds.push_back(j);
        return seeds;
    }

    std::vector<FrontierCluster> FrontierManager::scanComponents(const std::vector<std::size_t> &seeds)
    {
        // 4. 26-connected components over unlabelled frontier cells.
        const GridGeometry &g = map_.geometry();
        const int kVisiting = -2;  // visited mark kept in label_ during the scan
        std::vector<FrontierCluster> fresh;
        for (std::size_t s : seeds)
        {
            if (!flag_[s] || label_.get(s) != -1)
                continue;
            std::vector<std::size_t> comp{s}, stack{s};
            label_.set(s, kVisiting);
            while (!stack.empty())
            {
                const Cell c = g.cellOfIndex(stack.back());
                stack.pop_back();
                for (int dz = -1; dz <= 1; ++dz)
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                        {
                            const Cell n(c.x() + dx, c.y() + dy, c.z() + dz);
                            if (!g.inside(n))
                                continue;
                            const std::size_t j = g.index(n);
                            if (flag_[j] && label_.get(j) == -1)
                            {
                                label_.set(j, kVisiting);
                                comp.push_back(j);
                                stack.push_back(j);
                            }
                        }
            }
            if ((int)comp.size() < config_.min_cluster_size)
            {
                for (std::size_t j : comp)
                    label_.set(j, -1);
                continue;
            }
            const int group = nextGroup_++;
            const std::size_t first = fresh.size();
            buildCluster(std::move(comp), fresh);
            for (std::size_t k = first; k < fresh.size(); ++k)
                fresh[k].group = group;
        }
        return fresh;
    }

    void FrontierManager::adopt(std::vector<FrontierCluster> &old, std::vector<FrontierCluster> fresh)
    {
        // 5. Keep ids (and viewpoints) of clusters whose cells are unchanged.
        for (auto &o : old)
            std::sort(o.cells.begin(), o.cells.end());
        std::vector<bool> reused(old.size(), false);
        for (auto &c : fresh)
        {
            std::sort(c.cells.begin(), c.cells.end());
            bool found = false;
            for (std::size_t k = 0; k < old.size() && !found; ++k)
                if (!reused[k] && old[k].cells == c.cells)
                {
                    reused[k] = found = true;
                    c.id = old[k].id;
                    c.viewpoints = std::move(old[k].viewpoints);
                    c.born = old[k].born;
                }
            if (!found)
            {
                c.id = nextId_++;
                c.born = updates_;
                computeViewpoints(c);
                added_.push_back(c.id);
            }
            for (std::size_t j : c.cells)
                label_.set(j, c.id);
            groupOf_[c.id] = c.group;
            clusters_.push_back(std::move(c));
        }
        for (std::size_t k = 0; k < old.size(); ++k)
            if (!reused[k])
                removed_.push_back(old[k].id);
    }

    void FrontierManager::buildCluster(std::vector<std::size_t> cells, std::vector<FrontierCluster> &out) const
    {
        FrontierCluster c;
        c.cells = std::move(cells);
        finishCluster(c);
        // FUEL's split: a cluster wider than split_xy is cut across its principal xy axis.
        double worst = 0;
        for (const auto &s : c.samples)
            worst = std::max(worst, (s - c.mean).head<2>().norm());
        if (worst <= config_.split_xy || c.cells.size() < 2)
        {
            out.push_back(std::move(c));
            return;
        }
        const GridGeometry &g = map_.geometry();
        Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
        for (std::size_t j : c.cells)
        {
            const Eigen::Vector2d d = (g.center(g.cellOfIndex(j)) - c.mean).head<2>();
            cov += d * d.transpose();
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
        const Eigen::Vector2d axis = es.eigenvectors().col(1);
        std::vector<std::size_t> a, b;
        for (std::size_t j : c.cells)
            (((g.center(g.cellOfIndex(j)) - c.mean).head<2>().dot(axis) >= 0) ? a : b).push_back(j);
        if (a.empty() || b.empty())
        {
            out.push_back(std::move(c));
            return;
        }
        buildCluster(std::move(a), out);
        buildCluster(std::move(b), out);
    }

    void FrontierManager::finishCluster(FrontierCluster &c) const
    {
        const GridGeometry &g = map_.geometry();
        c.mean.setZero();
        c.box = CellBox();
        std::unordered_set<long long> lattice;
        c.samples.clear();
        for (std::size_t j : c.cells)
        {
            const Cell cell = g.cellOfIndex(j);
            const Eigen::Vector3d p = g.center(cell);
            c.mean += p;
            c.box.extend(cell);
            const long long kx = (long long)std::floor(p.x() / config_.downsample) & 0x1FFFFF;
            const long long ky = (long long)std::floor(p.y() / config_.downsample) & 0x1FFFFF;
            const long long kz = (long long)std::floor(p.z() / config_.downsample) & 0x1FFFFF;
            if (lattice.insert((kx << 42) | (ky << 21) | kz).second)
                c.samples.push_back(p);
        }
        c.mean /= (double)c.cells.size();
    }

    double FrontierManager::facingYaw(const Eigen::Vector3d &p, const std::vector<Eigen::Vector3d> &samples)
    {
        double sx = 0, sy = 0;
        for (const auto &s : samples)
        {
            const Eigen::Vector2d d = (s - p).head<2>();
            const double n = d.norm();
            if (n > 1e-9)
            {
                sx += d.x() / n;
                sy += d.y() / n;
            }
        }
        return wrapYaw(std::atan2(sy, sx));
    }

    int FrontierManager::visibleCount(const Eigen::Vector3d &p, double yaw,
                                      const std::vector<Eigen::Vector3d> &samples) const
    {
        int n = 0;
        const DepthCamera::Frustum frustum(camera_, p, yaw);
        for (const auto &s : samples)
            if (frustum.contains(s) && map_.segmentFree(p, s))
                ++n;
        return n;
    }

    void FrontierManager::computeViewpoints(FrontierCluster &c) const
    {
        c.viewpoints.clear();
        const GridGeometry &g = map_.geometry();
        const Box3 mb = g.bounds();
        const Box3 &task = map_.taskBox();
        const double clear = radius_ + config_.vp_margin;
        const int minVis = std::max(3, std::min(config_.min_visible, (int)c.samples.size() / 2));
        // Heights: the cluster's own, and mid task height when far from it (floor/ceiling frontiers).
        std::vector<double> heights{c.mean.z()};
        const double mid = 0.5 * (task.min.z() + task.max.z());
        if (std::abs(mid - c.mean.z()) > 0.4)
            heights.push_back(mid);
        const double dphi = config_.vp_dphi_deg * M_PI / 180.0;
        std::vector<Eigen::Vector3d> candidates;
        auto ring = [&](double z0)
        {
            const double z = std::clamp(z0, mb.min.z() + clear, mb.max.z() - clear);
            for (int ri = 0; ri < config_.vp_rings; ++ri)
            {
                const double r = config_.vp_rings > 1 ? config_.vp_r_min + (config_.vp_r_max - config_.vp_r_min) * ri /
                                                                               (config_.vp_rings - 1) :
                                                        config_.vp_r_min;
                for (double phi = 0; phi < 2 * M_PI - 1e-9; phi += dphi)
                {
                    const Eigen::Vector3d p(c.mean.x() + r * std::cos(phi), c.mean.y() + r * std::sin(phi), z);
                    if (mb.contains(p))
                        candidates.push_back(p);
                }
            }
            // Each candidate is judged on its own (clearance, heading, samples in view), so the
            // threads take every size()-th one (neighbouring candidates cost alike) and the kept
            // ones are appended in candidate order.
            std::vector<Viewpoint> judged(candidates.size());
            auto judge = [&](unsigned part, std::size_t, std::size_t)
            {
                const unsigned parts = workers_ ? workers_->size() : 1;
                for (std::size_t k = part; k < candidates.size(); k += parts)
                {
                    Viewpoint &v = judged[k];
                    v.position = candidates[k];
                    v.gain = -1;
                    if (!map_.sphereFree(v.position, clear))
                        continue;
                    v.yaw = facingYaw(v.position, c.samples);
                    v.gain = visibleCount(v.position, v.yaw, c.samples);
                }
            };
            if (workers_ && workers_->size() > 1 && candidates.size() > 1)
                workers_->parallelFor(workers_->size(), judge);
            else
                judge(0, 0, candidates.size());
            for (const Viewpoint &v : judged)
                if (v.gain >= minVis)
                    c.viewpoints.push_back(v);
            candidates.clear();
        };
        for (double z0 : heights)
            ring(z0);
        // None at those heights (frontier seen through a stairwell or over a ledge, with only
        // unknown space level with it): look from above or below, within the vertical FoV.
        for (int k = 1; c.viewpoints.empty() && k <= config_.vp_extra_levels; ++k)
            for (double sgn : {-1.0, 1.0})
                ring(c.mean.z() + sgn * k * config_.vp_level_step);
        std::stable_sort(c.viewpoints.begin(), c.viewpoints.end(),
                         [](const Viewpoint &a, const Viewpoint &b) { return a.gain > b.gain; });
        if ((int)c.viewpoints.size() > config_.max_viewpoints)
            c.viewpoints.resize(config_.max_viewpoints);
        (void)g;
    }
}  // namespace ompl_scope
