#include "ompl_scope/regions/Probes.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    std::vector<Probe> castProbes(const ExplorationMap &map, const Box3 &bounds, const Eigen::Vector3d &origin,
                                  const ProbeConfig &config)
    {
        std::vector<Probe> out;
        const GridGeometry &g = map.geometry();
        const double step = 0.5 * g.res;
        const int nLayers = std::max(1, (int)std::floor((bounds.max.z() - bounds.min.z()) / config.layer_dz + 1e-9));
        for (int l = 0; l < nLayers; ++l)
        {
            const double z = bounds.min.z() + (l + 0.5) * config.layer_dz;
            if (std::abs(z - origin.z()) > config.layer_reach)
                continue;
            for (int k = 0; k < 8; ++k)
            {
                const double ang = k * M_PI / 4.0;
                const Eigen::Vector2d d(std::cos(ang), std::sin(ang));
                Probe pr;
                pr.layer = l;
                pr.dir = k;
                double entry = -1.0, exit = -1.0;
                const double tEnd = config.d_init + config.D_max;
                for (double t = 0.0; t <= tEnd + 1e-9; t += step)
                {
                    const Eigen::Vector3d p(origin.x() + d.x() * t, origin.y() + d.y() * t, z);
                    const bool out = !bounds.contains(p);
                    if (entry < 0)
                    {
                        if (out || t > config.d_init + 1e-6)
                            break;
                        const Voxel v = map.stateAt(p);
                        if (v == Voxel::Occupied)
                            break;
                        if (v == Voxel::Unknown)
                            entry = t;
                        continue;
                    }
                    if (out || map.stateAt(p) != Voxel::Unknown)
                    {
                        exit = t;
                        break;
                    }
                    if (t - entry >= config.D_max)
                    {
                        exit = entry + config.D_max;
                        break;
                    }
                }
                if (entry >= 0)
                {
                    if (exit < 0)
                        exit = std::min(tEnd, entry + config.D_max);
                    pr.valid = true;
                    pr.depth = std::min(config.D_max, exit - entry);
                    pr.a = origin.head<2>() + d * entry;
                    pr.b = origin.head<2>() + d * (entry + pr.depth);
                }
                out.push_back(pr);
            }
        }
        return out;
    }

    namespace
    {
        double cross(const Eigen::Vector2d &o, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
        {
            return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
        }
        bool onSegment(const Eigen::Vector2d &p, const Eigen::Vector2d &q, const Eigen::Vector2d &r)
        {
            return std::min(p.x(), q.x()) - 1e-9 <= r.x() && r.x() <= std::max(p.x(), q.x()) + 1e-9 &&
                   std::min(p.y(), q.y()) - 1e-9 <= r.y() && r.y() <= std::max(p.y(), q.y()) + 1e-9;
        }
    }  // namespace

    bool segmentsIntersect(const Eigen::Vector2d &p1, const Eigen::Vector2d &p2, const Eigen::Vector2d &q1,
                           const Eigen::Vector2d &q2)
    {
        const double d1 = cross(q1, q2, p1), d2 = cross(q1, q2, p2), d3 = cross(p1, p2, q1), d4 = cross(p1, p2, q2);
        const double eps = 1e-12;
        if (((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) &&
            ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps)))
            return true;
        return (std::abs(d1) <= eps && onSegment(q1, q2, p1)) || (std::abs(d2) <= eps && onSegment(q1, q2, p2)) ||
               (std::abs(d3) <= eps && onSegment(p1, p2, q1)) || (std::abs(d4) <= eps && onSegment(p1, p2, q2));
    }

    int countIntersections(const std::vector<Probe> &a, const std::vector<Probe> &b)
    {
        int c = 0;
        for (const Probe &p : a)
            if (p.valid)
                for (const Probe &q : b)
                    if (q.valid && q.layer == p.layer && segmentsIntersect(p.a, p.b, q.a, q.b))
                        ++c;
        return c;
    }
}  // namespace ompl_scope
