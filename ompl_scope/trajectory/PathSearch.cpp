/* ompl_scope: lattice A*. */
#include "ompl_scope/trajectory/PathSearch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory_resource>
#include <queue>
#include <unordered_map>

namespace ompl_scope
{
    namespace
    {
        // 21 bits per axis, offset so that negative lattice coordinates pack too.
        constexpr std::int64_t kOff = 1 << 20;
        std::int64_t key(const Eigen::Vector3i &c)
        {
            return ((std::int64_t)(c.x() + kOff) << 42) | ((std::int64_t)(c.y() + kOff) << 21) |
                   (std::int64_t)(c.z() + kOff);
        }
        constexpr double kUnreached = std::numeric_limits<double>::infinity();
        struct Node
        {
            Eigen::Vector3i c;
            double g;
            std::int64_t parent;
            bool closed;
        };
        struct Open
        {
            double f, g;
            std::int64_t k;
            bool operator>(const Open &o) const
            {
                // Ties broken by larger g (deeper first) then key, for determinism and speed.
                if (f != o.f)
                    return f > o.f;
                if (g != o.g)
                    return g < o.g;
                return k > o.k;
            }
        };
    }  // namespace

    double pathLength(const Waypoints &path)
    {
        double L = 0.0;
        for (std::size_t i = 1; i < path.size(); ++i)
            L += (path[i] - path[i - 1]).norm();
        return L;
    }

    std::optional<Waypoints> PathSearch::search(const Eigen::Vector3d &start, const Eigen::Vector3d &goal)
    {
        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        stats_ = {};
        auto finish = [&](std::optional<Waypoints> r)
        {
            stats_.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            return r;
        };
        if (segmentValid_(start, goal))
            return finish(Waypoints{start, goal});

        const double h = params_.step, w = params_.heuristic_weight;
        auto pos = [&](const Eigen::Vector3i &c) -> Eigen::Vector3d { return start + h * c.cast<double>(); };
        // The 26 lattice steps and their lengths (each the same product as computed per edge).
        std::vector<Eigen::Vector3i> nbrs;
        std::vector<double> stepLen;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz)
                    if (dx || dy || dz)
                    {
                        nbrs.emplace_back(dx, dy, dz);
                        stepLen.push_back(h * nbrs.back().cast<double>().norm());
                    }

        // The search's nodes and queue live in one arena released at its end: a node allocation is a
        // pointer bump instead of a malloc (a bounded search makes tens of thousands).
        std::pmr::monotonic_buffer_resource arena(1 << 16);
        std::pmr::unordered_map<std::int64_t, Node> nodes(&arena);
        nodes.reserve(4096);
        std::priority_queue<Open, std::pmr::vector<Open>, std::greater<Open>> open{std::greater<Open>(),
                                                                                   std::pmr::vector<Open>(&arena)};
        const Eigen::Vector3i c0 = Eigen::Vector3i::Zero();
        nodes[key(c0)] = {c0, 0.0, -1, false};
        open.push({w * (goal - start).norm(), 0.0, key(c0)});

        while (!open.empty())
        {
            const Open top = open.top();
            open.pop();
            Node &n = nodes[top.k];
            if (n.closed || top.g > n.g)
                continue;  // stale queue entry
            n.closed = true;
            if (++stats_.expansions > params_.max_expansions ||
                ((stats_.expansions & 63) == 0 &&
                 std::chrono::duration<double>(Clock::now() - t0).count() > params_.time_budget))
            {
                stats_.budget_exhausted = true;
                return finish(std::nullopt);
            }
            const Eigen::Vector3d p = pos(n.c);
            if (top.k != key(c0) && (p - goal).norm() <= 1.5 * h && segmentValid_(p, goal))
            {
                Waypoints path{goal};
                for (std::int64_t k = top.k; k != -1; k = nodes[k].parent)
                    path.push_back(k == key(c0) ? start : pos(nodes[k].c));
                std::reverse(path.begin(), path.end());
                return finish(path);
            }
            const Eigen::Vector3i nc = n.c;
            const double ng = n.g;
            for (std::size_t j = 0; j < nbrs.size(); ++j)
            {
                const Eigen::Vector3i c = nc + nbrs[j];
                const std::int64_t k = key(c);
                const double g = ng + stepLen[j];
                auto it = nodes.find(k);
                if (it != nodes.end() && (it->second.closed || it->second.g <= g))
                    continue;
                const Eigen::Vector3d q = pos(c);
                if (params_.bounds && !params_.bounds->contains(q))
                    continue;
                if (it == nodes.end())
                {
                    // First sight: its node test, once; a valid node waits unreached (g = inf)
                    // until an edge to it passes.
                    const bool valid = pointValid_(q);
                    it = nodes.emplace(k, Node{c, valid ? kUnreached : -1.0, -1, !valid}).first;
                    if (!valid)
                        continue;  // invalid: closed forever
                }
                if (params_.check_edges ? !segmentValid_(p, q) : !pointValid_(0.5 * (p + q)))
                    continue;
                it->second = {c, g, top.k, false};
                open.push({g + w * (goal - q).norm(), g, k});
            }
        }
        return finish(std::nullopt);
    }
}  // namespace ompl_scope
