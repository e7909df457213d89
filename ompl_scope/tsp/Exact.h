/* ompl_scope: exact subset dynamic programmes (Held-Karp) for small instances. */
#pragma once

#include <cstdint>
#include <vector>

#include "ompl_scope/tsp/Solver.h"

namespace ompl_scope
{
    namespace tsp
    {
        /** \brief Largest n the exact solvers accept: the DP table has 2^(n-1) (n-1) entries. */
        constexpr int kMaxExactNodes = 20;

        /** \brief Optimal closed tour starting at start, by Held-Karp in O(n^2 2^n) time.
            Asymmetric costs are fine. Requires costs.size() <= kMaxExactNodes. */
        Tour heldKarpTour(const CostMatrix &costs, int start);

        /** \brief Optimal open path from start in which node v appears only after every node in
            predecessors[v] (bit masks over node ids, start's bit ignored). Same DP as Held-Karp,
            restricted to subsets closed under precedence. Returns an empty order if infeasible. */
        Tour exactSequentialOrdering(const CostMatrix &costs, int start,
                                     const std::vector<std::uint32_t> &predecessors);
    }  // namespace tsp
}  // namespace ompl_scope
