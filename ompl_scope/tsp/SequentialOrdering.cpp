#include "ompl_scope/tsp/SequentialOrdering.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "ompl_scope/tsp/Construction.h"
#include "ompl_scope/tsp/Exact.h"
#include "ompl_scope/util/Error.h"

namespace ompl_scope
{
    namespace tsp
    {
        namespace
        {
            /** State of the SOP heuristic: the constraint lists and position scratch space. */
            class SopSearch
            {
            public:
                SopSearch(const CostMatrix &c, int start, const std::vector<std::vector<int>> &before,
                          const std::vector<std::vector<int>> &after)
                  : c_(c), n_(c.size()), start_(start), before_(before), after_(after), pos_(c.size())
                {
                }

                /** Cheapest feasible insertion; noise > 0 randomizes the choice for restarts. Nodes
                    become insertable once all their predecessors are in, so successors never sit
                    earlier and only a lower bound on the position applies. */
                std::vector<int> insertion(Rng &rng, double noise)
                {
                    std::vector<int> path{start_}, waiting(n_, 0);
                    for (int v = 0; v < n_; ++v)
                        waiting[v] = (int)before_[v].size();
                    std::vector<char> in(n_, 0);
                    in[start_] = 1;
                    for (int v : after_[start_])
                        --waiting[v];
                    while ((int)path.size() < n_)
                    {
                        index(path);
                        int bestNode = -1, bestPos = -1;
                        double bestScore = 0.0;
                        const int len = (int)path.size();
                        for (int v = 0; v < n_; ++v)
                        {
                            if (in[v] || waiting[v] > 0)
                                continue;
                            int lo = 1;
                            for (int u : before_[v])
                                lo = std::max(lo, pos_[u] + 1);
                            const double factor = 1.0 + noise * rng.uniform();
                            for (int q = lo; q <= len; ++q)
                            {
                                const double add =
                                    c_(path[q - 1], v) + (q < len ? c_(v, path[q]) - c_(path[q - 1], path[q]) : 0.0);
                                if (bestNode < 0 || add * factor < bestScore)
                                    bestNode = v, bestPos = q, bestScore = add * factor;
                            }
                        }
                        path.insert(path.begin() + bestPos, bestNode);
                        in[bestNode] = 1;
                        for (int v : after_[bestNode])
                            --waiting[v];
                    }
                    return path;
                }

                /** First-improvement Or-opt over all segments of 1-3 nodes and all target gaps. */
                void localSearch(std::vector<int> &path)
                {
                    // Sweeps continue after each applied move (no restart) and repeat until one is idle.
                    index(path);
                    for (bool improved = true; improved;)
                    {
                        improved = false;
                        for (int i = 1; i < n_; ++i)
                            for (int len = 1; len <= 3 && i + len <= n_; ++len)
                                if (moveSegment(path, i, len))
                                {
                                    improved = true;
                                    index(path);
                                }
                    }
                }

                /** Kick: swaps up to two random adjacent blocks, each swap only if feasible. */
                void perturb(std::vector<int> &path, Rng &rng)
                {
                    for (int swaps = 0, tries = 0; swaps < 2 && tries < 50; ++tries)
                    {
                        index(path);
                        const int cap = std::max(1, (n_ - 1) / 4);
                        const int lx = 1 + rng.below(cap), ly = 1 + rng.below(cap);
                        if (1 + lx + ly > n_)
                            continue;
                        const int i = 1 + rng.below(n_ - lx - ly);  // X = [i, i+lx), Y = [i+lx, i+lx+ly)
                        bool ok = true;
                        for (int k = i; k < i + lx && ok; ++k)
                            for (int w : after_[path[k]])
                                ok = ok && !(pos_[w] >= i + lx && pos_[w] < i + lx + ly);
                        if (!ok)
                            continue;
                        std::rotate(path.begin() + i, path.begin() + i + lx, path.begin() + i + lx + ly);
                        ++swaps;
                    }
                }

                double cost(const std::vector<int> &path) const { return sequenceCost(c_, path, false); }

            private:
                void index(const std::vector<int> &path)
                {
                    for (int k = 0; k < (int)path.size(); ++k)
                        pos_[path[k]] = k;
                }

                double arc(int u, int v) const
                {
                    return v < 0 ? 0.0 : c_(u, v);  // -1 stands for "end of path"
                }

                /** Tries moving path[i, i+len) after every other position; applies the first
                    improving feasible move. */
                bool moveSegment(std::vector<int> &path, int i, int len)
                {
                    const int s1 = path[i], sL = path[i + len - 1], p = path[i - 1];
                    const int nx = i + len < n_ ? path[i + len] : -1;
                    const double removed = c_(p, s1) + arc(sL, nx) - (nx < 0 ? 0.0 : c_(p, nx));
                    const double eps = 1e-9 * (std::abs(removed) + 1.0);
                    for (int j = 0; j < n_; ++j)
                    {
                        if (j >= i - 1 && j < i + len)
                            continue;
                        const int x = path[j], y = j + 1 < n_ ? path[j + 1] : -1;
                        const double added = c_(x, s1) + arc(sL, y) - (y < 0 ? 0.0 : c_(x, y));
                        if (added - removed >= -eps || !feasible(path, i, len, j))
                            continue;
                        std::vector<int> seg(path.begin() + i, path.begin() + i + len);
                        path.erase(path.begin() + i, path.begin() + i + len);
                        const int at = j < i ? j + 1 : j + 1 - len;
                        path.insert(path.begin() + at, seg.begin(), seg.end());
                        return true;
                    }
                    return false;
                }

