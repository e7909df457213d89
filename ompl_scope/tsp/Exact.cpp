#include "ompl_scope/tsp/Exact.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace ompl_scope
{
    namespace tsp
    {
        namespace
        {
            constexpr double kInf = std::numeric_limits<double>::infinity();

            /** Shared subset DP. The m = n-1 non-start nodes get bits 0..m-1; best[mask*m + j] is
                the cheapest path start -> (all of mask) ending at node bit j. need[j] is the mask
                that must be visited before bit j may be added (0 for plain TSP). */
            Tour subsetDp(const CostMatrix &c, int start, const std::vector<std::uint32_t> &need, bool closed)
            {
                const int n = c.size();
                if (n > kMaxExactNodes)
                    throw std::logic_error("exact TSP solver called with n > kMaxExactNodes");
                Tour tour;
                tour.optimal = true;
                if (n <= 1)
                {
                    tour.order.assign(n, start);
                    return tour;
                }
                const int m = n - 1;
                std::vector<int> node(m);
                for (int b = 0, v = 0; v < n; ++v)
                    if (v != start)
                        node[b++] = v;
                const std::uint32_t full = (1u << m) - 1;
                std::vector<double> best((std::size_t)(full + 1) * m, kInf);
                std::vector<std::uint8_t> parent((std::size_t)(full + 1) * m, 0);
                for (int j = 0; j < m; ++j)
                    if (need[j] == 0)
                        best[(std::size_t)(1u << j) * m + j] = c(start, node[j]);
                // Masks only grow, so increasing numeric order is a valid topological order.
                for (std::uint32_t mask = 1; mask <= full; ++mask)
                    for (int j = 0; j < m; ++j)
                    {
                        const double here = best[(std::size_t)mask * m + j];
                        if (here == kInf)
                            continue;
                        for (int k = 0; k < m; ++k)
                        {
                            if ((mask >> k) & 1u || (need[k] & mask) != need[k])
                                continue;
                            const std::uint32_t next = mask | (1u << k);
                            const double cand = here + c(node[j], node[k]);
                            double &slot = best[(std::size_t)next * m + k];
                            if (cand < slot)
                            {
                                slot = cand;
                                parent[(std::size_t)next * m + k] = (std::uint8_t)j;
                            }
                        }
                    }
                int last = -1;
                double bestCost = kInf;
                for (int j = 0; j < m; ++j)
                {
                    const double v = best[(std::size_t)full * m + j] + (closed ? c(node[j], start) : 0.0);
                    if (v < bestCost)
                        bestCost = v, last = j;
                }
                if (last < 0)
                    return Tour{{}, kInf, false};
                tour.order.resize(n);
                std::uint32_t mask = full;
                for (int pos = n - 1; pos >= 1; --pos)
                {
                    tour.order[pos] = node[last];
                    const int prev = parent[(std::size_t)mask * m + last];
                    mask &= ~(1u << last);
                    last = prev;
                }
                tour.order[0] = start;
                tour.cost = bestCost;
                return tour;
            }
        }  // namespace

        Tour heldKarpTour(const CostMatrix &costs, int start)
        {
            const int m = std::max(costs.size() - 1, 0);
            return subsetDp(costs, start, std::vector<std::uint32_t>(m, 0), true);
        }

        Tour exactSequentialOrdering(const CostMatrix &costs, int start, const std::vector<std::uint32_t> &predecessors)
        {
            // Re-express node-id masks in the DP's bit numbering (start removed).
            const int n = costs.size();
            std::vector<int> bitOf(n, -1);
            for (int b = 0, v = 0; v < n; ++v)
                if (v != start)
                    bitOf[v] = b++;
            std::vector<std::uint32_t> need(std::max(n - 1, 0), 0);
            for (int v = 0; v < n; ++v)
                if (v != start)
                    for (int u = 0; u < n; ++u)
                        if (u != start && (predecessors[v] >> u) & 1u)
                            need[bitOf[v]] |= 1u << bitOf[u];
            return subsetDp(costs, start, need, false);
        }
    }  // namespace tsp
}  // namespace ompl_scope
