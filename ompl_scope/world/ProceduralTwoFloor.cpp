/* ompl_scope: the "two_floor" generator: two storeys with seeded room partitions, joined by a straight
   staircase along the +y wall that rises through an opening in the upper floor slab. */
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/detail/ProceduralDetail.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    namespace procedural
    {
        namespace
        {
            /** Head room kept under the upper slab above the steps; the rest of the flight is open. */
            constexpr double kHeadRoom = 2.0;
            /** Space kept free in front of the lowest step. */
            constexpr double kApproach = 1.5;

            Params defaults()
            {
                return {{"size_x", 16.0},     {"size_y", 12.0},      {"storey_height", 2.8},  {"slab", 0.3},
                        {"stair_width", 1.6}, {"stair_length", 5.0}, {"wall_thickness", 0.2}, {"door_width", 1.2}};
            }

            Box3 extent(const Params &p)
            {
                requireRange(p, "storey_height", 2.4, 6.0);
                requireRange(p, "slab", 0.2, 1.0);
                requireRange(p, "wall_thickness", 0.1, 0.5);
                requireRange(p, "stair_width", 1.0, 4.0);
                requireRange(p, "stair_length", 2.5, 20.0);
                requireRange(p, "door_width", 1.0, 2.5);
                requireRange(p, "size_x", param(p, "stair_length") + kApproach + 7.0, 200.0);
                requireRange(p, "size_y", 10.0, 200.0);
                double D = param(p, "size_y"), t = param(p, "wall_thickness");
                if (D / 2 - t - param(p, "stair_width") - 2.5 < 0.5)
                    throw InputError("<api>", "size_y", "too small for the stair hall and the rooms");
                double hx = param(p, "size_x") / 2, hy = D / 2;
                double top = 2 * (param(p, "storey_height") + param(p, "slab"));
                return Box3{{-hx, -hy, -param(p, "slab")}, {hx, hy, top}};
            }

            /** Partitions of one storey with its floor at z0 and slab underside at z1: a wall along x
                splits rooms (y < yp, split again by a wall along y) from the stair hall (y > yp). */
            void storey(TriangleMesh &mesh, const Params &p, double z0, double z1, double hallWallMinX, Rng &rng)
            {
                double W = param(p, "size_x"), D = param(p, "size_y"), t = param(p, "wall_thickness");
                double dw = param(p, "door_width"), sw = param(p, "stair_width");
                double ys0 = D / 2 - t - sw;
                double yp = rng.uniform(-D / 2 + 3.0, std::min(0.0, ys0 - 2.5));
                double xq = rng.uniform(-W / 2 + 3.0, W / 2 - 3.0);
                double xi = W / 2 - t;  // inner faces of the outer walls
                addWall(mesh, 0, yp, -xi, xi, t, z0, z1,
                        {door(-xi, xq - t / 2, dw, rng), door(xq + t / 2, xi, dw, rng)});
                addWall(mesh, 1, xq, -D / 2 + t, yp + t / 2, t, z0, z1, {door(-D / 2 + t, yp - t / 2, dw, rng)});
                // A wall across the hall, beyond the stairs, only where there is room for it.
                double lo = hallWallMinX, hi = W / 2 - 2.5;
                if (hallWallMinX < W / 2 && hi > lo)
                {
                    double xr = rng.uniform(lo, hi);
                    addWall(mesh, 1, xr, yp + t / 2, D / 2 - t, t, z0, z1, {door(yp + t / 2, D / 2 - t, dw, rng)});
                }
            }

            TriangleMesh build(const Params &p, Rng &rng)
            {
                double W = param(p, "size_x"), D = param(p, "size_y"), H = param(p, "storey_height");
                double S = param(p, "slab"), t = param(p, "wall_thickness"), sw = param(p, "stair_width");
                double L = param(p, "stair_length");
                double z2 = H + S;  // top of the upper floor
                double xs = -W / 2 + t + kApproach, ys0 = D / 2 - t - sw, ys1 = D / 2 - t;
                TriangleMesh mesh;
                mesh.addBox({-W / 2, -D / 2, -S}, {W / 2, D / 2, 0.0});
                mesh.addBox({-W / 2, -D / 2, z2 + H}, {W / 2, D / 2, z2 + H + S});
                // Upper slab: the stairwell opens where the steps come closer than kHeadRoom to it.
                double a = std::max(0.0, (H - kHeadRoom) * L / z2);
                addSlabWithHole(mesh, -W / 2, -D / 2, W / 2, D / 2, H, z2, xs + a, ys0 - 0.1, xs + L, ys1);
                double top = z2 + H;
                addWall(mesh, 0, -D / 2 + t / 2, -W / 2, W / 2, t, 0, top, {});
                addWall(mesh, 0, D / 2 - t / 2, -W / 2, W / 2, t, 0, top, {});
                addWall(mesh, 1, -W / 2 + t / 2, -D / 2, D / 2, t, 0, top, {});
                addWall(mesh, 1, W / 2 - t / 2, -D / 2, D / 2, t, 0, top, {});
                // Solid steps (each a block from the floor) of at most 0.2 m rise.
                int n = std::max(4, (int)std::ceil(z2 / 0.2 - 1e-9));
                for (int k = 0; k < n; ++k)
                    mesh.addBox({xs + k * L / n, ys0, 0.0}, {xs + (k + 1) * L / n, ys1, (k + 1) * z2 / n});
                // Lower hall: no cross wall, the start (0, 1, 1) and the stair foot stay open.
                storey(mesh, p, 0.0, H, W, rng);
                storey(mesh, p, z2, z2 + H, xs + L + 1.5, rng);
                return mesh;
            }
        }  // namespace

        const Generator &twoFloorGenerator()
        {
            static const Generator g{"two_floor", &defaults, &extent, &build};
            return g;
        }
    }  // namespace procedural
}  // namespace ompl_scope
