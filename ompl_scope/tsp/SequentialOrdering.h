/* ompl_scope: heuristic for the sequential ordering problem (open path with precedences). */
#pragma once

#include <vector>

#include "ompl_scope/tsp/Solver.h"

namespace ompl_scope
{
    namespace tsp
    {
        /** \brief Heuristic open path from start in which every node in before[v] precedes v (and
            every node in after[v] follows it; the two lists describe the same pairs). Greedy
            cheapest feasible insertion, then precedence-respecting Or-opt (segments of 1-3
            nodes) inside an iterated local search whose kicks swap random adjacent blocks when
            that stays feasible. The constraints must be acyclic and never put a node before start. */
        Tour heuristicSequentialOrdering(const CostMatrix &costs, int start,
                                         const std::vector<std::vector<int>> &before,
                                         const std::vector<std::vector<int>> &after, const SolverOptions &options);

        /** \brief True when order is a permutation of 0..n-1 starting at start that honours every
            precedence pair (a, b): a appears before b. */
        bool honoursPrecedence(const std::vector<int> &order, int n, int start,
                               const std::vector<std::pair<int, int>> &precedence);
    }  // namespace tsp
}  // namespace ompl_scope
