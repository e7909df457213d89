#include "ompl_scope/planners/fuel/FuelFrontierInfo.h"

#include "ompl_scope/trajectory/Trajectory.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace ompl_scope
{
    FuelPathCost::FuelPathCost(const MapValidityChecker &checker, const FuelCostParams &params)
      : checker_(checker)
      , params_(params)
      , search_([&checker](const Eigen::Vector3d &p) { return checker.isFreeInGrid(p); },
                [&checker](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
                { return checker.segmentFreeInGrid(a, b); })
    {
        search_.params().step = params.astar_step;
        search_.params().max_expansions = params.astar_expansions;
        search_.params().heuristic_weight = params.astar_weight;
        // FUEL's cost A* tests the nodes only (its 0.4 m lattice); the trajectory stage re-checks
        // any path hint it is given, so this only affects cost estimates.
        search_.params().check_edges = false;
        // Bounded by expansions so that deterministic runs repeat; the wall budget is a guard only.
        search_.params().time_budget = checker.searchWallBudget(1.0);
        search_.params().bounds = checker.gridBounds();
    }

    double FuelPathCost::length(const Eigen::Vector3d &a, const Eigen::Vector3d &b, Waypoints *path)
    {
        if (checker_.segmentFreeInGrid(a, b))
        {
            if (path)
                *path = {a, b};
            return (b - a).norm();
        }
        ++searches_;
        // From the centre of the start's cell, so that the lattice nodes are cell centres (O(1) tests).
        const auto s = checker_.searchStart(a);
        if (!s)
            return params_.unreachable;
        auto found = search_.search(*s, b);
        if (!found)
            return params_.unreachable;
        if ((found->front() - a).norm() > 1e-9)
            found->insert(found->begin(), a);
        const double L = pathLength(*found);
        if (path)
            *path = std::move(*found);
        return L;
    }

    std::vector<double> FuelPathCost::lengths(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> &pairs,
                                              WorkerPool *workers)
    {
        std::vector<double> out(pairs.size());
        const std::size_t before = searches_;
        const auto parts = forEachInterleaved(workers, pairs.size(), *this,
                                              [&](FuelPathCost &c, std::size_t q)
                                              { out[q] = c.length(pairs[q].first, pairs[q].second); });
        for (const FuelPathCost &p : parts)
            searches_ += p.searches_ - before;
        return out;
    }

    double FuelPathCost::cost(double L, const Eigen::Vector3d &p0, const Eigen::Vector3d &v0, double yaw0,
                              const Eigen::Vector3d &p1, double yaw1, const FuelCostParams &params)
    {
        double t = L / params.v_max;
        const Eigen::Vector3d d = p1 - p0;
        if (v0.norm() > 1e-3 && d.norm() > 1e-6)
            t += params.w_dir * std::acos(std::clamp(v0.normalized().dot(d.normalized()), -1.0, 1.0));
        const double tYaw = std::abs(wrapYaw(yaw1 - yaw0)) / params.yaw_rate;
        return std::max(t, tYaw);
    }

    FuelFrontierInfo::SyncStats FuelFrontierInfo::syncEntries(const FrontierManager &frontier,
                                                              const Blacklist &blacklist)
    {
        SyncStats st;
        std::unordered_map<int, std::size_t> old = std::move(slot_);
        std::vector<Entry> prev = std::move(entries_);
        entries_.clear();
        slot_.clear();
        std::unordered_set<int> kept;
        for (const auto &c : frontier.clusters())
        {
            if (c.viewpoints.empty())
                continue;  // dormant: never targeted
            auto it = old.find(c.id);
            // An entry stays while its cluster is unchanged and its top viewpoint is usable.
            if (it != old.end() && !blacklist.contains(prev[it->second].views.front().position))
            {
                // Its pair costs (top viewpoint to top viewpoint) stand; the other viewpoints a
                // failed goal has blacklisted since are dropped, so that no refinement picks them.
                Entry &e = prev[it->second];
                e.views.erase(std::remove_if(e.views.begin() + 1, e.views.end(),
                                             [&](const Viewpoint &v) { return blacklist.contains(v.position); }),
                              e.views.end());
                kept.insert(c.id);
                slot_[c.id] = entries_.size();
                entries_.push_back(std::move(e));
                continue;
            }
            Entry e;
            e.id = c.id;
            e.mean = c.mean;
            e.box = c.box;
            e.cells = c.cells;
            for (const auto &v : c.viewpoints)
                if (!blacklist.contains(v.position))
                    e.views.push_back(v);
            if (e.views.empty())
                continue;
            slot_[c.id] = entries_.size();
            entries_.push_back(std::move(e));
            ++st.added;
        }
        // Erase the rows and columns of the entries that went away (and of re-made ones).
        std::vector<int> gone;
        for (const auto &kv : old)
            if (!kept.count(kv.first))
                gone.push_back(kv.first);
        st.removed = gone.size();
        if (!gone.empty())
            for (auto it = pair_.begin(); it != pair_.end();)
            {
                const int a = (int)(it->first >> 32), b = (int)(std::uint32_t)it->first;
                if (!kept.count(a) || !kept.count(b))
                    it = pair_.erase(it);
                else
                    ++it;
            }
        return st;
    }

    std::size_t FuelFrontierInfo::updateCosts(FuelPathCost &cost, WorkerPool *workers)
    {
        // The missing pairs (old-new and new-new), top viewpoint to top viewpoint.
        std::vector<std::pair<std::size_t, std::size_t>> todo;
        std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> ends;
        for (std::size_t i = 0; i < entries_.size(); ++i)
            for (std::size_t j = i + 1; j < entries_.size(); ++j)
                if (!pair_.count(key(entries_[i].id, entries_[j].id)))
                {
                    todo.emplace_back(i, j);
                    ends.emplace_back(entries_[i].views.front().position, entries_[j].views.front().position);
                }
        const std::vector<double> L = cost.lengths(ends, workers);
        const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
        for (std::size_t q = 0; q < todo.size(); ++q)
        {
            const Viewpoint &a = entries_[todo[q].first].views.front(), &b = entries_[todo[q].second].views.front();
            pair_[key(entries_[todo[q].first].id, entries_[todo[q].second].id)] =
                FuelPathCost::cost(L[q], a.position, zero, a.yaw, b.position, b.yaw, cost.params());
        }
        return todo.size();
    }

    double FuelFrontierInfo::cost(std::size_t i, std::size_t j) const
    {
        if (i == j)
            return 0.0;
        auto it = pair_.find(key(entries_[i].id, entries_[j].id));
        return it == pair_.end() ? 1e6 : it->second;
    }

    bool FuelFrontierInfo::anyCovered(const FrontierManager &frontier, const CellBox &box, double fraction) const
    {
        if (box.empty())
            return false;
        for (const auto &e : entries_)
        {
            if ((e.box.max.array() < box.min.array()).any() || (e.box.min.array() > box.max.array()).any())
                continue;
            const std::size_t thresh = std::max<std::size_t>(1, (std::size_t)(fraction * e.cells.size()));
            std::size_t lost = 0;
            for (std::size_t c : e.cells)
                if (!frontier.isFrontier(c) && ++lost >= thresh)
                    return true;
        }
        return false;
    }
}  // namespace ompl_scope
