#include "ompl_scope/world/Observability.h"

#include "ompl_scope/world/Raycast.h"

#include <cmath>

namespace ompl_scope
{
    std::vector<std::uint8_t> reachableCells(const TruthGrid &truth, const Eigen::Vector3d &start, double clearance,
                                             const Box3 *within)
    {
        const GridGeometry &g = truth.geometry();
        const Cell s = g.cellOf(start);
        if (!g.inside(s) || truth.occupied(s))
            return {};

        // blocked = occupied, or free but closer than clearance to an occupied centre. Only
        // occupied cells with a free 6-neighbour need stamping: the nearest occupied cell of any
        // free cell is such a boundary cell.
        std::vector<std::uint8_t> blocked(truth.data());
        if (clearance > 0.0)
        {
            const int m = (int)std::ceil(clearance / g.res);
            const double lim = clearance * clearance / (g.res * g.res) - 1e-9;
            std::vector<Cell> ball;
            for (int k = -m; k <= m; ++k)
                for (int j = -m; j <= m; ++j)
                    for (int i = -m; i <= m; ++i)
                        if (i * i + j * j + k * k < lim)
                            ball.emplace_back(i, j, k);
            static const Cell n6[6] = {Cell(1, 0, 0),  Cell(-1, 0, 0), Cell(0, 1, 0),
                                       Cell(0, -1, 0), Cell(0, 0, 1),  Cell(0, 0, -1)};
            for (std::size_t idx = 0; idx < truth.data().size(); ++idx)
            {
                if (!truth.data()[idx])
                    continue;
                const Cell c = g.cellOfIndex(idx);
                bool boundary = false;
                for (const Cell &d : n6)
                    boundary = boundary || !truth.occupied(c + d);
                if (!boundary)
                    continue;
                for (const Cell &d : ball)
                    if (g.inside(c + d))
                        blocked[g.index(c + d)] = 1;
            }
        }
        if (within)
            for (std::size_t idx = 0; idx < blocked.size(); ++idx)
                if (!within->contains(g.center(g.cellOfIndex(idx))))
                    blocked[idx] = 1;
        if (blocked[g.index(s)])
            return {};

        // 6-connected flood fill over the whole grid (the vehicle may leave the task box on the way).
        std::vector<std::uint8_t> reached(g.size(), 0);
        std::vector<std::size_t> stack{g.index(s)};
        reached[g.index(s)] = 1;
        const std::ptrdiff_t step[3] = {1, g.dims.x(), (std::ptrdiff_t)g.dims.x() * g.dims.y()};
        while (!stack.empty())
        {
            const std::size_t idx = stack.back();
            stack.pop_back();
            const Cell c = g.cellOfIndex(idx);
            for (int a = 0; a < 3; ++a)
                for (int dir = -1; dir <= 1; dir += 2)
                {
                    const int na = c[a] + dir;
                    if (na < 0 || na >= g.dims[a])
                        continue;
                    const std::size_t nidx = (std::size_t)((std::ptrdiff_t)idx + dir * step[a]);
                    if (!blocked[nidx] && !reached[nidx])
                    {
                        reached[nidx] = 1;
                        stack.push_back(nidx);
                    }
                }
        }
        return reached;
    }

    double reachableFreeVolume(const TruthGrid &truth, const Box3 &box, const Eigen::Vector3d &start, double clearance)
    {
        const GridGeometry &g = truth.geometry();
        const std::vector<std::uint8_t> reached = reachableCells(truth, start, clearance);
        std::size_t counted = 0;
        for (std::size_t i = 0; i < reached.size(); ++i)
            if (reached[i] && box.contains(g.center(g.cellOfIndex(i))))
                ++counted;
        return (double)counted * g.res * g.res * g.res;
    }

    ObservabilityReport analyseObservability(const TruthGrid &truth, const Box3 &taskBox, const Eigen::Vector3d &start,
                                             const ObservabilityOptions &o)
    {
        const GridGeometry &g = truth.geometry();
        const double cellVolume = g.res * g.res * g.res;
        ObservabilityReport r;
        r.task_box_m3 = taskBox.volume();
        const std::vector<std::uint8_t> reached =
            reachableCells(truth, start, o.clearance, o.viewpoints_in_task_box ? &taskBox : nullptr);

        // Ray directions: the camera's reachable elevations only, all azimuths.
        std::vector<Eigen::Vector3d> dirs;
        const double stepRad = o.angle_step_deg * M_PI / 180.0, half = 0.5 * o.vfov_deg * M_PI / 180.0;
        for (double el = -half; el <= half + 1e-9; el += stepRad)
        {
            // Fewer azimuths near the poles keep the angular spacing even.
            const int nAz = std::max(1, (int)std::ceil(2.0 * M_PI * std::cos(el) / stepRad));
            for (int k = 0; k < nAz; ++k)
            {
                const double az = 2.0 * M_PI * k / nAz;
                dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
            }
        }

        std::vector<std::uint8_t> seen(g.size(), 0);
        const int every = std::max(1, (int)std::lround(o.spacing / g.res));
        const std::uint8_t *occ = truth.data().data();
        for (std::size_t i = 0; i < reached.size(); ++i)
        {
            if (!reached[i])
                continue;
            const Cell c = g.cellOfIndex(i);
            if (c.x() % every || c.y() % every || c.z() % every)
                continue;
            ++r.viewpoints;
            const Eigen::Vector3d p = g.center(c);
            for (const Eigen::Vector3d &d : dirs)
                traverseGrid(g, p, p + o.range * d,
                             [&](std::size_t idx, const Cell &)
                             {
                                 seen[idx] = 1;
                                 return occ[idx] == 0;
                             });
        }

        std::size_t nOcc = 0, nFree = 0, nReach = 0, nSeen = 0;
        for (std::size_t i = 0; i < g.size(); ++i)
        {
            if (!taskBox.contains(g.center(g.cellOfIndex(i))))
                continue;
            (occ[i] ? nOcc : nFree) += 1;
            nReach += (!reached.empty() && reached[i]) ? 1 : 0;  // in the box either way
            nSeen += seen[i];
        }
        r.occupied_m3 = nOcc * cellVolume;
        r.free_m3 = nFree * cellVolume;
        r.reachable_free_m3 = nReach * cellVolume;
        r.observable_m3 = nSeen * cellVolume;
        return r;
    }
}  // namespace ompl_scope
