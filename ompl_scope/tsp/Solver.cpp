#include "ompl_scope/tsp/Solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "ompl_scope/tsp/Construction.h"
#include "ompl_scope/tsp/Exact.h"
#include "ompl_scope/tsp/TourOptimizer.h"
#include "ompl_scope/util/Error.h"

namespace ompl_scope
{
    namespace tsp
    {
        namespace
        {
            /** Kicks per restart: enough for small n to reach the optimum almost always, while
                n = 200 stays within a few milliseconds. */
            int kicksFor(int n)
            {
                return std::max(30, 2 * n / 5);
            }

            /** Rotates a closed tour so that it begins at first. */
            void rotateTo(std::vector<int> &order, int first)
            {
                std::rotate(order.begin(), std::find(order.begin(), order.end(), first), order.end());
            }

            /** Iterated local search: several starts (nearest neighbour, greedy arcs, nearest
                neighbour from random nodes), each followed by double-bridge kicks that are kept
                only when the re-optimized tour is strictly cheaper. */
            Tour iteratedLocalSearch(const CostMatrix &c, const SolverOptions &options)
            {
                using Clock = std::chrono::steady_clock;
                const auto started = Clock::now();
                auto outOfTime = [&]
                {
                    return options.timeLimit > 0.0 &&
                           std::chrono::duration<double>(Clock::now() - started).count() > options.timeLimit;
                };
                const int n = c.size();
                TourOptimizer optimizer(c, 10);
                Rng rng(options.seed);
                Tour best{{}, 0.0, false};
                std::vector<int> current, candidate, touched;
                const int restarts = std::max(1, options.restarts);
                for (int r = 0; r < restarts; ++r)
                {
                    if (r == 0)
                        current = nearestNeighbourTour(c, 0);
                    else if (r == 1)
                        current = greedyTour(c, optimizer.outNeighbours());
                    else
                        current = nearestNeighbourTour(c, rng.below(n));
                    double currentCost = optimizer.optimize(current);
                    for (int k = 0, kicks = kicksFor(n); k < kicks && !outOfTime(); ++k)
                    {
                        candidate = current;
                        touched.clear();
                        doubleBridge(candidate, rng, 30, touched);
                        const double cost = optimizer.optimize(candidate, touched);
                        if (cost < currentCost - 1e-12 * std::abs(currentCost))
                        {
                            current.swap(candidate);
                            currentCost = cost;
                        }
                    }
                    if (best.order.empty() || currentCost < best.cost)
                        best = Tour{current, currentCost, false};
                    if (outOfTime())
                        break;
                }
                rotateTo(best.order, 0);
                best.cost = sequenceCost(c, best.order, true);
                return best;
            }

            void checkStart(const CostMatrix &costs, int start)
            {
                if (start < 0 || start >= std::max(costs.size(), 1))
                    throw InputError(
                        "<api>", "start",
                        "expected a node in 0.." + std::to_string(costs.size() - 1) + ", got " + std::to_string(start));
            }
        }  // namespace

        Tour solveTour(const CostMatrix &costs, const SolverOptions &options)
        {
            const int n = costs.size();
            // Below 4 nodes there is no room for a kick, and the DP is trivial anyway.
            if (n <= 3 || n <= std::min(options.exactLimit, kMaxExactNodes))
                return heldKarpTour(costs, 0);
            return iteratedLocalSearch(costs, options);
        }

        Tour solveOpenPath(const CostMatrix &costs, int start, const SolverOptions &options)
        {
            const int n = costs.size();
            if (n == 0)
                return Tour{{}, 0.0, true};
            checkStart(costs, start);
            // A free return to start turns "end anywhere" into a closed tour of the same cost.
            CostMatrix encoded = costs;
            for (int i = 0; i < n; ++i)
                encoded(i, start) = 0.0;
            Tour tour = solveTour(encoded, options);
            rotateTo(tour.order, start);
            tour.cost = sequenceCost(costs, tour.order, false);
            return tour;
        }
    }  // namespace tsp
}  // namespace ompl_scope
