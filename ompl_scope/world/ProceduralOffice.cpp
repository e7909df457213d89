/* ompl_scope: the "office" generator: two corridors along x joined by a cross corridor, rooms of
   seeded widths on both sides with doors, seeded furniture (tables, shelves), floor and ceiling. */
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
            /** Slab thickness: at least two 0.1 m voxels so no ray leaks through floor or ceiling. */
            constexpr double kSlab = 0.3;

            /** Axis-aligned rectangle in the x-y plane. */
            struct Rect
            {
                double x0, y0, x1, y1;
                bool overlaps(const Rect &o, double gap) const
                {
                    return x0 < o.x1 + gap && o.x0 < x1 + gap && y0 < o.y1 + gap && o.y0 < y1 + gap;
                }
            };

            /** A room: its wall lines and the keep-out zones in front of its doors. */
            struct Room
            {
                double xl, xr, ylo, yhi;
                int doorSide;  // +1: corridor door in the wall at yhi, -1: at ylo
                std::vector<Rect> keepout;
            };

            Params defaults()
            {
                return {{"size_x", 20.0},        {"size_y", 20.0},        {"height", 3.0},
                        {"corridor_width", 2.2}, {"wall_thickness", 0.2}, {"door_width", 1.2},
                        {"room_min", 3.0},       {"room_max", 5.0},       {"furniture", 3.0}};
            }

            Box3 extent(const Params &p)
            {
                requireRange(p, "size_x", 8.0, 500.0);
                requireRange(p, "size_y", 10.0, 500.0);
                requireRange(p, "height", 2.4, 20.0);
                requireRange(p, "corridor_width", 1.4, 10.0);
                requireRange(p, "wall_thickness", 0.1, 1.0);
                requireRange(p, "room_min", 2.0, 50.0);
                requireRange(p, "room_max", param(p, "room_min"), 100.0);
                requireRange(p, "door_width", 1.0, param(p, "room_min") - param(p, "wall_thickness") - 0.6);
                requireRange(p, "furniture", 0.0, 10.0);
                double t = param(p, "wall_thickness"), cw = param(p, "corridor_width");
                double d = (param(p, "size_y") - t - 2 * cw) / 4;
                if (d < 2.5)
                    throw InputError("<api>", "size_y",
                                     "too small: four room rows of at least 2.5 m plus two corridors");
                if ((param(p, "size_x") - t - cw) / 2 < param(p, "room_min"))
                    throw InputError("<api>", "size_x", "too small: each half must hold at least one room of room_min");
                double hx = param(p, "size_x") / 2, hy = param(p, "size_y") / 2;
                return Box3{{-hx, -hy, -kSlab}, {hx, hy, param(p, "height") + kSlab}};
            }

            /** Splits [a, b] into pieces of width in [lo, hi] (the last piece takes the rest). */
            std::vector<double> splitSpan(double a, double b, double lo, double hi, Rng &rng)
            {
                std::vector<double> cuts{a};
                double x = a;
                while (b - x > hi)
                {
                    double w = rng.uniform(lo, std::min(hi, b - x - lo));
                    x += w;
                    cuts.push_back(x);
                }
                cuts.push_back(b);
                return cuts;
            }

            /** Places tables and shelves in a room away from its doors and from each other. */
            void furnish(TriangleMesh &mesh, const Room &room, const Params &p, Rng &rng)
            {
                double t = param(p, "wall_thickness"), h = param(p, "height");
                Rect in{room.xl + t / 2, room.ylo + t / 2, room.xr - t / 2, room.yhi - t / 2};
                int n = (int)param(p, "furniture");
                if (n < 1)
                    return;
                n = rng.uniformInt(1, n);
                std::vector<Rect> placed;
                for (int k = 0; k < n; ++k)
                {
                    bool shelf = rng.chance(0.4);
                    for (int attempt = 0; attempt < 20; ++attempt)
                    {
                        Rect r;
                        double top;
                        if (shelf)
                        {
                            // Against the wall opposite the door, where it blocks no passage.
                            double l = rng.uniform(1.0, std::max(1.0, std::min(2.0, in.x1 - in.x0 - 0.4)));
                            double x = rng.uniform(in.x0, in.x1 - l);
                            r = room.doorSide > 0 ? Rect{x, in.y0, x + l, in.y0 + 0.4} :
                                                    Rect{x, in.y1 - 0.4, x + l, in.y1};
                            top = std::min(1.9, h - 0.5);
                        }
                        else
                        {
                            double l = rng.uniform(1.2, 1.8), w = rng.uniform(0.7, 0.9);
                            if (rng.chance(0.5))
                                std::swap(l, w);
                            double cx = rng.uniform(in.x0 + 0.5 + l / 2, in.x1 - 0.5 - l / 2);
                            double cy = rng.uniform(in.y0 + 0.5 + w / 2, in.y1 - 0.5 - w / 2);
                            r = Rect{cx - l / 2, cy - w / 2, cx + l / 2, cy + w / 2};
                            top = 0.75;
                        }
                        if (r.x0 < in.x0 || r.x1 > in.x1 || r.y0 < in.y0 || r.y1 > in.y1)
                            continue;
                        bool ok = true;
                        for (const Rect &o : room.keepout)
                            ok = ok && !r.overlaps(o, 0.0);
                        for (const Rect &o : placed)
                            ok = ok && !r.overlaps(o, 0.6);  // leave a passage between pieces
                        if (!ok)
                            continue;
                        placed.push_back(r);
                        mesh.addBox({r.x0, r.y0, 0.0}, {r.x1, r.y1, top});
                        break;
                    }
                }
            }

            TriangleMesh build(const Params &p, Rng &rng)
            {
                double W = param(p, "size_x"), D = param(p, "size_y"), H = param(p, "height");
                double cw = param(p, "corridor_width"), t = param(p, "wall_thickness"), dw = param(p, "door_width");
                double doorTop = std::min(2.2, H - 0.3);
                double xo = W / 2 - t / 2, yo = D / 2 - t / 2;  // outer wall centre lines
                double d = (2 * yo - 2 * cw) / 4;
                double L0 = -yo, L1 = L0 + d, L2 = L1 + cw, L4 = -L2, L5 = -L1, L6 = yo;
                TriangleMesh mesh;
                mesh.addBox({-W / 2, -D / 2, -kSlab}, {W / 2, D / 2, 0.0});
                mesh.addBox({-W / 2, -D / 2, H}, {W / 2, D / 2, H + kSlab});
                addWall(mesh, 0, L0, -W / 2, W / 2, t, 0, H, {});
                addWall(mesh, 0, L6, -W / 2, W / 2, t, 0, H, {});
                addWall(mesh, 1, -xo, -D / 2, D / 2, t, 0, H, {});
                addWall(mesh, 1, xo, -D / 2, D / 2, t, 0, H, {});

                // Room rows: (low line, high line, door side, x segments between wall lines).
                struct Band
                {
                    double ylo, yhi;
                    int side;
                    std::vector<std::pair<double, double>> segs;
                };
                std::vector<std::pair<double, double>> full{{-xo, xo}}, halves{{-xo, -cw / 2}, {cw / 2, xo}};
                std::vector<Band> bands{
                    {L0, L1, +1, full}, {L2, 0.0, -1, halves}, {0.0, L4, +1, halves}, {L5, L6, -1, full}};
                std::map<double, std::vector<Opening>> doorsOnLine;  // corridor-side wall line -> doors
                std::vector<Opening> crossDoors[2];                  // doors in the cross-corridor walls
                std::vector<Room> rooms;
                double ymargin = t / 2 + 0.3 + dw / 2;
                for (const Band &band : bands)
                    for (const auto &seg : band.segs)
                    {
                        std::vector<double> cuts =
                            splitSpan(seg.first, seg.second, param(p, "room_min"), param(p, "room_max"), rng);
                        size_t first = rooms.size();
                        for (size_t i = 0; i + 1 < cuts.size(); ++i)
                        {
                            Room r{cuts[i], cuts[i + 1], band.ylo, band.yhi, band.side, {}};
                            double m = t / 2 + 0.2 + dw / 2;
                            double c = rng.uniform(r.xl + m, r.xr - m);
                            double yd = band.side > 0 ? band.yhi : band.ylo;
                            doorsOnLine[yd].push_back({c - dw / 2, c + dw / 2, doorTop});
                            r.keepout.push_back(band.side > 0 ? Rect{c - dw / 2 - 0.3, yd - 1.3, c + dw / 2 + 0.3, yd} :
                                                                Rect{c - dw / 2 - 0.3, yd, c + dw / 2 + 0.3, yd + 1.3});
                            rooms.push_back(r);
                        }
                        // Partitions between neighbouring rooms, some with a connecting door (loops).
                        for (size_t i = first; i + 1 < rooms.size(); ++i)
                        {
                            Room &a = rooms[i], &b = rooms[i + 1];
                            std::vector<Opening> doors;
                            if (rng.chance(0.3))
                            {
                                double c = rng.uniform(band.ylo + ymargin, band.yhi - ymargin);
                                doors.push_back({c - dw / 2, c + dw / 2, doorTop});
                                a.keepout.push_back({a.xr - 1.3, c - dw / 2 - 0.3, a.xr, c + dw / 2 + 0.3});
                                b.keepout.push_back({b.xl, c - dw / 2 - 0.3, b.xl + 1.3, c + dw / 2 + 0.3});
                            }
                            addWall(mesh, 1, a.xr, band.ylo, band.yhi, t, 0, H, doors);
                        }
                        // The room next to the cross corridor may also open onto it.
                        bool left = seg.second < 0;
                        if (seg.first != -xo || seg.second != xo)
                        {
                            Room &r = left ? rooms.back() : rooms[first];
                            if (rng.chance(0.5))
                            {
                                double c = rng.uniform(band.ylo + ymargin, band.yhi - ymargin);
                                crossDoors[left ? 0 : 1].push_back({c - dw / 2, c + dw / 2, doorTop});
                                double x = left ? r.xr : r.xl;
                                r.keepout.push_back(left ? Rect{x - 1.3, c - dw / 2 - 0.3, x, c + dw / 2 + 0.3} :
                                                           Rect{x, c - dw / 2 - 0.3, x + 1.3, c + dw / 2 + 0.3});
                            }
                        }
                    }
                // Corridor walls along x; the cross corridor interrupts the inner ones.
                addWall(mesh, 0, L1, -xo, xo, t, 0, H, doorsOnLine[L1]);
                addWall(mesh, 0, L5, -xo, xo, t, 0, H, doorsOnLine[L5]);
                for (double y : {L2, 0.0, L4})
                {
                    addWall(mesh, 0, y, -xo, -cw / 2 + t / 2, t, 0, H, doorsOnLine[y]);
                    addWall(mesh, 0, y, cw / 2 - t / 2, xo, t, 0, H, doorsOnLine[y]);
                }
                addWall(mesh, 1, -cw / 2, L2 - t / 2, L4 + t / 2, t, 0, H, crossDoors[0]);
                addWall(mesh, 1, cw / 2, L2 - t / 2, L4 + t / 2, t, 0, H, crossDoors[1]);
                for (const Room &r : rooms)
                    furnish(mesh, r, p, rng);
                return mesh;
            }
        }  // namespace

        const Generator &officeGenerator()
        {
            static const Generator g{"office", &defaults, &extent, &build};
            return g;
        }
    }  // namespace procedural
}  // namespace ompl_scope
