/* ompl_scope: shortest path through a layered DAG. */
#include "ompl_scope/tsp/LayeredPath.h"

#include <limits>

namespace ompl_scope
{
    namespace tsp
    {
        std::vector<std::size_t> layeredShortestPath(const LayeredGraph &g)
        {
            const std::size_t L = g.sizes.size();
            std::vector<std::size_t> out(L, 0);
            if (L == 0)
                return out;
            constexpr double inf = std::numeric_limits<double>::infinity();
            std::vector<std::vector<double>> dist(L);
            std::vector<std::vector<std::size_t>> from(L);
            for (std::size_t l = 0; l < L; ++l)
            {
                dist[l].assign(g.sizes[l], inf);
                from[l].assign(g.sizes[l], 0);
                for (std::size_t j = 0; j < g.sizes[l]; ++j)
                {
                    if (l == 0)
                    {
                        dist[0][j] = g.first(j);
                        continue;
                    }
                    for (std::size_t i = 0; i < g.sizes[l - 1]; ++i)
                    {
                        if (g.bound && dist[l - 1][i] + g.bound(l, i, j) >= dist[l][j])
                            continue;
                        const double d = dist[l - 1][i] + g.edge(l, i, j);
                        if (d < dist[l][j])
                        {
                            dist[l][j] = d;
                            from[l][j] = i;
                        }
                    }
                }
            }
            double best = inf;
            for (std::size_t j = 0; j < g.sizes[L - 1]; ++j)
            {
                const double d = dist[L - 1][j] + (g.end ? g.end(j) : 0.0);
                if (d < best)
                {
                    best = d;
                    out[L - 1] = j;
                }
            }
            for (std::size_t l = L - 1; l > 0; --l)
                out[l - 1] = from[l][out[l]];
            return out;
        }
    }  // namespace tsp
}  // namespace ompl_scope
