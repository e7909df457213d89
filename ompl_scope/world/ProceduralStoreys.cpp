/* ompl_scope: multi-storey generators: "three_storey" (storeys joined by a U-turn stairwell),
   "atrium" (a void through every storey, with a gallery round it on each upper floor) and "ramp"
   (two parking levels joined by a straight ramp). */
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
            /** Checks the storey parameters every multi-storey family has and returns the building's
                box for storeys storeys (floor top of the lowest at z = 0). */
            Box3 storeyBox(const Params &p, double storeys)
            {
                requireRange(p, "storey_height", 2.6, 6.0);
                requireRange(p, "slab", 0.2, 1.0);
                requireRange(p, "wall_thickness", 0.1, 0.5);
                const double h = param(p, "storey_height") + param(p, "slab");
                const double top = (storeys - 1) * h + param(p, "storey_height") + param(p, "slab");
                return Box3{{-param(p, "size_x") / 2, -param(p, "size_y") / 2, -param(p, "slab")},
                            {param(p, "size_x") / 2, param(p, "size_y") / 2, top}};
            }

            /** The "storeys" parameter, an integer in [2, hi]. */
            double storeyCount(const Params &p, double hi)
            {
                requireRange(p, "storeys", 2, hi);
                if (std::abs(param(p, "storeys") - std::round(param(p, "storeys"))) > 1e-9)
                    throw InputError("<api>", "storeys", "must be an integer");
                return std::round(param(p, "storeys"));
            }

            /** Floor slab, ceiling slab and the four outer walls of a W x D box of the given height. */
            void shell(TriangleMesh &mesh, double W, double D, double S, double t, double top)
            {
                mesh.addBox({-W / 2, -D / 2, -S}, {W / 2, D / 2, 0.0});
                mesh.addBox({-W / 2, -D / 2, top}, {W / 2, D / 2, top + S});
                addWall(mesh, 0, -D / 2 + t / 2, -W / 2, W / 2, t, 0, top, {});
                addWall(mesh, 0, D / 2 - t / 2, -W / 2, W / 2, t, 0, top, {});
                addWall(mesh, 1, -W / 2 + t / 2, -D / 2, D / 2, t, 0, top, {});
                addWall(mesh, 1, W / 2 - t / 2, -D / 2, D / 2, t, 0, top, {});
            }

            /** A row of rooms on the side y < yp of a storey (floor z0, slab underside z1): the wall
                at y = yp has a door per room, rooms are split at seeded x by walls with doors. */
            void roomRow(TriangleMesh &mesh, double x0, double x1, double yOuter, double yp, double t, double dw,
                         double z0, double z1, Rng &rng)
            {
                std::vector<double> cuts = {x0};
                while (cuts.back() + 8.0 < x1)
                    cuts.push_back(cuts.back() + rng.uniform(3.5, 5.0));
                cuts.push_back(x1);
                std::vector<Opening> doors;
                const double ylo = std::min(yOuter, yp), yhi = std::max(yOuter, yp);
                for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
                {
                    doors.push_back(door(cuts[i] + t / 2, cuts[i + 1] - t / 2, dw, rng));
                    if (i > 0)
                        addWall(mesh, 1, cuts[i], ylo + t / 2, yhi - t / 2, t, z0, z1,
                                rng.chance(0.5) ? std::vector<Opening>{door(ylo + t / 2, yhi - t / 2, dw, rng)} :
                                                  std::vector<Opening>{});
                }
                addWall(mesh, 0, yp, x0, x1, t, z0, z1, doors);
            }

            // ---- three_storey ----------------------------------------------------------------

            Params storeyDefaults()
            {
                return {{"size_x", 18.0},        {"size_y", 12.0},     {"storeys", 3.0},      {"storey_height", 2.8},
                        {"slab", 0.3},           {"stair_width", 1.2}, {"stair_length", 3.6}, {"landing", 1.4},
                        {"wall_thickness", 0.2}, {"door_width", 1.2}};
            }

            Box3 storeyExtent(const Params &p)
            {
                const double n = storeyCount(p, 6);
                requireRange(p, "stair_width", 1.0, 3.0);
                requireRange(p, "stair_length", 2.5, 10.0);
                requireRange(p, "landing", 1.0, 4.0);
                requireRange(p, "door_width", 1.0, 2.5);
                requireRange(p, "size_x", param(p, "stair_length") + param(p, "landing") + 8.0, 200.0);
                requireRange(p, "size_y", 2 * param(p, "stair_width") + 7.0, 200.0);
                return storeyBox(p, n);
            }

            /** Wedge of solid steps along x from xa (level z) rising by dz over length L towards dir
                (+1 or -1), in the band y in [y0, y1]; each step rises at most 0.2 m. */
            void flight(TriangleMesh &mesh, double xa, int dir, double L, double y0, double y1, double z, double dz)
            {
                const int n = std::max(4, (int)std::ceil(dz / 0.2 - 1e-9));
                for (int k = 0; k < n; ++k)
                {
                    const double a = xa + dir * k * L / n, b = xa + dir * (k + 1) * L / n;
                    mesh.addBox({std::min(a, b), y0, z}, {std::max(a, b), y1, z + (k + 1) * dz / n});
                }
            }

            TriangleMesh storeyBuild(const Params &p, Rng &rng)
            {
                const double W = param(p, "size_x"), D = param(p, "size_y"), H = param(p, "storey_height");
                const double S = param(p, "slab"), t = param(p, "wall_thickness"), sw = param(p, "stair_width");
                const double L = param(p, "stair_length"), land = param(p, "landing"), dw = param(p, "door_width");
                const int N = (int)std::lround(param(p, "storeys"));
                const double h = H + S;  // floor-to-floor
                TriangleMesh mesh;
                shell(mesh, W, D, S, t, (N - 1) * h + H);
                // The stairwell: at the +x end along the +y wall, flight A (y in [yb, ya]) rises
                // along +x to a landing, flight B (y in [ys0, yb]) back along -x to the next floor.
                const double xb = W / 2 - t, xa = xb - land - L;
                const double ya = D / 2 - t, yb = ya - sw, ys0 = yb - sw;
                for (int k = 0; k < N; ++k)
                {
                    const double z = k * h;
                    if (k > 0)
                        addSlabWithHole(mesh, -W / 2, -D / 2, W / 2, D / 2, z - S, z, xa, ys0, xb, ya);
                    if (k + 1 < N)
                    {
                        flight(mesh, xa, +1, L, yb, ya, z, h / 2);
                        mesh.addBox({xa + L, ys0, z + h / 2 - S}, {xb, ya, z + h / 2});
                        flight(mesh, xa + L, -1, L, ys0, yb, z + h / 2, h / 2);
                    }
                    // Rooms on the -y side; a hall along the stairwell side with a seeded cross wall.
                    const double yp = rng.uniform(-D / 2 + 3.5, std::min(0.5, ys0 - 2.0));
                    roomRow(mesh, -W / 2 + t, W / 2 - t, -D / 2 + t, yp, t, dw, z, z + H, rng);
                    const double xr = rng.uniform(-W / 2 + 2.5, xa - 2.0);
                    if (k > 0 && xr > -W / 2 + 2.5)
                        addWall(mesh, 1, xr, yp + t / 2, D / 2 - t, t, z, z + H,
                                {door(yp + t / 2, D / 2 - t, dw, rng)});
                }
                return mesh;
            }

            // ---- atrium ----------------------------------------------------------------------

            Params atriumDefaults()
            {
                return {{"size_x", 20.0}, {"size_y", 16.0},    {"storeys", 2.0},       {"storey_height", 2.8},
                        {"slab", 0.3},    {"atrium_x", 8.0},   {"atrium_y", 5.0},      {"gallery", 2.0},
                        {"parapet", 1.0}, {"door_width", 1.2}, {"wall_thickness", 0.2}};
            }

            Box3 atriumExtent(const Params &p)
            {
                const double n = storeyCount(p, 5);
                requireRange(p, "atrium_x", 3.0, 100.0);
                requireRange(p, "atrium_y", 3.0, 100.0);
                requireRange(p, "gallery", 1.5, 5.0);
                requireRange(p, "parapet", 0.5, 1.2);
                requireRange(p, "door_width", 1.0, 2.5);
                const double ring = 2 * param(p, "gallery") + 2 * param(p, "wall_thickness");
                requireRange(p, "size_x", param(p, "atrium_x") + ring + 2.0, 200.0);
                requireRange(p, "size_y", param(p, "atrium_y") + ring + 6.0, 200.0);
                return storeyBox(p, n);
            }

            TriangleMesh atriumBuild(const Params &p, Rng &rng)
            {
                const double W = param(p, "size_x"), D = param(p, "size_y"), H = param(p, "storey_height");
                const double S = param(p, "slab"), t = param(p, "wall_thickness"), dw = param(p, "door_width");
                const double ax = param(p, "atrium_x") / 2, ay = param(p, "atrium_y") / 2, g = param(p, "gallery");
                const double par = param(p, "parapet");
                const int N = (int)std::lround(param(p, "storeys"));
                const double h = H + S;
                TriangleMesh mesh;
                shell(mesh, W, D, S, t, (N - 1) * h + H);
                for (int k = 0; k < N; ++k)
                {
                    const double z = k * h;
                    if (k > 0)
                    {
                        // Upper floors: a slab open over the atrium, a parapet round the opening.
                        addSlabWithHole(mesh, -W / 2, -D / 2, W / 2, D / 2, z - S, z, -ax, -ay, ax, ay);
                        addWall(mesh, 0, -ay - t / 2, -ax - t, ax + t, t, z, z + par, {});
                        addWall(mesh, 0, ay + t / 2, -ax - t, ax + t, t, z, z + par, {});
                        addWall(mesh, 1, -ax - t / 2, -ay, ay, t, z, z + par, {});
                        addWall(mesh, 1, ax + t / 2, -ay, ay, t, z, z + par, {});
                    }
                    // Rooms beyond the gallery on both long sides, a door per room onto it.
                    const double yr = ay + g + t / 2;
                    roomRow(mesh, -W / 2 + t, W / 2 - t, -D / 2 + t, -yr, t, dw, z, z + H, rng);
                    roomRow(mesh, -W / 2 + t, W / 2 - t, D / 2 - t, yr, t, dw, z, z + H, rng);
                }
                return mesh;
            }

            // ---- ramp ------------------------------------------------------------------------

            Params rampDefaults()
            {
                return {{"size_x", 26.0},    {"size_y", 14.0},       {"storey_height", 2.8}, {"slab", 0.3},
                        {"ramp_width", 3.0}, {"ramp_length", 10.0},  {"pillar", 0.4},        {"pillar_spacing", 6.0},
                        {"cars", 4.0},       {"wall_thickness", 0.2}};
            }

            Box3 rampExtent(const Params &p)
            {
                requireRange(p, "ramp_width", 2.0, 6.0);
                requireRange(p, "ramp_length", 6.0, 40.0);
                requireRange(p, "pillar", 0.2, 1.0);
                requireRange(p, "pillar_spacing", 4.0, 20.0);
                requireRange(p, "cars", 0.0, 20.0);
                requireRange(p, "size_x", param(p, "ramp_length") + 8.0, 200.0);
                requireRange(p, "size_y", param(p, "ramp_width") + 8.0, 200.0);
                return storeyBox(p, 2);
            }

            /** A plate of thickness th whose top rises linearly from (x0, z0) to (x1, z1), y in [y0, y1]. */
            void slopedPlate(TriangleMesh &mesh, double x0, double x1, double y0, double y1, double z0, double z1,
                             double th)
            {
                const int b = (int)mesh.vertices.size();
                for (int k = 0; k < 8; ++k)
                {
                    const bool hiX = k & 1, hiY = k & 2, top = k & 4;
                    const double zt = hiX ? z1 : z0;
                    mesh.vertices.emplace_back(hiX ? x1 : x0, hiY ? y1 : y0, top ? zt : zt - th);
                }
                // The box's twelve triangles over corners indexed x + 2y + 4z.
                const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                      {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
                for (const auto &tri : f)
                    mesh.triangles.emplace_back(b + tri[0], b + tri[1], b + tri[2]);
            }

            TriangleMesh rampBuild(const Params &p, Rng &rng)
            {
                const double W = param(p, "size_x"), D = param(p, "size_y"), H = param(p, "storey_height");
                const double S = param(p, "slab"), t = param(p, "wall_thickness"), rw = param(p, "ramp_width");
                const double L = param(p, "ramp_length"), pw = param(p, "pillar"), ps = param(p, "pillar_spacing");
                const double h = H + S;
                TriangleMesh mesh;
                shell(mesh, W, D, S, t, h + H);
                // The ramp along the +y wall from xs (floor) to xs + L (upper floor top); the upper
                // slab opens over it wherever the ramp comes within 2.0 m of the slab's underside.
                const double xs = -L / 2, y1 = D / 2 - t, y0 = y1 - rw;
                slopedPlate(mesh, xs, xs + L, y0, y1, 0.0, h, S);
                const double open = std::max(0.0, (H - 2.0) * L / h);
                addSlabWithHole(mesh, -W / 2, -D / 2, W / 2, D / 2, H, h, xs + open, y0 - 0.1, xs + L, y1);
                // A kerb along the ramp's open side on the upper level keeps the opening a well.
                addWall(mesh, 0, y0 - 0.1 - t / 2, xs + open, xs + L - 2.5, t, h, h + 1.0, {});
                for (int level = 0; level < 2; ++level)
                {
                    const double z = level * h;
                    // Pillars on a grid (seeded offset), none on the ramp, near the start or the car bays.
                    const double ox = rng.uniform(-0.5, 0.5) * ps;
                    for (double x = -W / 2 + ps / 2 + std::abs(ox); x < W / 2 - 1.0; x += ps)
                        for (double y = -D / 2 + ps / 2; y < D / 2 - 1.0; y += ps)
                        {
                            if (y + pw > y0 - 1.0 || (std::abs(x) < 2.0 && std::abs(y) < 2.0))
                                continue;
                            mesh.addBox({x - pw / 2, y - pw / 2, z}, {x + pw / 2, y + pw / 2, z + H});
                        }
                    // Parked cars (1.8 x 4.2 x 1.5 m) nose-in along the -y wall.
                    const int cars = (int)std::lround(param(p, "cars"));
                    for (int c = 0; c < cars; ++c)
                    {
                        const double cx = rng.uniform(-W / 2 + 1.5, W / 2 - 3.3);
                        if (std::abs(cx + 0.9) < 3.0)
                            continue;  // keep the middle open
                        mesh.addBox({cx, -D / 2 + t + 0.3, z}, {cx + 1.8, -D / 2 + t + 4.5, z + 1.5});
                    }
                }
                return mesh;
            }
        }  // namespace

        const Generator &threeStoreyGenerator()
        {
            static const Generator g{"three_storey", &storeyDefaults, &storeyExtent, &storeyBuild};
            return g;
        }

        const Generator &atriumGenerator()
        {
            static const Generator g{"atrium", &atriumDefaults, &atriumExtent, &atriumBuild};
            return g;
        }

        const Generator &rampGenerator()
        {
            static const Generator g{"ramp", &rampDefaults, &rampExtent, &rampBuild};
            return g;
        }
    }  // namespace procedural
}  // namespace ompl_scope
