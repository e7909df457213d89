#include "ompl_scope/tsp/Construction.h"

#include <algorithm>
#include <numeric>

namespace ompl_scope
{
    namespace tsp
    {
        std::vector<std::vector<int>> neighbourLists(const CostMatrix &c, int k, bool incoming)
        {
            const int n = c.size();
            k = std::max(0, std::min(k, n - 1));
            std::vector<std::vector<int>> lists(n);
            std::vector<int> others;
            for (int i = 0; i < n; ++i)
            {
                others.clear();
                for (int j = 0; j < n; ++j)
                    if (j != i)
                        others.push_back(j);
                auto cost = [&](int j) { return incoming ? c(j, i) : c(i, j); };
                // Ties broken by index so the lists (and thus tours) do not depend on sort internals.
                auto less = [&](int a, int b) { return cost(a) < cost(b) || (cost(a) == cost(b) && a < b); };
                std::partial_sort(others.begin(), others.begin() + k, others.end(), less);
                lists[i].assign(others.begin(), others.begin() + k);
            }
            return lists;
        }

        std::vector<int> nearestNeighbourTour(const CostMatrix &c, int first)
        {
            const int n = c.size();
            std::vector<int> order{first};
            std::vector<char> used(n, 0);
            used[first] = 1;
            for (int step = 1; step < n; ++step)
            {
                const int from = order.back();
                int bestNode = -1;
                for (int j = 0; j < n; ++j)
                    if (!used[j] && (bestNode < 0 || c(from, j) < c(from, bestNode)))
                        bestNode = j;
                used[bestNode] = 1;
                order.push_back(bestNode);
            }
            return order;
        }

        std::vector<int> greedyTour(const CostMatrix &c, const std::vector<std::vector<int>> &out)
        {
            const int n = c.size();
            struct Arc
            {
                double cost;
                int from, to;
            };
            std::vector<Arc> arcs;
            for (int i = 0; i < n; ++i)
                for (int j : out[i])
                    arcs.push_back({c(i, j), i, j});
            std::stable_sort(arcs.begin(), arcs.end(), [](const Arc &a, const Arc &b) { return a.cost < b.cost; });
            std::vector<int> succ(n, -1), pred(n, -1), root(n);
            std::iota(root.begin(), root.end(), 0);
            auto find = [&](int v)
            {
                while (root[v] != v)
                    v = root[v] = root[root[v]];
                return v;
            };
            for (const Arc &a : arcs)
            {
                // Tail without successor, head without predecessor, different paths: no subcycle.
                if (succ[a.from] >= 0 || pred[a.to] >= 0 || find(a.from) == find(a.to))
                    continue;
                succ[a.from] = a.to;
                pred[a.to] = a.from;
                root[find(a.from)] = find(a.to);
            }
            // Chain the paths: from the tail of the current one jump to the nearest unused head.
            std::vector<char> used(n, 0);
            std::vector<int> order;
            int head = 0;
            while (pred[head] >= 0)
                head = pred[head];
            while (true)
            {
                for (int v = head; v >= 0; v = succ[v])
                    used[v] = 1, order.push_back(v);
                if ((int)order.size() == n)
                    break;
                const int tail = order.back();
                int bestHead = -1;
                for (int v = 0; v < n; ++v)
                    if (!used[v] && pred[v] < 0 && (bestHead < 0 || c(tail, v) < c(tail, bestHead)))
                        bestHead = v;
                head = bestHead;
            }
            return order;
        }

        void doubleBridge(std::vector<int> &order, Rng &rng, int maxSegment, std::vector<int> &touched)
        {
            const int n = (int)order.size();
            // Segment lengths >= 1 with at least one node left outside the window.
            const int cap = std::max(1, std::min(maxSegment, (n - 1) / 3));
            const int lb = 1 + rng.below(cap), lc = 1 + rng.below(cap), ld = 1 + rng.below(cap);
            const int first = rng.below(n);
            std::vector<int> window(lb + lc + ld);
            for (int t = 0; t < (int)window.size(); ++t)
                window[t] = order[(first + t) % n];
            // Endpoints of every changed edge, before the move.
            const int outside0 = order[(first + n - 1) % n], outside1 = order[(first + lb + lc + ld) % n];
            touched.insert(touched.end(), {outside0, outside1, window[0], window[lb - 1], window[lb],
                                           window[lb + lc - 1], window[lb + lc], window.back()});
            std::vector<int> moved;
            moved.insert(moved.end(), window.begin() + lb + lc, window.end());
            moved.insert(moved.end(), window.begin() + lb, window.begin() + lb + lc);
            moved.insert(moved.end(), window.begin(), window.begin() + lb);
            for (int t = 0; t < (int)moved.size(); ++t)
                order[(first + t) % n] = moved[t];
        }
    }  // namespace tsp
}  // namespace ompl_scope
