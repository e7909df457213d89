#include "ompl_scope/skeleton/SkeletonGraph.h"

#include <algorithm>
#include <deque>
#include <functional>

namespace ompl_scope
{
    namespace
    {
        using Item = std::pair<double, int>;

        /** Dijkstra from the seeded heap (a min-heap of (distance, node)): pops in (distance, node)
            order, skips stale entries and those beyond maxDist, calls settle(u, d) (false stops the
            search before u's edges are relaxed) and relaxes u's edges through edges(u, f), f(v,
            length): a shorter distance within maxDist goes through relax(v, u, distance) and onto the
            heap. Every search of the graph relaxes in this one order, so their distances agree to
            the bit whatever each keeps. */
        template <typename DistOf, typename Edges, typename Settle, typename Relax>
        void dijkstra(std::vector<Item> &heap, double maxDist, DistOf &&distOf, Edges &&edges, Settle &&settle,
                      Relax &&relax)
        {
            const std::greater<Item> later;
            while (!heap.empty())
            {
                std::pop_heap(heap.begin(), heap.end(), later);
                const auto [d, u] = heap.back();
                heap.pop_back();
                if (d > distOf(u) || d > maxDist)
                    continue;
                if (!settle(u, d))
                    return;
                edges(u,
                      [&, d = d, u = u](int v, double len)
                      {
                          const double nd = d + len;
                          if (nd < distOf(v) && nd <= maxDist)
                          {
                              relax(v, u, nd);
                              heap.emplace_back(nd, v);
                              std::push_heap(heap.begin(), heap.end(), later);
                          }
                      });
            }
        }

        /** The edges of nodes as dijkstra() reads them, with the lengths every search adds. */
        auto nodeEdges(const std::vector<SkeletonNode> &nodes)
        {
            return [&nodes](int u, auto &&f)
            {
                for (int v : nodes[u].adj)
                    f(v, (nodes[v].position - nodes[u].position).norm());
            };
        }

        /** Pushes (d, v) onto the min-heap. */
        void seed(std::vector<Item> &heap, double d, int v)
        {
            heap.emplace_back(d, v);
            std::push_heap(heap.begin(), heap.end(), std::greater<Item>());
        }
    }  // namespace

    std::vector<int> GraphSearch::pathTo(int n) const
    {
        std::vector<int> path;
        if (n < 0 || n >= (int)dist.size() || dist[n] == SkeletonGraph::kInf)
            return path;
        for (int v = n; v >= 0; v = pred[v])
            path.push_back(v);
        std::reverse(path.begin(), path.end());
        return path;
    }

    GraphSearch SkeletonGraph::search(const std::vector<std::pair<int, double>> &sources, double maxDist) const
    {
        return searchUntil(sources, maxDist, nullptr);
    }

    GraphSearch SkeletonGraph::searchUntilSettled(const std::vector<std::pair<int, double>> &sources,
                                                  const std::vector<int> &targets) const
    {
        return searchUntil(sources, kInf, &targets);
    }

    GraphSearch SkeletonGraph::searchUntil(const std::vector<std::pair<int, double>> &sources, double maxDist,
                                           const std::vector<int> *targets) const
    {
        GraphSearch r;
        r.dist.assign(nodes_.size(), kInf);
        r.hops.assign(nodes_.size(), -1);
        r.pred.assign(nodes_.size(), -1);
        std::vector<Item> heap;
        for (const auto &s : sources)
            if (s.first >= 0 && s.first < (int)nodes_.size() && nodes_[s.first].alive && s.second < r.dist[s.first])
            {
                r.dist[s.first] = s.second;
                r.hops[s.first] = 0;
                seed(heap, s.second, s.first);
            }
        // Targets still to settle (a node is settled at its first pop at its final distance).
        std::vector<char> pending;
        int left = 0;
        if (targets != nullptr)
        {
            pending.assign(nodes_.size(), 0);
            for (int t : *targets)
                if (t >= 0 && t < (int)nodes_.size() && nodes_[t].alive && !pending[t])
                {
                    pending[t] = 1;
                    ++left;
                }
            if (left == 0)
                return r;
        }
        dijkstra(
            heap, maxDist, [&](int v) { return r.dist[v]; }, nodeEdges(nodes_),
            [&](int u, double) { return targets == nullptr || !pending[u] || (pending[u] = 0, --left > 0); },
            [&](int v, int u, double nd)
            {
                r.dist[v] = nd;
                r.hops[v] = r.hops[u] + 1;
                r.pred[v] = u;
            });
        return r;
    }

