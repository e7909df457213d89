#include "ompl_scope/skeleton/FrontierAssignment.h"

#include "ompl_scope/world/Raycast.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace ompl_scope
{
    bool FrontierAssignment::sees(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
    {
        const GridGeometry &g = map_.geometry();
        const std::size_t last = g.index(g.cellOf(b).cwiseMax(Cell::Zero()).cwiseMin(g.dims - Cell::Ones()));
        return traverseGrid(g, a, b,
                            [&](std::size_t i, const Cell &) { return i == last || map_.state(i) == Voxel::Free; });
    }

    void FrontierAssignment::assign(const SkeletonGraph &graph, const FrontierCluster &c, Entry &e) const
    {
        e.mean = c.mean;
        e.node.assign(c.samples.size(), -1);
        e.stamp.assign(c.samples.size(), 0);
        // Nodes near the cluster once; each sample takes the nearest one that sees it.
        const double ext = (map_.geometry().center(c.box.max) - map_.geometry().center(c.box.min)).norm() * 0.5;
        const std::vector<int> near = graph.within(c.mean, 2.0 * range_ + ext);
        std::vector<Eigen::Vector3d> at(near.size());
        for (std::size_t k = 0; k < near.size(); ++k)
            at[k] = graph.nodes()[near[k]].position;
        // A node within range of a sample lies within range + the box's diagonal of the mean (the
        // samples and the mean are inside the box): only those are tried for the samples.
        const double reach = range_ + 2.0 * ext + 1e-6;
        std::vector<std::size_t> close;
        for (std::size_t k = 0; k < near.size(); ++k)
            if ((at[k] - c.mean).norm() <= reach)
                close.push_back(k);
        // Beyond these squared distances a node is surely farther than the range, or twice the
        // range (their square roots are not needed to tell).
        const double in2 = range_ * range_ * (1.0 + 1e-9), far2 = 4.0 * range_ * range_ * (1.0 + 1e-9);
        std::vector<std::pair<double, int>> order;
        for (std::size_t s = 0; s < c.samples.size(); ++s)
        {
            const Eigen::Vector3d &p = c.samples[s];
            // Only the nodes within range are tried, in (distance, id) order.
            order.clear();
            for (std::size_t k : close)
            {
                const double sq = (at[k] - p).squaredNorm();
                if (sq > in2)
                    continue;
                const double d = std::sqrt(sq);
                if (d <= range_)
                    order.emplace_back(d, near[k]);
            }
            // The nearest usually sees the sample: the least untried node is found by a scan, and
            // what is left after four that do not is sorted once and tried in order.
            for (std::size_t k = 0; k < order.size(); ++k)
            {
                if (k == 4)
                    std::sort(order.begin() + k, order.end());
                if (k < 4)
                    std::iter_swap(order.begin() + k, std::min_element(order.begin() + k, order.end()));
                if (sees(graph.nodes()[order[k].second].position, p))
                {
                    e.node[s] = order[k].second;
                    break;
                }
            }
            if (e.node[s] < 0)
            {
                // None in range sees it (rare): the least (distance, id) within twice the range.
                std::pair<double, int> nearest(0.0, -1);
                for (std::size_t k = 0; k < near.size(); ++k)
                {
                    const double sq = (at[k] - p).squaredNorm();
                    if (sq > far2)
                        continue;
                    const double d = std::sqrt(sq);
                    if (!(d <= 2.0 * range_))
                        continue;
                    const std::pair<double, int> o(d, near[k]);
                    if (nearest.second < 0 || o < nearest)
                        nearest = o;
                }
                e.node[s] = nearest.second;
            }
            e.stamp[s] = e.node[s] >= 0 ? graph.nodes()[e.node[s]].stamp : 0;
        }
    }

    int FrontierAssignment::update(const SkeletonGraph &graph, const FrontierManager &frontier)
    {
        const auto &gn = graph.nodes();
        // Nodes whose aggregate may change: those of every entry made, remade or dropped.
        std::vector<char> dirty(std::max(gn.size(), nodes_.size()), 0);
        std::vector<int> dirtyIds, remade;
        auto markEntry = [&](const Entry &e)
        {
            for (int n : e.node)
                if (n >= 0 && !dirty[n])
                {
                    dirty[n] = 1;
                    dirtyIds.push_back(n);
                }
        };
        // Entries whose nodes may have gone: after exactly one graph update, those with a sample on
        // a node it removed (ids are reused, so a reused id counts as removed); with no update,
        // none; otherwise (a new graph, a clear, several updates) every entry is scanned.
        const bool sameGraph = seen_ == &graph && graph.clears() == seenClears_;
        const bool unchanged = sameGraph && graph.revision() == seenRevision_;
        const bool oneUpdate = sameGraph && graph.revision() == seenRevision_ + 1;
        std::unordered_set<int> suspects;
        if (oneUpdate)
            for (int n : graph.removed())
                if (n < (int)nodes_.size())
                    for (const auto &cc : nodes_[n].clusters)
                        suspects.insert(cc.first);
        // Entries of the clusters still live carry this update's mark; the others are dropped below.
        ++updates_;
        int recomputed = 0;
        for (const FrontierCluster &c : frontier.clusters())
        {
            if (c.viewpoints.empty())
                continue;
            auto it = byCluster_.find(c.id);
            bool redo = it == byCluster_.end();
            if (!redo)
            {
                Entry &e = it->second;
                e.mark = updates_;
                if (unchanged || oneUpdate)
                    redo = e.orphan || (!suspects.empty() && suspects.count(c.id) > 0);
                else
                    for (std::size_t s = 0; s < e.node.size(); ++s)
                        if (e.node[s] < 0 || e.node[s] >= (int)gn.size() || !gn[e.node[s]].alive ||
                            gn[e.node[s]].stamp != e.stamp[s])
                        {
                            redo = true;
                            break;
                        }
                for (std::size_t k = 0; !redo && k < graph.added().size(); ++k)
                    if ((gn[graph.added()[k]].position - c.mean).norm() < range_ + 2.0)
                        redo = true;
            }
            if (redo)
            {
                Entry &e = byCluster_[c.id];
                e.mark = updates_;
                markEntry(e);
                assign(graph, c, e);
                markEntry(e);
                e.orphan = std::find(e.node.begin(), e.node.end(), -1) != e.node.end();
                remade.push_back(c.id);
                ++recomputed;
            }
        }
        for (auto it = byCluster_.begin(); it != byCluster_.end();)
            if (it->second.mark == updates_)
                ++it;
            else
            {
                markEntry(it->second);
                it = byCluster_.erase(it);
            }
        seen_ = &graph;
        seenRevision_ = graph.revision();
        seenClears_ = graph.clears();

        // A dirty node's aggregate is summed again over its clusters in ascending id, each one's
        // samples in order: the order a sum over every cluster would add them in, so the centroids
        // repeat to the bit whatever changed before.
        std::vector<int> cids(remade);
        for (int n : dirtyIds)
            if (n < (int)nodes_.size())
                for (const auto &cc : nodes_[n].clusters)
                    if (byCluster_.count(cc.first))
                        cids.push_back(cc.first);
        std::sort(cids.begin(), cids.end());
        cids.erase(std::unique(cids.begin(), cids.end()), cids.end());
        nodes_.resize(gn.size());
        for (int n : dirtyIds)
            if (n < (int)nodes_.size())
                nodes_[n] = NodeFrontier();
        for (int cid : cids)
            addSamples(cid, *frontier.find(cid), &dirty, nodes_);
        return recomputed;
    }

    bool FrontierAssignment::consistent(const SkeletonGraph &graph) const
    {
        const auto &gn = graph.nodes();
        for (const auto &kv : byCluster_)
            for (std::size_t s = 0; s < kv.second.node.size(); ++s)
            {
                const int n = kv.second.node[s];
                if (n >= 0 && (n >= (int)gn.size() || !gn[n].alive || gn[n].stamp != kv.second.stamp[s]))
                    return false;
            }
        return true;
    }

    void FrontierAssignment::addSamples(int cid, const FrontierCluster &c, const std::vector<char> *only,
                                        std::vector<NodeFrontier> &nodes) const
    {
        const Entry &e = byCluster_.at(cid);
        for (std::size_t s = 0; s < e.node.size(); ++s)
        {
            const int n = e.node[s];
            if (n < 0 || n >= (int)nodes.size() || (only != nullptr && !(*only)[n]))
                continue;
            NodeFrontier &nf = nodes[n];
            ++nf.count;
            nf.sum += c.samples[s];
            if (nf.clusters.empty() || nf.clusters.back().first != cid)
                nf.clusters.emplace_back(cid, 0);
            ++nf.clusters.back().second;
        }
    }

    std::vector<NodeFrontier> FrontierAssignment::recount(const FrontierManager &frontier) const
    {
        std::vector<NodeFrontier> out(nodes_.size());
        std::vector<int> ids;
        ids.reserve(byCluster_.size());
        for (const auto &kv : byCluster_)
            ids.push_back(kv.first);
        std::sort(ids.begin(), ids.end());
        for (int cid : ids)
            addSamples(cid, *frontier.find(cid), nullptr, out);
        return out;
    }

    std::vector<int> FrontierAssignment::activatedIds() const
    {
        std::vector<int> out;
        for (int i = 0; i < (int)nodes_.size(); ++i)
            if (nodes_[i].count > 0)
                out.push_back(i);
        return out;
    }
}  // namespace ompl_scope
