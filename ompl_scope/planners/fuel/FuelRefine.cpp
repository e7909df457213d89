#include "ompl_scope/planners/fuel/FuelRefine.h"

#include <algorithm>
#include <limits>

namespace ompl_scope
{
    namespace
    {
        /** Candidate viewpoints of one refined cluster. */
        std::vector<const Viewpoint *> layerOf(const std::vector<Viewpoint> &views, const VehicleState &s,
                                               const FuelRefineConfig &cfg, bool topOnly)
        {
            std::vector<const Viewpoint *> L;
            if (topOnly)
            {
                L.push_back(&views.front());
                return L;
            }
            const double thresh = views.front().gain * cfg.decay;
            for (int pass = 0; pass < 2 && L.empty(); ++pass)
                for (const auto &v : views)
                {
                    if ((int)L.size() >= cfg.views || v.gain <= thresh)
                        break;
                    if (pass == 0 && (v.position - s.position).norm() < cfg.min_dist)
                        continue;
                    L.push_back(&v);
                }
            if (L.empty())
                L.push_back(&views.front());
            return L;
        }
    }  // namespace

    FuelRefined fuelRefine(const VehicleState &s, FuelPathCost &cost,
                           const std::vector<const std::vector<Viewpoint> *> &tour, const FuelRefineConfig &cfg,
                           const FuelRefineEnd &end)
    {
        FuelRefined out;
        for (const auto *views : tour)
        {
            if ((int)out.count >= cfg.clusters)
                break;
            ++out.count;
            if ((views->front().position - s.position).norm() > cfg.radius && out.count >= 2)
                break;
        }
        std::vector<std::vector<const Viewpoint *>> layers;
        for (std::size_t l = 0; l < out.count; ++l)
            layers.push_back(layerOf(*tour[l], s, cfg, !end && l + 1 == out.count && l > 0));
        // Dijkstra on the layered DAG is a layer-by-layer relaxation.
        const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
        std::vector<std::vector<double>> dist(layers.size());
        std::vector<std::vector<int>> from(layers.size());
        for (std::size_t l = 0; l < layers.size(); ++l)
        {
            dist[l].assign(layers[l].size(), std::numeric_limits<double>::infinity());
            from[l].assign(layers[l].size(), -1);
            for (std::size_t j = 0; j < layers[l].size(); ++j)
            {
                const Viewpoint &b = *layers[l][j];
                if (l == 0)
                {
                    dist[0][j] = cost.full(s.position, s.velocity, s.yaw, b.position, b.yaw);
                    continue;
                }
                for (std::size_t i = 0; i < layers[l - 1].size(); ++i)
                {
                    const Viewpoint &a = *layers[l - 1][i];
                    // Exact pruning: the straight-line cost bounds the path cost from below.
                    const double lb = FuelPathCost::cost((b.position - a.position).norm(), a.position, zero, a.yaw,
                                                         b.position, b.yaw, cost.params());
                    if (dist[l - 1][i] + lb >= dist[l][j])
                        continue;
                    const double d = dist[l - 1][i] + cost.full(a.position, zero, a.yaw, b.position, b.yaw);
                    if (d < dist[l][j])
                    {
                        dist[l][j] = d;
                        from[l][j] = (int)i;
                    }
                }
            }
        }
        std::size_t last = layers.size() - 1;
        int j = 0;
        if (end)
        {
            // The end pose is one more layer: the best last viewpoint counting the leg to it.
            double best = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < layers[last].size(); ++i)
            {
                const double d = dist[last][i] + end(*layers[last][i]);
                if (d < best)
                {
                    best = d;
                    j = (int)i;
                }
            }
        }
        else
            j = (int)(std::min_element(dist[last].begin(), dist[last].end()) - dist[last].begin());
        out.views.assign(layers.size(), Viewpoint());
        for (int l = (int)last; l >= 0; --l)
        {
            out.views[l] = *layers[l][j];
            j = from[l][j];
        }
        return out;
    }
}  // namespace ompl_scope
