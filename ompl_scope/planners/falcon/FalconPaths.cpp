#include "ompl_scope/planners/falcon/FalconPaths.h"

#include <cmath>

namespace ompl_scope
{
    namespace
    {
        PathSearchParams params(double step, std::size_t expansions, const Box3 &grid)
        {
            PathSearchParams p;
            p.step = step;
            p.max_expansions = expansions;
            p.time_budget = 1e6;  // counts only: deterministic
            p.bounds = grid;      // every test below fails outside the grid
            return p;
        }
    }  // namespace

    FalconPaths::FalconPaths(const MapValidityChecker &checker, const ExplorationMap &map,
                             const FalconCostLimits &limits, const FalconPathBudgets &budgets)
      : checker_(checker)
      , map_(map)
      , limits_(limits)
      , free_([&checker](const Eigen::Vector3d &p) { return checker.isFreeInGrid(p); },
              [&checker](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
              { return checker.segmentFreeInGrid(a, b); },
              params(3 * checker.resolution(), budgets.free, checker.gridBounds()))
      , coarse_([&checker](const Eigen::Vector3d &p) { return checker.isFreeInGrid(p); },
                [&checker](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
                { return checker.segmentFreeInGrid(a, b); },
                params(10 * checker.resolution(), budgets.coarse, checker.gridBounds()))
      , mixed_([&map](const Eigen::Vector3d &p) { return map.stateAt(p) != Voxel::Occupied; },
               [&map](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
               {
                   const double h = 0.5 * map.geometry().res;
                   const int n = std::max(1, (int)std::ceil((b - a).norm() / h));
                   for (int k = 0; k <= n; ++k)
                       if (map.stateAt(a + (b - a) * ((double)k / n)) == Voxel::Occupied)
                           return false;
                   return true;
               },
               params(3 * checker.resolution(), budgets.mixed, checker.gridBounds()))
    {
    }

    std::optional<Waypoints> FalconPaths::run(PathSearch &s, const Eigen::Vector3d &a, const Eigen::Vector3d &c,
                                              const Eigen::Vector3d &b)
    {
        ++searches_;
        auto found = s.search(c, b);
        if (!found)
            return std::nullopt;
        if ((c - a).norm() > 1e-9)
            found->insert(found->begin(), a);
        return found;
    }

    std::optional<Waypoints> FalconPaths::free(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        if (checker_.segmentFreeInGrid(a, b))
            return Waypoints{a, b};
        const auto c = checker_.searchStart(a);
        if (!c)
            return std::nullopt;
        return run(free_, a, *c, b);
    }

    std::optional<Waypoints> FalconPaths::coarse(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        if (checker_.segmentFreeInGrid(a, b))
            return Waypoints{a, b};
        const auto c = checker_.searchStart(a);
        if (!c)
            return std::nullopt;
        return run(coarse_, a, *c, b);
    }

    std::optional<Waypoints> FalconPaths::mixed(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        // Lattice anchored at the centre of a's cell, so that nodes are cell centres (O(1) tests).
        return run(mixed_, a, checker_.snapToCell(a), b);
    }

    double FalconPaths::cost(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &v0, double yaw0,
                             double yaw1, double unknownPenalty, Waypoints *path)
    {
        if (auto p = free(a, b))
        {
            const double t = time(*p, v0, yaw0, yaw1);
            if (path)
                *path = std::move(*p);
            return t;
        }
        if (auto p = mixed(a, b))
            return unknownPenalty * time(*p, v0, yaw0, yaw1);
        return 1000.0 + (b - a).norm();
    }
}  // namespace ompl_scope
