/* ompl_scope: the "tunnel" generator: arms of straight segments with seeded turns and side branches
   leave a hub at the origin; the union of their capsules is carved on a 0.1 m raster and walled. */
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/detail/ProceduralDetail.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    namespace procedural
    {
        namespace
        {
            constexpr double kSlab = 0.3;
            /** Raster step: walls follow the capsules to within one 0.1 m map voxel. */
            constexpr double kStep = 0.1;
            constexpr double kPi = 3.14159265358979323846;

            struct Segment
            {
                Eigen::Vector2d a, b;
                double width;
            };

            Params defaults()
            {
                return {{"size_x", 30.0},     {"size_y", 30.0},     {"width_min", 2.5},     {"width_max", 4.0},
                        {"height", 2.5},      {"arms", 3.0},        {"segments", 3.0},      {"branch_prob", 0.5},
                        {"segment_min", 4.0}, {"segment_max", 8.0}, {"wall_thickness", 0.3}};
            }

            Box3 extent(const Params &p)
            {
                requireRange(p, "width_min", 1.0, 20.0);
                requireRange(p, "width_max", param(p, "width_min"), 20.0);
                requireRange(p, "wall_thickness", 0.1, 2.0);
                double need = 2 * (param(p, "width_max") + param(p, "wall_thickness") + 0.5);
                requireRange(p, "size_x", need, 300.0);
                requireRange(p, "size_y", need, 300.0);
                requireRange(p, "height", 1.5, 20.0);
                requireRange(p, "arms", 1, 8);
                requireRange(p, "segments", 1, 20);
                requireRange(p, "branch_prob", 0.0, 1.0);
                requireRange(p, "segment_min", 1.0, 100.0);
                requireRange(p, "segment_max", param(p, "segment_min"), 100.0);
                double hx = param(p, "size_x") / 2, hy = param(p, "size_y") / 2;
                return Box3{{-hx, -hy, -kSlab}, {hx, hy, param(p, "height") + kSlab}};
            }

            /** Seeded random walk of segments from p; may spawn (non-branching) side branches. */
            void grow(std::vector<Segment> &segs, Eigen::Vector2d p, double heading, int n, bool branch,
                      const Params &prm, Rng &rng)
            {
                double margin = param(prm, "width_max") / 2 + param(prm, "wall_thickness") + 0.3;
                double hx = param(prm, "size_x") / 2 - margin, hy = param(prm, "size_y") / 2 - margin;
                for (int s = 0; s < n; ++s)
                {
                    bool accepted = false;
                    Eigen::Vector2d q;
                    double turn = 0;
                    for (int attempt = 0; attempt < 12 && !accepted; ++attempt)
                    {
                        // First try a moderate turn; when that leaves the footprint, any heading change.
                        if (attempt < 4)
                            turn = s == 0 ? 0.0 : (rng.chance(0.5) ? 1 : -1) * rng.uniform(15, 60) * kPi / 180;
                        else
                            turn = rng.uniform(-kPi * 0.75, kPi * 0.75);
                        double len = rng.uniform(param(prm, "segment_min"), param(prm, "segment_max"));
                        q = p + len * Eigen::Vector2d(std::cos(heading + turn), std::sin(heading + turn));
                        accepted = std::abs(q.x()) <= hx && std::abs(q.y()) <= hy;
                    }
                    if (!accepted)
                        return;
                    segs.push_back({p, q, rng.uniform(param(prm, "width_min"), param(prm, "width_max"))});
                    p = q;
                    heading += turn;
                    if (branch && s + 1 < n && rng.chance(param(prm, "branch_prob")))
                    {
                        double side = (rng.chance(0.5) ? 1 : -1) * rng.uniform(50, 90) * kPi / 180;
                        grow(segs, p, heading + side, rng.uniformInt(1, 2), false, prm, rng);
                    }
                }
            }

            double distToSegment(const Eigen::Vector2d &x, const Segment &s)
            {
                Eigen::Vector2d d = s.b - s.a;
                double u = d.squaredNorm() > 0 ? std::clamp((x - s.a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
                return (x - (s.a + u * d)).norm();
            }

            TriangleMesh build(const Params &p, Rng &rng)
            {
                const double sx = param(p, "size_x"), sy = param(p, "size_y"), h = param(p, "height");
                std::vector<Segment> segs;
                int arms = (int)param(p, "arms");
                double base = rng.uniform(0, 2 * kPi);
                for (int k = 0; k < arms; ++k)
                    grow(segs, Eigen::Vector2d::Zero(), base + 2 * kPi * k / arms + rng.uniform(-0.3, 0.3),
                         (int)param(p, "segments"), true, p, rng);

                const int nx = (int)std::ceil(sx / kStep - 1e-9), ny = (int)std::ceil(sy / kStep - 1e-9);
                const double ox = -sx / 2, oy = -sy / 2;
                std::vector<char> freeCell((size_t)nx * ny, 0);
                for (const Segment &s : segs)
                {
                    Eigen::Vector2d lo = s.a.cwiseMin(s.b).array() - s.width / 2,
                                    hi = s.a.cwiseMax(s.b).array() + s.width / 2;
                    int i0 = std::max(0, (int)std::floor((lo.x() - ox) / kStep)),
                        i1 = std::min(nx - 1, (int)((hi.x() - ox) / kStep));
                    int j0 = std::max(0, (int)std::floor((lo.y() - oy) / kStep)),
                        j1 = std::min(ny - 1, (int)((hi.y() - oy) / kStep));
                    for (int j = j0; j <= j1; ++j)
                        for (int i = i0; i <= i1; ++i)
                            if (distToSegment({ox + (i + 0.5) * kStep, oy + (j + 0.5) * kStep}, s) < s.width / 2)
                                freeCell[(size_t)j * nx + i] = 1;
                }
                // Wall: the cells within wall_thickness (Chebyshev) of the carved space, by separable max filters.
                const int r = std::max(1, (int)std::ceil(param(p, "wall_thickness") / kStep - 1e-9));
                std::vector<char> rowMax((size_t)nx * ny, 0), near((size_t)nx * ny, 0);
                for (int j = 0; j < ny; ++j)
                    for (int i = 0; i < nx; ++i)
                        if (freeCell[(size_t)j * nx + i])
                            for (int a = std::max(0, i - r); a <= std::min(nx - 1, i + r); ++a)
                                rowMax[(size_t)j * nx + a] = 1;
                for (int j = 0; j < ny; ++j)
                    for (int i = 0; i < nx; ++i)
                        if (rowMax[(size_t)j * nx + i])
                            for (int b = std::max(0, j - r); b <= std::min(ny - 1, j + r); ++b)
                                near[(size_t)b * nx + i] = 1;

                TriangleMesh mesh;
                mesh.addBox({-sx / 2, -sy / 2, -kSlab}, {sx / 2, sy / 2, 0.0});
                mesh.addBox({-sx / 2, -sy / 2, h}, {sx / 2, sy / 2, h + kSlab});
                // Row runs of wall cells; identical runs in consecutive rows merge into one box.
                std::map<std::pair<int, int>, int> open;  // (i0, i1) -> first row
                auto emit = [&](const std::pair<int, int> &run, int j0, int j1)
                {
                    mesh.addBox({ox + run.first * kStep, oy + j0 * kStep, 0.0},
                                {ox + (run.second + 1) * kStep, oy + (j1 + 1) * kStep, h});
                };
                for (int j = 0; j <= ny; ++j)
                {
                    std::map<std::pair<int, int>, int> next;
                    for (int i = 0; j < ny && i < nx;)
                    {
                        size_t k = (size_t)j * nx + i;
                        if (!(near[k] && !freeCell[k]))
                        {
                            ++i;
                            continue;
                        }
                        int e = i;
                        while (e < nx && near[(size_t)j * nx + e] && !freeCell[(size_t)j * nx + e])
                            ++e;
                        std::pair<int, int> run{i, e - 1};
                        auto it = open.find(run);
                        next[run] = it != open.end() ? it->second : j;
                        if (it != open.end())
                            open.erase(it);
                        i = e;
                    }
                    for (const auto &o : open)
                        emit(o.first, o.second, j - 1);
                    open.swap(next);
                }
                return mesh;
            }
        }  // namespace

        const Generator &tunnelGenerator()
        {
            static const Generator g{"tunnel", &defaults, &extent, &build};
            return g;
        }
    }  // namespace procedural
}  // namespace ompl_scope
