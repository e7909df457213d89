/* ompl_scope: local search for closed (A)TSP tours with neighbour lists and don't-look bits. */
#pragma once

#include <deque>
#include <initializer_list>
#include <vector>

#include "ompl_scope/tsp/CostMatrix.h"

namespace ompl_scope
{
    namespace tsp
    {
        /** \brief Improves closed tours to a local optimum of three move families, all exact for
            asymmetric costs:
            - Or-3opt: swaps two adjacent segments of any length (the one pure 3-opt move without
              reversal), searched LK-style with positive partial gains;
            - Or-opt: moves a segment of 1-3 nodes elsewhere, in either orientation (the reversed
              orientation pays the exact cost of the reversed arcs);
            - 2-opt: reverses a segment. For symmetric costs this is free of internal change; for
              asymmetric costs the reversed segment is walked to price it, so only segments of at
              most kMaxAsymmetricReversal nodes are considered.
            Candidate arcs come from the k nearest neighbours; a node is re-examined only after an
            edge at it changed (don't-look bits). The tour is an array; a move rewrites only the
            shortest equivalent range (cyclic block swaps can be done on any two of the three blocks). */
        class TourOptimizer
        {
        public:
            /** \brief Longest segment an asymmetric 2-opt move may reverse (pricing is O(length)). */
            static constexpr int kMaxAsymmetricReversal = 50;

            /** \brief Optimizer for costs using k out-/in-neighbours per node. */
            TourOptimizer(const CostMatrix &costs, int neighbours = 10);

            /** \brief Improves order (a permutation of 0..n-1, n >= 4) in place and returns its cost.
                Only nodes in active are queued first (all nodes when active is empty). */
            double optimize(std::vector<int> &order, const std::vector<int> &active = {});

            /** \brief Out-neighbour lists (used for start tours as well). */
            const std::vector<std::vector<int>> &outNeighbours() const { return out_; }

        private:
            /** \brief Tries every move rooted at a; applies the first improving one. */
            bool improveFrom(int a);
            bool or3optFrom(int a);
            bool or3optBackFrom(int f);
            bool orOptFrom(int a);
            bool twoOptFrom(int a);

            /** \brief Cyclic tour X Y Z with X = [x0, len lx], Y = [y0, len ly], Z the rest, becomes
                Y X Z, rewriting the cheapest pair of adjacent blocks. */
            void rotateBlocks(int x0, int lx, int y0, int ly);
            /** \brief Reverses len positions starting at position i (cyclic). */
            void reversePositions(int i, int len);
            /** \brief Cost change when the walk from u to v (len nodes) is traversed backwards. */
            double reversalDelta(int u, int len) const;
            void activate(std::initializer_list<int> nodes);

            int at(int p) const { return order_[p >= n_ ? p - n_ : p]; }
            int succ(int v) const { return order_[pos_[v] + 1 == n_ ? 0 : pos_[v] + 1]; }
            int pred(int v) const { return order_[pos_[v] == 0 ? n_ - 1 : pos_[v] - 1]; }
            /** \brief Number of forward steps from u to v. */
            int offset(int u, int v) const
            {
                const int d = pos_[v] - pos_[u];
                return d < 0 ? d + n_ : d;
            }

            const CostMatrix &c_;
            int n_;
            bool symmetric_;
            double eps_;
            std::vector<std::vector<int>> out_, in_;
            std::vector<int> order_, pos_;
            std::vector<char> queued_;
            std::deque<int> queue_;
        };
    }  // namespace tsp
}  // namespace ompl_scope
