#include "ompl_scope/regions/RegionAnalysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace ompl_scope
{
    UnionFind::UnionFind(int n) : parent_(n), size_(n, 1)
    {
        for (int i = 0; i < n; ++i)
            parent_[i] = i;
    }

    int UnionFind::find(int x)
    {
        while (parent_[x] != x)
        {
            parent_[x] = parent_[parent_[x]];
            x = parent_[x];
        }
        return x;
    }

    void UnionFind::unite(int a, int b)
    {
        a = find(a);
        b = find(b);
        if (a == b)
            return;
        if (size_[a] < size_[b])
            std::swap(a, b);
        parent_[b] = a;
        size_[a] += size_[b];
    }

    std::vector<int> kMeans(const std::vector<Eigen::Vector3d> &points, int k, int iterations)
    {
        const int n = (int)points.size();
        k = std::max(1, std::min(k, n));
        std::vector<int> label(n, 0);
        if (n == 0)
            return label;
        std::vector<Eigen::Vector3d> centres{points[0]};
        std::vector<double> dmin(n, std::numeric_limits<double>::infinity());
        while ((int)centres.size() < k)
        {
            int far = 0;
            for (int i = 0; i < n; ++i)
            {
                dmin[i] = std::min(dmin[i], (points[i] - centres.back()).squaredNorm());
                if (dmin[i] > dmin[far])
                    far = i;
            }
            centres.push_back(points[far]);
        }
        for (int it = 0; it < iterations; ++it)
        {
            bool changed = false;
            for (int i = 0; i < n; ++i)
            {
                int best = 0;
                double bestD = (points[i] - centres[0]).squaredNorm();
                for (int c = 1; c < k; ++c)
                {
                    const double d = (points[i] - centres[c]).squaredNorm();
                    if (d < bestD)
                    {
                        bestD = d;
                        best = c;
                    }
                }
                changed |= best != label[i] || it == 0;
                label[i] = best;
            }
            if (!changed)
                break;
            std::vector<Eigen::Vector3d> sum(k, Eigen::Vector3d::Zero());
            std::vector<int> cnt(k, 0);
            for (int i = 0; i < n; ++i)
            {
                sum[label[i]] += points[i];
                ++cnt[label[i]];
            }
            for (int c = 0; c < k; ++c)
                if (cnt[c] > 0)
                    centres[c] = sum[c] / cnt[c];
        }
        return label;
    }

    RegionResult analyzeRegions(const std::vector<RegionInput> &in, const std::function<double(int, int)> &dskel,
                                const RegionConfig &config, IntersectionCache *cache)
    {
        const int n = (int)in.size();
        RegionResult res;
        // Index of each node id (ids are skeleton ids: small and non-negative).
        int maxId = cache != nullptr && !cache->nodes.empty() ? cache->nodes.back() : -1;
        for (const RegionInput &r : in)
        {
            if (r.node < 0)
                throw std::invalid_argument("analyzeRegions: negative node id " + std::to_string(r.node));
            maxId = std::max(maxId, r.node);
        }
        std::vector<int> indexOf(maxId + 1, -1);
        for (int i = 0; i < n; ++i)
            indexOf[in[i].node] = i;
        // A node keeps its cached box and pairs when its probes are the cached input's (not fresh,
        // and in that input); the pairs of every other node are looked for and counted.
        std::vector<char> known(n, 0);
        std::vector<Eigen::Vector4d> box(n, Eigen::Vector4d(1e18, 1e18, -1e18, -1e18));
        if (cache != nullptr)
            for (std::size_t k = 0; k < cache->nodes.size(); ++k)
            {
                const int i = indexOf[cache->nodes[k]];
                if (i >= 0 && !in[i].fresh)
                {
                    known[i] = 1;
                    box[i] = cache->boxes[k];
                }
            }
        // 2-D box of each node's valid probes: pairs whose boxes miss each other cannot intersect.
        for (int i = 0; i < n; ++i)
            if (!known[i])
                for (const Probe &p : in[i].probes)
                    if (p.valid)
                    {
                        box[i].head<2>() = box[i].head<2>().cwiseMin(p.a.cwiseMin(p.b));
                        box[i].tail<2>() = box[i].tail<2>().cwiseMax(p.a.cwiseMax(p.b));
                    }
        // (i, j, C_ij) with i < j; C_ij < 0: still to count.
        std::vector<std::tuple<int, int, int>> kept, found;
        if (cache != nullptr)
            for (const auto &[key, c] : cache->pairs)
            {
                const int i = indexOf[key >> 32], j = indexOf[(std::uint32_t)key];
                if (i >= 0 && j >= 0 && known[i] && known[j])
                    kept.emplace_back(std::min(i, j), std::max(i, j), c);
            }
        // Sweep along x over the boxes sorted by their lower x: the overlapping pairs at the cost
        // of the overlaps (two known nodes' pairs are the kept ones).
        std::vector<int> order(n);
        for (int i = 0; i < n; ++i)
            order[i] = i;
        std::sort(order.begin(), order.end(),
                  [&](int a, int b) { return box[a].x() < box[b].x() || (box[a].x() == box[b].x() && a < b); });
        for (int p = 0; p < n; ++p)
        {
            const int i = order[p];
            for (int q = p + 1; q < n; ++q)
            {
                const int j = order[q];
                if (box[j].x() > box[i].z())
                    break;
                if ((known[i] && known[j]) || box[i].x() > box[j].z() || box[i].y() > box[j].w() ||
                    box[j].y() > box[i].w())
                    continue;
                found.emplace_back(std::min(i, j), std::max(i, j), -1);
            }
        }
        // Taken in (i, j) order, as a double loop would take them (the union-find's roots follow it).
        if (!std::is_sorted(kept.begin(), kept.end()))
            std::sort(kept.begin(), kept.end());
        std::sort(found.begin(), found.end());
        std::vector<std::tuple<int, int, int>> pairs(kept.size() + found.size());
        std::merge(kept.begin(), kept.end(), found.begin(), found.end(), pairs.begin());
        std::vector<std::vector<std::pair<int, int>>> inter(n);  // (j, C_ij), C_ij > 0
        UnionFind uf(n);
        IntersectionCache next;
        next.pairs.reserve(pairs.size());
        for (auto &[i, j, c] : pairs)
        {
            if (c < 0)
                c = countIntersections(in[i].probes, in[j].probes);
            if (cache != nullptr)
            {
                const int a = std::min(in[i].node, in[j].node), b = std::max(in[i].node, in[j].node);
                next.pairs.emplace_back(((std::uint64_t)(std::uint32_t)a << 32) | (std::uint32_t)b, c);
            }
            if (c == 0)
                continue;
            inter[i].emplace_back(j, c);
            inter[j].emplace_back(i, c);
            // A pair already in one set cannot change the sets (nor their roots): its d_skel is
            // not needed.
            if (c >= config.N_thr && uf.find(i) != uf.find(j) && dskel(in[i].node, in[j].node) < config.D_prox)
                uf.unite(i, j);
        }
        if (cache != nullptr)
        {
            if (!std::is_sorted(next.pairs.begin(), next.pairs.end()))
                std::sort(next.pairs.begin(), next.pairs.end());
            next.nodes.reserve(n);
            next.boxes.reserve(n);
            for (int id = 0; id <= maxId; ++id)
                if (indexOf[id] >= 0)
                {
                    next.nodes.push_back(id);
                    next.boxes.push_back(box[indexOf[id]]);
                }
            *cache = std::move(next);
        }
        // Regions: union-find roots in ascending order, then k-means splits of the large ones.
        std::vector<std::vector<int>> byRoot(n);
        for (int i = 0; i < n; ++i)
            byRoot[uf.find(i)].push_back(i);
        std::vector<std::vector<int>> groups;
        for (std::vector<int> &members : byRoot)
        {
            if (members.empty())
                continue;
            if ((int)members.size() <= config.T_size)
            {
                groups.push_back(std::move(members));
                continue;
            }
            std::vector<Eigen::Vector3d> pts;
            for (int i : members)
                pts.push_back(in[i].centroid);
            const int k = (int)std::ceil((double)members.size() / std::max(1, config.T_size));
            const std::vector<int> lab = kMeans(pts, k);
            std::vector<std::vector<int>> parts(k);
            for (std::size_t q = 0; q < lab.size(); ++q)
                parts[lab[q]].push_back(members[q]);
            for (auto &p : parts)
                if (!p.empty())
                    groups.push_back(p);
        }
        std::vector<int> regionOfIdx(n, -1);
        for (std::size_t r = 0; r < groups.size(); ++r)
            for (int i : groups[r])
                regionOfIdx[i] = (int)r;
        for (std::size_t r = 0; r < groups.size(); ++r)
        {
            Region reg;
            double dsum[8] = {0}, dcnt[8] = {0};
            for (int i : groups[r])
            {
                reg.nodes.push_back(in[i].node);
                res.regionOf[in[i].node] = (int)r;
                for (const auto &e : inter[i])
                    if (regionOfIdx[e.first] != (int)r)
                        ++reg.n_ext;
                for (const Probe &p : in[i].probes)
                    if (p.valid)
                    {
                        dsum[p.dir] += p.depth;
                        dcnt[p.dir] += 1;
                    }
            }
            std::sort(reg.nodes.begin(), reg.nodes.end());
            double sq = 0;
            for (int k = 0; k < 8; ++k)
                if (dcnt[k] > 0)
                    sq += (dsum[k] / dcnt[k]) * (dsum[k] / dcnt[k]);
            reg.d_avg = std::sqrt(sq);
            reg.s_iso = isolationScore(config.alpha, config.beta, reg.n_ext, reg.d_avg);
            res.regions.push_back(reg);
        }
        return res;
    }
}  // namespace ompl_scope