    std::vector<std::vector<double>> SkeletonGraph::groupDistances(const std::vector<std::vector<int>> &groups) const
    {
        const int g = (int)groups.size();
        std::vector<std::vector<double>> out(g);
        if (g < 2)
            return out;
        // Compact adjacency of the live nodes: offsets, neighbours and the lengths search() adds.
        const int n = (int)nodes_.size();
        std::vector<int> first(n + 1, 0), to;
        std::vector<double> len;
        for (int u = 0; u < n; ++u)
        {
            if (nodes_[u].alive)
                for (int v : nodes_[u].adj)
                {
                    to.push_back(v);
                    len.push_back((nodes_[v].position - nodes_[u].position).norm());
                }
            first[u + 1] = (int)to.size();
        }
        std::vector<int> groupOf(n, -1);
        for (int k = 0; k < g; ++k)
            for (int t : groups[k])
                if (t >= 0 && t < n && nodes_[t].alive)
                    groupOf[t] = k;
        // Groups with a live node of their own: the others cannot be reached and are not waited for.
        std::vector<char> live(g, 0);
        for (int u = 0; u < n; ++u)
            if (groupOf[u] >= 0)
                live[groupOf[u]] = 1;
        std::vector<double> dist(n, kInf);
        std::vector<int> seen;  // nodes whose dist was set: reset after each search
        std::vector<Item> heap;
        const auto compact = [&](int u, auto &&f)
        {
            for (int e = first[u]; e < first[u + 1]; ++e)
                f(to[e], len[e]);
        };
        for (int i = 0; i + 1 < g; ++i)
        {
            out[i].assign(g, kInf);
            // Later groups still without a settled node.
            std::vector<char> pending(live.begin(), live.end());
            std::fill(pending.begin(), pending.begin() + i + 1, 0);
            int left = (int)std::count(pending.begin(), pending.end(), 1);
            heap.clear();
            for (int sNode : groups[i])
                if (sNode >= 0 && sNode < n && nodes_[sNode].alive && 0.0 < dist[sNode])
                {
                    dist[sNode] = 0.0;
                    seen.push_back(sNode);
                    seed(heap, 0.0, sNode);
                }
            if (left > 0)
                dijkstra(
                    heap, kInf, [&](int v) { return dist[v]; }, compact,
                    [&](int u, double d)
                    {
                        const int k = groupOf[u];
                        if (k > i && pending[k])
                        {
                            pending[k] = 0;
                            out[i][k] = d;
                            return --left > 0;
                        }
                        return true;
                    },
                    [&](int v, int, double nd)
                    {
                        if (dist[v] == kInf)
                            seen.push_back(v);
                        dist[v] = nd;
                    });
            for (int v : seen)
                dist[v] = kInf;
            seen.clear();
        }
        return out;
    }