                /** Moving the segment forward past block (i+len-1, j] is blocked by a successor
                    of a segment node in that block; moving backward past [j+1, i) by a predecessor. */
                bool feasible(const std::vector<int> &path, int i, int len, int j) const
                {
                    const bool forward = j > i;
                    const int lo = forward ? i + len : j + 1, hi = forward ? j : i - 1;
                    for (int k = i; k < i + len; ++k)
                        for (int w : forward ? after_[path[k]] : before_[path[k]])
                            if (pos_[w] >= lo && pos_[w] <= hi)
                                return false;
                    return true;
                }

                const CostMatrix &c_;
                int n_, start_;
                const std::vector<std::vector<int>> &before_, &after_;
                std::vector<int> pos_;
            };
        }  // namespace

        Tour heuristicSequentialOrdering(const CostMatrix &costs, int start,
                                         const std::vector<std::vector<int>> &before,
                                         const std::vector<std::vector<int>> &after, const SolverOptions &options)
        {
            using Clock = std::chrono::steady_clock;
            const auto started = Clock::now();
            auto outOfTime = [&]
            {
                return options.timeLimit > 0.0 &&
                       std::chrono::duration<double>(Clock::now() - started).count() > options.timeLimit;
            };
            const int n = costs.size();
            SopSearch search(costs, start, before, after);
            Rng rng(options.seed);
            Tour best{{}, 0.0, false};
            for (int r = 0; r < std::max(1, options.restarts); ++r)
            {
                std::vector<int> current = search.insertion(rng, r == 0 ? 0.0 : 0.5);
                search.localSearch(current);
                double currentCost = search.cost(current);
                for (int k = 0, kicks = std::max(40, n); k < kicks && n >= 4 && !outOfTime(); ++k)
                {
                    std::vector<int> candidate = current;
                    search.perturb(candidate, rng);
                    search.localSearch(candidate);
                    const double cost = search.cost(candidate);
                    if (cost < currentCost - 1e-12 * std::abs(currentCost))
                        current.swap(candidate), currentCost = cost;
                }
                if (best.order.empty() || currentCost < best.cost)
                    best = Tour{current, currentCost, false};
                if (outOfTime())
                    break;
            }
            return best;
        }

        Tour solveSequentialOrdering(const CostMatrix &costs, int start,
                                     const std::vector<std::pair<int, int>> &precedence, const SolverOptions &options)
        {
            const int n = costs.size();
            if (n == 0)
                return Tour{{}, 0.0, true};
            auto fail = [](const std::string &what) { throw InputError("<api>", "precedence", what); };
            if (start < 0 || start >= n)
                throw InputError("<api>", "start", "expected a node in 0.." + std::to_string(n - 1));
            std::vector<std::vector<int>> before(n), after(n);
            for (const auto &pr : precedence)
            {
                const int a = pr.first, b = pr.second;
                const std::string text = "(" + std::to_string(a) + ", " + std::to_string(b) + ")";
                if (a < 0 || a >= n || b < 0 || b >= n || a == b)
                    fail("pair " + text + " must name two different nodes in 0.." + std::to_string(n - 1));
                if (b == start)
                    fail("pair " + text + " puts a node before the start " + std::to_string(start));
                before[b].push_back(a);
                after[a].push_back(b);
            }
            // Kahn's algorithm: a cycle leaves nodes that never become free.
            std::vector<int> indegree(n), ready;
            for (int v = 0; v < n; ++v)
                if ((indegree[v] = (int)before[v].size()) == 0)
                    ready.push_back(v);
            int freed = 0;
            while (!ready.empty())
            {
                const int v = ready.back();
                ready.pop_back();
                ++freed;
                for (int w : after[v])
                    if (--indegree[w] == 0)
                        ready.push_back(w);
            }
            if (freed < n)
                fail("constraints contain a cycle");
            if (n <= std::min(options.sopExactLimit, kMaxExactNodes))
            {
                std::vector<std::uint32_t> masks(n, 0);
                for (int v = 0; v < n; ++v)
                    for (int u : before[v])
                        masks[v] |= 1u << u;
                return exactSequentialOrdering(costs, start, masks);
            }
            return heuristicSequentialOrdering(costs, start, before, after, options);
        }

        bool honoursPrecedence(const std::vector<int> &order, int n, int start,
                               const std::vector<std::pair<int, int>> &precedence)
        {
            if ((int)order.size() != n || (n > 0 && order[0] != start))
                return false;
            std::vector<int> pos(n, -1);
            for (int k = 0; k < n; ++k)
            {
                if (order[k] < 0 || order[k] >= n || pos[order[k]] >= 0)
                    return false;
                pos[order[k]] = k;
            }
            for (const auto &pr : precedence)
                if (pos[pr.first] > pos[pr.second])
                    return false;
            return true;
        }
    }  // namespace tsp
}  // namespace ompl_scope
