/* ompl_scope: TSP stage entry points (closed tour, open path, sequential ordering). */
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "ompl_scope/tsp/CostMatrix.h"

namespace ompl_scope
{
    namespace tsp
    {
        /** \brief Result of a solve. */
        struct Tour
        {
            /** \brief Each node exactly once, beginning with node 0 (closed tour) or the start. */
            std::vector<int> order;
            /** \brief Closed tour: includes the return edge. Open path: excludes any return. */
            double cost{0.0};
            /** \brief True when an exact method produced the tour (proven optimal). */
            bool optimal{false};
        };

        /** \brief Knobs shared by all solvers. */
        struct SolverOptions
        {
            /** \brief Held-Karp is used for n <= exactLimit (capped at 20: O(n 2^n) memory). */
            int exactLimit{13};
            /** \brief Sequential ordering is solved exactly for n <= sopExactLimit (capped at 20);
                precedences prune the subset DP, so it affords a larger limit than Held-Karp. */
            int sopExactLimit{16};
            /** \brief Independent heuristic starts; each is improved by iterated local search. */
            int restarts{4};
            /** \brief Seed of the heuristic's random kicks; equal seeds give equal tours. */
            std::uint32_t seed{1};
            /** \brief Wall-clock limit in seconds for the heuristic (0: none). Tours found under a
                limit depend on timing and are therefore not reproducible. */
            double timeLimit{0.0};
        };

        /** \brief Closed tour through all nodes (ATSP if costs are asymmetric), starting at node 0. */
        Tour solveTour(const CostMatrix &costs, const SolverOptions &options = SolverOptions());

        /** \brief Path that starts at start, visits every node once and ends anywhere. Solved as a
            closed tour on costs whose column start is zeroed (the return edge is free). */
        Tour solveOpenPath(const CostMatrix &costs, int start, const SolverOptions &options = SolverOptions());

        /** \brief Open path from start honouring precedence pairs (a, b): a is visited before b.
            Exact subset DP for n <= options.sopExactLimit, heuristic beyond. Throws InputError
            (file "<api>") on out-of-range nodes, a node before start, or cyclic precedences. */
        Tour solveSequentialOrdering(const CostMatrix &costs, int start,
                                     const std::vector<std::pair<int, int>> &precedence,
                                     const SolverOptions &options = SolverOptions());
    }  // namespace tsp
}  // namespace ompl_scope
