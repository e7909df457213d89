#include "ompl_scope/planners/falcon/FalconTour.h"

#include "ompl_scope/tsp/LayeredPath.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    tsp::CostMatrix falconCoverageMatrix(const FalconZones &zones, FalconPaths &paths, const VehicleState &s,
                                         const std::vector<int> &active, const FalconTourConfig &cfg)
    {
        const int n = (int)active.size() + 1;
        tsp::CostMatrix m(n, 0.0);
        const double v = paths.limits().v;
        const auto &Z = zones.zones();
        const std::vector<double> row = paths.each(active.size(),
                                                   [&](FalconPaths &ps, std::size_t j)
                                                   {
                                                       const FalconZone &z = Z[active[j]];
                                                       const double d = (z.center - s.position).norm();
                                                       if (z.unknown)
                                                           return cfg.unknown_penalty * (1000.0 + d);
                                                       if (d <= cfg.radius)
                                                           if (auto p = ps.free(s.position, z.center))
                                                               return ps.time(*p, s.velocity, s.yaw, s.yaw);
                                                       return 1000.0 + d;
                                                   });
        for (int j = 0; j < (int)active.size(); ++j)
            m(0, j + 1) = row[j];
        std::vector<std::vector<double>> graph(active.size());
        for (int i = 0; i < (int)active.size(); ++i)
            graph[i] = zones.bfsDistances(active[i]);
        // The searched pairs (both known, within the radius): symmetric path times from rest.
        std::vector<std::pair<int, int>> near;
        for (int i = 0; i < (int)active.size(); ++i)
            for (int j = i + 1; j < (int)active.size(); ++j)
            {
                const FalconZone &a = Z[active[i]], &b = Z[active[j]];
                if (!a.unknown && !b.unknown && (a.center - b.center).norm() <= cfg.radius)
                    near.emplace_back(i, j);
            }
        const std::vector<double> searched = paths.each(
            near.size(),
            [&](FalconPaths &ps, std::size_t q)
            {
                const Eigen::Vector3d &a = Z[active[near[q].first]].center, &b = Z[active[near[q].second]].center;
                auto p = ps.coarse(a, b);
                return p ? ps.time(*p, Eigen::Vector3d::Zero(), 0.0, 0.0) : -1.0;
            });
        std::size_t q = 0;
        for (int i = 0; i < (int)active.size(); ++i)
            for (int j = i + 1; j < (int)active.size(); ++j)
            {
                const FalconZone &a = Z[active[i]], &b = Z[active[j]];
                const double d = (a.center - b.center).norm();
                double cij = -1, cji = -1;
                if (q < near.size() && near[q] == std::make_pair(i, j))
                    cij = cji = searched[q++];
                if (cij < 0)
                {
                    // Graph distance along the BFS tree of each end (FALCON's, not a shortest path).
                    const double gij = graph[i][active[j]], gji = graph[j][active[i]];
                    cij = gij >= 0 ? gij / v : 1000.0 + d;
                    cji = gji >= 0 ? gji / v : 1000.0 + d;
                }
                const double f = (a.unknown || b.unknown) ? cfg.unknown_penalty : 1.0;
                m(i + 1, j + 1) = f * cij;
                m(j + 1, i + 1) = f * cji;
            }
        return m;
    }

    FalconCoveragePath falconCoveragePath(tsp::CostMatrix m, const std::vector<int> &active,
                                          const tsp::SolverOptions &opts)
    {
        FalconCoveragePath cp;
        if (active.empty())
            return cp;
        for (int i = 0; i < m.size(); ++i)
            m(i, 0) = 0.0;  // open tour: the return is free
        const tsp::Tour t = tsp::solveOpenPath(m, 0, opts);
        for (std::size_t k = 1; k < t.order.size(); ++k)
        {
            cp.zones.push_back(active[t.order[k] - 1]);
            cp.nodes.push_back(t.order[k]);
            cp.legs.push_back(m(t.order[k - 1], t.order[k]));
        }
        cp.matrix = std::move(m);
        return cp;
    }

    std::vector<int> falconLocalOrder(const FalconZones &zones, FalconPaths &paths, const VehicleState &s,
                                      const std::vector<FalconFrontier> &fr, const FalconCoveragePath &cp,
                                      const FalconTourConfig &cfg, const tsp::SolverOptions &opts, int &nextCp,
                                      std::size_t &sopNodes)
    {
        nextCp = -1;
        sopNodes = 0;
        if (cp.zones.empty())
            return {};
        const auto &Z = zones.zones();
        const int z1 = cp.zones[0];
        const int curCell = zones.cellOf(s.position);
        // The next zone's frontiers (its whole cell when it is unknown) and the current cell's.
        std::vector<int> F;
        for (int i = 0; i < (int)fr.size(); ++i)
        {
            const bool inNext = Z[z1].unknown ? fr[i].cell == Z[z1].cell : fr[i].zone == z1;
            const bool inCur = curCell != Z[z1].cell && curCell >= 0 && fr[i].cell == curCell;
            if (inNext || inCur)
                F.push_back(i);
        }
        if (F.empty())
        {
            nextCp = z1;
            return {};
        }
        std::stable_sort(
            F.begin(), F.end(),
            [&](int a, int b)
            { return (fr[a].position() - s.position).squaredNorm() < (fr[b].position() - s.position).squaredNorm(); });
        if ((int)F.size() > cfg.sop_frontiers)
            F.resize(cfg.sop_frontiers);
        const int nf = (int)F.size();
        const int K = std::min<int>(cfg.sop_cp, (int)cp.zones.size() - 1);  // CP nodes after z1
        const int n = 1 + nf + K;
        sopNodes = n;
        std::vector<double> cum(cp.zones.size());
        for (std::size_t k = 0; k < cp.zones.size(); ++k)
            cum[k] = (k ? cum[k - 1] : 0.0) + cp.legs[k];
        std::vector<Eigen::Vector3d> pos(n);
        std::vector<double> yaw(n, s.yaw);
        pos[0] = s.position;
        for (int i = 0; i < nf; ++i)
        {
            pos[1 + i] = fr[F[i]].position();
            yaw[1 + i] = fr[F[i]].yaw();
        }
        for (int k = 0; k < K; ++k)
        {
            // The yaw at a CP node is its outgoing heading.
            const int zk = cp.zones[k + 1];
            pos[1 + nf + k] = Z[zk].center;
            const Eigen::Vector3d dir = k + 2 < (int)cp.zones.size() ? Z[cp.zones[k + 2]].center - Z[zk].center :
                                                                       Z[zk].center - Z[cp.zones[k]].center;
            yaw[1 + nf + k] = std::atan2(dir.y(), dir.x());
        }
        tsp::CostMatrix m(n, 0.0);
        const auto enc = [](double c) { return std::min(1000.0, std::round(c * 10.0) / 10.0); };  // x10 int, cap 1e4
        // The searched entries: the vehicle to each frontier, and every pair with a frontier first
        // (a path time from rest with a symmetric yaw turn is symmetric: searched once).
        std::vector<std::pair<int, int>> searched;
        for (int i = 0; i <= nf; ++i)
            for (int j = i + 1; j < n; ++j)
                if (i > 0 || j <= nf)
                    searched.emplace_back(i, j);
        const std::vector<double> c =
            paths.each(searched.size(),
                       [&](FalconPaths &ps, std::size_t q)
                       {
                           const auto [i, j] = searched[q];
                           const Eigen::Vector3d v0 = i == 0 ? s.velocity : Eigen::Vector3d::Zero();
                           return enc(ps.cost(pos[i], pos[j], v0, yaw[i], yaw[j], cfg.unknown_penalty));
                       });
        for (std::size_t q = 0; q < searched.size(); ++q)
        {
            const auto [i, j] = searched[q];
            m(i, j) = c[q];
            if (i > 0)
                m(j, i) = c[q];
        }
        for (int k = 0; k < K; ++k)
            m(0, 1 + nf + k) = enc(std::min(cum[k + 1], cp.matrix(0, cp.nodes[k + 1])));
        for (int i = nf + 1; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
            {
                // CP to CP: the order is fixed, only the forward direction is ever used.
                const int a = i - nf, b = j - nf;  // indices into cp.zones
                m(i, j) = enc(std::min(cum[b] - cum[a], cp.matrix(cp.nodes[a], cp.nodes[b])));
                m(j, i) = 1000.0;
            }
        std::vector<std::pair<int, int>> prec;
        for (int k = 0; k + 1 < K; ++k)
            prec.emplace_back(1 + nf + k, 2 + nf + k);
        const tsp::Tour t = tsp::solveSequentialOrdering(m, 0, prec, opts);
        std::vector<int> out;
        for (std::size_t k = 1; k < t.order.size(); ++k)
        {
            const int v = t.order[k];
            if (v > nf)
            {
                nextCp = cp.zones[v - nf];
                break;
            }
            out.push_back(F[v - 1]);
        }
        return out;
    }

    Viewpoint falconRefine(FalconPaths &paths, const VehicleState &s, const std::vector<FalconFrontier> &seq,
                           const Eigen::Vector3d *end, const Blacklist &blacklist, const FalconRefineConfig &cfg)
    {
        // Layers of candidate views.
        std::vector<std::vector<Viewpoint>> layers;
        for (std::size_t i = 0; i < seq.size() && (int)layers.size() < cfg.clusters; ++i)
        {
            const FalconFrontier &f = seq[i];
            if (layers.size() >= 2 && (f.position() - s.position).norm() > cfg.radius)
                break;
            std::vector<Viewpoint> views;
            const int best = f.cluster->viewpoints[f.view].gain;
            for (std::size_t k = f.view; k < f.cluster->viewpoints.size() && (int)views.size() < cfg.views; ++k)
            {
                const Viewpoint &vp = f.cluster->viewpoints[k];
                if ((k != (std::size_t)f.view) &&
                    (vp.gain <= cfg.decay * best || (vp.position - s.position).norm() < cfg.min_dist ||
                     blacklist.contains(vp.position)))
                    continue;
                views.push_back(vp);
            }
            layers.push_back(std::move(views));
        }
        if (end)
            layers.push_back({Viewpoint{*end, 0.0, 0}});
        else if (layers.size() > 1)
            layers.back().resize(1);  // FUEL: only the top view of the last cluster
        const auto edge =
            [&](const Eigen::Vector3d &a, double ya, const Eigen::Vector3d &b, double yb, const Eigen::Vector3d &v0)
        {
            auto p = paths.free(a, b);
            return p ? paths.time(*p, v0, ya, yb) : 1000.0 + (b - a).norm();
        };
        tsp::LayeredGraph g;
        for (const auto &layer : layers)
            g.sizes.push_back(layer.size());
        g.first = [&](std::size_t j)
        { return edge(s.position, s.yaw, layers[0][j].position, layers[0][j].yaw, s.velocity); };
        g.edge = [&](std::size_t l, std::size_t i, std::size_t j)
        {
            // The end pose keeps the last view's yaw.
            const bool last = end && l + 1 == layers.size();
            const Viewpoint &a = layers[l - 1][i], &b = layers[l][j];
            return edge(a.position, a.yaw, b.position, last ? a.yaw : b.yaw, Eigen::Vector3d::Zero());
        };
        return layers[0][tsp::layeredShortestPath(g).front()];
    }
}  // namespace ompl_scope