    std::vector<std::pair<int, double>> SkeletonGraph::boundedSearch(int source, double maxDist,
                                                                     SearchScratch &scratch) const
    {
        std::vector<std::pair<int, double>> out;
        if (source < 0 || source >= (int)nodes_.size() || !nodes_[source].alive)
            return out;
        if (scratch.stamp.size() < nodes_.size())
        {
            scratch.dist.resize(nodes_.size(), kInf);
            scratch.stamp.resize(nodes_.size(), 0);
        }
        if (++scratch.epoch == 0)  // wrapped: every old stamp could read as current
        {
            std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0u);
            scratch.epoch = 1;
        }
        const unsigned e = scratch.epoch;
        auto distOf = [&](int v) { return scratch.stamp[v] == e ? scratch.dist[v] : kInf; };
        scratch.dist[source] = 0.0;
        scratch.stamp[source] = e;
        out.emplace_back(source, 0.0);
        std::vector<Item> heap;
        seed(heap, 0.0, source);
        dijkstra(
            heap, maxDist, distOf, nodeEdges(nodes_), [](int, double) { return true; },
            [&](int v, int, double nd)
            {
                if (scratch.stamp[v] != e)
                    out.emplace_back(v, 0.0);
                scratch.dist[v] = nd;
                scratch.stamp[v] = e;
            });
        for (auto &o : out)
            o.second = scratch.dist[o.first];
        std::sort(out.begin(), out.end());
        return out;
    }

    std::vector<int> SkeletonGraph::hopsFrom(const std::vector<int> &sources, int maxHops) const
    {
        std::vector<int> h(nodes_.size(), -1);
        std::deque<int> q;
        for (int s : sources)
            if (s >= 0 && s < (int)nodes_.size() && nodes_[s].alive && h[s] < 0)
            {
                h[s] = 0;
                q.push_back(s);
            }
        while (!q.empty())
        {
            const int u = q.front();
            q.pop_front();
            if (h[u] >= maxHops)
                continue;
            for (int v : nodes_[u].adj)
                if (h[v] < 0)
                {
                    h[v] = h[u] + 1;
                    q.push_back(v);
                }
        }
        return h;
    }

    void SkeletonGraph::writeGraphML(std::ostream &out, const std::vector<int> &activated,
                                     const std::vector<int> &region) const
    {
        out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\">\n"
               "  <key id=\"x\" for=\"node\" attr.name=\"x\" attr.type=\"double\"/>\n"
               "  <key id=\"y\" for=\"node\" attr.name=\"y\" attr.type=\"double\"/>\n"
               "  <key id=\"z\" for=\"node\" attr.name=\"z\" attr.type=\"double\"/>\n"
               "  <key id=\"clearance\" for=\"node\" attr.name=\"clearance\" attr.type=\"double\"/>\n"
               "  <key id=\"activated\" for=\"node\" attr.name=\"activated\" attr.type=\"boolean\"/>\n"
               "  <key id=\"region\" for=\"node\" attr.name=\"region\" attr.type=\"int\"/>\n"
               "  <key id=\"weight\" for=\"edge\" attr.name=\"weight\" attr.type=\"double\"/>\n"
               "  <graph id=\"skeleton\" edgedefault=\"undirected\">\n";
        for (int i = 0; i < (int)nodes_.size(); ++i)
        {
            const SkeletonNode &n = nodes_[i];
            if (!n.alive)
                continue;
            const bool act = i < (int)activated.size() && activated[i] != 0;
            const int reg = i < (int)region.size() ? region[i] : -1;
            out << "    <node id=\"n" << i << "\"><data key=\"x\">" << n.position.x() << "</data><data key=\"y\">"
                << n.position.y() << "</data><data key=\"z\">" << n.position.z() << "</data><data key=\"clearance\">"
                << n.clearance << "</data><data key=\"activated\">" << (act ? "true" : "false")
                << "</data><data key=\"region\">" << reg << "</data></node>\n";
        }
        for (int i = 0; i < (int)nodes_.size(); ++i)
            if (nodes_[i].alive)
                for (int j : nodes_[i].adj)
                    if (j > i)
                        out << "    <edge source=\"n" << i << "\" target=\"n" << j << "\"><data key=\"weight\">"
                            << (nodes_[i].position - nodes_[j].position).norm() << "</data></edge>\n";
        out << "  </graph>\n</graphml>\n";
    }
}  // namespace ompl_scope
