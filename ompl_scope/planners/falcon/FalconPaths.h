/* ompl_scope: the path searches FALCON's costs are evaluated on. */
#pragma once

#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/planners/falcon/FalconCost.h"
#include "ompl_scope/trajectory/PathSearch.h"
#include "ompl_scope/util/WorkerPool.h"

#include <optional>
#include <vector>

namespace ompl_scope
{
    /** \brief Expansion bounds of the three searches (FALCON bounds them by wall time: 1 ms, 0.1 ms;
        here by counts so that deterministic runs repeat). */
    struct FalconPathBudgets
    {
        /** \brief Known-free A* on the 0.3 m lattice (pose and viewpoint paths). */
        std::size_t free{2000};
        /** \brief Known-free A* on the 1 m lattice (zone-to-zone costs of the coverage path). */
        std::size_t coarse{60};
        /** \brief A* through free or unknown space on the 0.3 m lattice (the x2 fallback). */
        std::size_t mixed{2000};
    };

    /** \brief Known-free and free-or-unknown paths, and FALCON's path time on them. */
    class FalconPaths
    {
    public:
        /** \brief Searches on checker's map with the vehicle's clearance. */
        FalconPaths(const MapValidityChecker &checker, const ExplorationMap &map, const FalconCostLimits &limits,
                    const FalconPathBudgets &budgets);
        /** \brief Straight segment when known-free, else the 0.3 m known-free A*. */
        std::optional<Waypoints> free(const Eigen::Vector3d &a, const Eigen::Vector3d &b);
        /** \brief Straight segment when known-free, else the 1 m known-free A* (tiny budget). */
        std::optional<Waypoints> coarse(const Eigen::Vector3d &a, const Eigen::Vector3d &b);
        /** \brief A path through cells that are not occupied (unknown allowed). */
        std::optional<Waypoints> mixed(const Eigen::Vector3d &a, const Eigen::Vector3d &b);
        /** \brief Path time of path (see falconPathTime). */
        double time(const Waypoints &path, const Eigen::Vector3d &v0, double yaw0, double yaw1) const
        {
            return falconPathTime(path, v0, yaw0, yaw1, limits_);
        }
        /** \brief Path time of the free path, else unknown_penalty x that of the mixed path, else
            1000 + the straight distance (FALCON's "unreachable"); crossedUnknown reports the second. */
        double cost(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &v0, double yaw0,
                    double yaw1, double unknownPenalty, Waypoints *path = nullptr);
        /** \brief Cost limits. */
        const FalconCostLimits &limits() const { return limits_; }
        /** \brief A* searches run so far. */
        std::size_t searches() const { return searches_; }
        /** \brief Threads each() may split its queries over (nullptr: one). */
        void setWorkers(WorkerPool *workers) { workers_ = workers; }
        /** \brief out[q] = f(paths, q) for q in [0, n), over the workers' threads when set, each
            thread searching with its own copy of these searches: the values do not depend on the
            thread count. f must only call this class's searches and costs. */
        template <typename F>
        std::vector<double> each(std::size_t n, F &&f)
        {
            std::vector<double> out(n);
            WorkerPool *workers = workers_;
            workers_ = nullptr;  // the copies must not split again
            const std::size_t before = searches_;
            const auto parts =
                forEachInterleaved(workers, n, *this, [&](FalconPaths &p, std::size_t q) { out[q] = f(p, q); });
            for (const FalconPaths &p : parts)
                searches_ += p.searches_ - before;
            workers_ = workers;
            return out;
        }

    private:
        // Search s from the lattice anchor c (a cell centre near a); the path starts at a.
        std::optional<Waypoints> run(PathSearch &s, const Eigen::Vector3d &a, const Eigen::Vector3d &c,
                                     const Eigen::Vector3d &b);

        const MapValidityChecker &checker_;
        const ExplorationMap &map_;
        FalconCostLimits limits_;
        PathSearch free_, coarse_, mixed_;
        std::size_t searches_{0};
        WorkerPool *workers_{nullptr};
    };
}  // namespace ompl_scope
