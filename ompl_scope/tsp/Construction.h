/* ompl_scope: start tours and kicks for the iterated local search. */
#pragma once

#include <cstdint>
#include <vector>

#include "ompl_scope/tsp/CostMatrix.h"

namespace ompl_scope
{
    namespace tsp
    {
        /** \brief Small portable PRNG (splitmix64): std distributions differ between standard
            libraries, and tours must be reproducible from the seed alone. */
        class Rng
        {
        public:
            /** \brief Generator whose stream is fixed by seed. */
            explicit Rng(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
            /** \brief Next 64 random bits. */
            std::uint64_t next()
            {
                std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
                z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
                z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
                return z ^ (z >> 31);
            }
            /** \brief Uniform integer in [0, bound) (bound > 0; modulo bias is negligible here). */
            int below(int bound) { return (int)(next() % (std::uint64_t)bound); }
            /** \brief Uniform double in [0, 1). */
            double uniform() { return (double)(next() >> 11) * 0x1.0p-53; }

        private:
            std::uint64_t state_;
        };

        /** \brief For each node, up to k other nodes j sorted by increasing c(i,j) (out-neighbours;
            pass the transpose flag to get in-neighbours sorted by c(j,i)). */
        std::vector<std::vector<int>> neighbourLists(const CostMatrix &costs, int k, bool incoming);

        /** \brief Nearest-neighbour closed tour from first: always move to the cheapest unvisited node. */
        std::vector<int> nearestNeighbourTour(const CostMatrix &costs, int first);

        /** \brief Greedy-arc closed tour: cheapest candidate arcs (from out-neighbour lists) are
            taken when they keep every node at in/out degree <= 1 without closing a subcycle;
            the resulting paths are then chained tail-to-nearest-head. */
        std::vector<int> greedyTour(const CostMatrix &costs, const std::vector<std::vector<int>> &out);

        /** \brief Double-bridge kick B C D -> D C B on a random window of the closed tour (segments
            of at most maxSegment nodes). No segment is reversed, so it is valid for ATSP and not
            undone by a single 3-opt move. Appends the nodes whose edges changed to touched.
            Requires order.size() >= 4. */
        void doubleBridge(std::vector<int> &order, Rng &rng, int maxSegment, std::vector<int> &touched);
    }  // namespace tsp
}  // namespace ompl_scope
