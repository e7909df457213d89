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
            std::int32_t parent;  // index into the node list, -1 at the start
        };
        struct Open
        {
            double f, g;
            std::int64_t k;
            std::int32_t node;  // index into the node list (not part of the order)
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

        /* A lattice point's search state: its node (-1 before first sight) and the cost an edge
           must beat to reach it (its g while open, -inf once closed, invalid or outside the
           bounds), so that the common case of a neighbour already settled reads this slot alone. */
        constexpr double kSettled = -std::numeric_limits<double>::infinity();
        struct Slot
        {
            std::uint32_t stamp;  // the dense index's search that wrote it
            std::int32_t node;
            double gate;
        };

        /* Slots over a bounded lattice: one per lattice point of the bounds, stamped with the search
           that wrote it, so a search neither clears nor hashes. They are per thread (the cost
           searches of several planners run on the worker pool) and kept between searches. */
        struct DenseSlots
        {
            std::vector<Slot> slots;
            std::uint32_t stamp{0};
        };
        thread_local DenseSlots tDense;
        // Larger lattices (fine steps over large maps) use the hash map: 2 M slots are 32 MB.
        constexpr std::size_t kDenseMax = std::size_t(1) << 21;

        class DenseIndex
        {
        public:
            DenseIndex(const Eigen::Vector3i &lo, const Eigen::Vector3i &dims) : lo_(lo), dims_(dims)
            {
                const std::size_t n = (std::size_t)dims.x() * dims.y() * dims.z();
                if (tDense.slots.size() < n)
                    tDense.slots.resize(n, Slot{0, -1, kUnreached});
                if (++tDense.stamp == 0)
                {
                    std::fill(tDense.slots.begin(), tDense.slots.end(), Slot{0, -1, kUnreached});
                    tDense.stamp = 1;
                }
                stamp_ = tDense.stamp;
                slots_ = tDense.slots.data();  // one thread-local lookup per search, not per node
            }
            /** The slot of lattice point c, or nullptr outside the lattice box. */
            Slot *at(const Eigen::Vector3i &c)
            {
                const Eigen::Vector3i d = c - lo_;
                if ((d.array() < 0).any() || (d.array() >= dims_.array()).any())
                    return nullptr;
                Slot &s = slots_[((std::size_t)d.z() * dims_.y() + d.y()) * dims_.x() + d.x()];
                if (s.stamp != stamp_)
                    s = {stamp_, -1, kUnreached};
                return &s;
            }

        private:
            Eigen::Vector3i lo_, dims_;
            std::uint32_t stamp_;
            Slot *slots_;
        };

        class HashIndex
        {
        public:
            explicit HashIndex(std::pmr::memory_resource *mr) : map_(mr) { map_.reserve(4096); }
            Slot *at(const Eigen::Vector3i &c)
            {
                return &map_.try_emplace(key(c), Slot{0, -1, kUnreached}).first->second;
            }

        private:
            std::pmr::unordered_map<std::int64_t, Slot> map_;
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
        // The search's nodes and queue live in one arena released at its end: a node allocation is a
        // pointer bump instead of a malloc (a bounded search makes tens of thousands).
        std::pmr::monotonic_buffer_resource arena(1 << 16);
        if (params_.bounds)
        {
            // The lattice points within the bounds, one step of margin on each side so that
            // rounding in start + step * c never puts a point that passes the bounds test outside.
            const double h = params_.step;
            const Eigen::Vector3d lo = ((params_.bounds->min - start) / h).array().floor() - 1.0;
            const Eigen::Vector3d hi = ((params_.bounds->max - start) / h).array().floor() + 1.0;
            const Eigen::Vector3d n = (hi - lo).array() + 1.0;
            if ((n.array() > 0).all() && n.prod() <= (double)kDenseMax)
            {
                DenseIndex index(lo.cast<int>(), n.cast<int>());
                return finish(run(start, goal, index, arena, t0));
            }
        }
        HashIndex index(&arena);
        return finish(run(start, goal, index, arena, t0));
    }

    template <class Index>
    std::optional<Waypoints> PathSearch::run(const Eigen::Vector3d &start, const Eigen::Vector3d &goal, Index &index,
                                             std::pmr::memory_resource &arena, std::chrono::steady_clock::time_point t0)
    {
        using Clock = std::chrono::steady_clock;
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

        std::pmr::vector<Node> nodes(&arena);
        nodes.reserve(1024);
        std::priority_queue<Open, std::pmr::vector<Open>, std::greater<Open>> open{std::greater<Open>(),
                                                                                   std::pmr::vector<Open>(&arena)};
        const Eigen::Vector3i c0 = Eigen::Vector3i::Zero();
        *index.at(c0) = {0, 0, 0.0};
        nodes.push_back({c0, 0.0, -1});
        open.push({w * (goal - start).norm(), 0.0, key(c0), 0});

        while (!open.empty())
        {
            const Open top = open.top();
            open.pop();
            Node &n = nodes[(std::size_t)top.node];
            // A node is pushed only at a g below its slot's gate, and closing it settles the gate,
            // so every entry but the one of its least g is stale: the slot alone says closed.
            if (top.g > n.g)
                continue;
            index.at(n.c)->gate = kSettled;
            if (++stats_.expansions > params_.max_expansions ||
                ((stats_.expansions & 63) == 0 &&
                 std::chrono::duration<double>(Clock::now() - t0).count() > params_.time_budget))
            {
                stats_.budget_exhausted = true;
                return std::nullopt;
            }
            const Eigen::Vector3d p = pos(n.c);
            if (top.node != 0 && (p - goal).norm() <= 1.5 * h && segmentValid_(p, goal))
            {
                Waypoints path{goal};
                for (std::int32_t i = top.node; i != -1; i = nodes[(std::size_t)i].parent)
                    path.push_back(i == 0 ? start : pos(nodes[(std::size_t)i].c));
                std::reverse(path.begin(), path.end());
                return path;
            }
            const Eigen::Vector3i nc = n.c;
            const double ng = n.g;
            for (std::size_t j = 0; j < nbrs.size(); ++j)
            {
                const Eigen::Vector3i c = nc + nbrs[j];
                const double g = ng + stepLen[j];
                Slot *slot = index.at(c);
                if (slot == nullptr)
                    continue;  // off the dense lattice: outside the bounds
                if (slot->gate <= g)
                    continue;  // closed, invalid, or reached at no more cost
                const Eigen::Vector3d q = pos(c);
                if (params_.bounds && !params_.bounds->contains(q))
                {
                    slot->gate = kSettled;  // outside the bounds: closed forever, one read next time
                    continue;
                }
                if (slot->node < 0)
                {
                    // First sight: its node test, once; a valid node waits unreached (g = inf)
                    // until an edge to it passes.
                    const bool valid = pointValid_(q);
                    slot->node = (std::int32_t)nodes.size();
                    nodes.push_back({c, valid ? kUnreached : -1.0, -1});
                    if (!valid)
                    {
                        slot->gate = kSettled;
                        continue;  // invalid: closed forever
                    }
                }
                if (params_.check_edges ? !segmentValid_(p, q) : !pointValid_(0.5 * (p + q)))
                    continue;
                nodes[(std::size_t)slot->node] = {c, g, top.node};
                slot->gate = g;
                open.push({g + w * (goal - q).norm(), g, key(c), slot->node});
            }
        }
        return std::nullopt;
    }
}  // namespace ompl_scope
