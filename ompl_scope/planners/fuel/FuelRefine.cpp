#include "ompl_scope/planners/fuel/FuelRefine.h"

#include "ompl_scope/tsp/LayeredPath.h"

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
        const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
        tsp::LayeredGraph g;
        for (const auto &layer : layers)
            g.sizes.push_back(layer.size());
        g.first = [&](std::size_t j)
        {
            const Viewpoint &b = *layers[0][j];
            return cost.full(s.position, s.velocity, s.yaw, b.position, b.yaw);
        };
        g.edge = [&](std::size_t l, std::size_t i, std::size_t j)
        {
            const Viewpoint &a = *layers[l - 1][i], &b = *layers[l][j];
            return cost.full(a.position, zero, a.yaw, b.position, b.yaw);
        };
        // Exact pruning: the straight-line cost bounds the path cost from below.
        g.bound = [&](std::size_t l, std::size_t i, std::size_t j)
        {
            const Viewpoint &a = *layers[l - 1][i], &b = *layers[l][j];
            return FuelPathCost::cost((b.position - a.position).norm(), a.position, zero, a.yaw, b.position, b.yaw,
                                      cost.params());
        };
        if (end)
            g.end = [&](std::size_t j) { return end(*layers.back()[j]); };
        const std::vector<std::size_t> pick = tsp::layeredShortestPath(g);
        for (std::size_t l = 0; l < layers.size(); ++l)
            out.views.push_back(*layers[l][pick[l]]);
        return out;
    }
}  // namespace ompl_scope
