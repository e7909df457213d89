/* ompl_scope: the "maze" generator: a perfect grid maze carved by a seeded depth-first search,
   a few extra walls removed to make loops, floor and ceiling. */
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/detail/ProceduralDetail.h"

#include <cmath>

namespace ompl_scope
{
    namespace procedural
    {
        namespace
        {
            constexpr double kSlab = 0.3;

            Params defaults()
            {
                return {{"cells_x", 9.0},        {"cells_y", 9.0}, {"cell_size", 2.2},
                        {"wall_thickness", 0.2}, {"height", 3.0},  {"loops", 0.1}};
            }

            void requireInteger(const Params &p, const std::string &key)
            {
                if (std::floor(param(p, key)) != param(p, key))
                    throw InputError("<api>", key, "must be a whole number");
            }

            Box3 extent(const Params &p)
            {
                requireRange(p, "cells_x", 2, 200);
                requireRange(p, "cells_y", 2, 200);
                requireInteger(p, "cells_x");
                requireInteger(p, "cells_y");
                requireRange(p, "wall_thickness", 0.1, 1.0);
                requireRange(p, "cell_size", param(p, "wall_thickness") + 1.0, 20.0);
                requireRange(p, "height", 1.5, 20.0);
                requireRange(p, "loops", 0.0, 1.0);
                double t = param(p, "wall_thickness"), c = param(p, "cell_size");
                double hx = param(p, "cells_x") * c / 2 + t / 2, hy = param(p, "cells_y") * c / 2 + t / 2;
                return Box3{{-hx, -hy, -kSlab}, {hx, hy, param(p, "height") + kSlab}};
            }

            TriangleMesh build(const Params &p, Rng &rng)
            {
                const int nx = (int)param(p, "cells_x"), ny = (int)param(p, "cells_y");
                const double c = param(p, "cell_size"), t = param(p, "wall_thickness"), h = param(p, "height");
                // wallX[j * nx + i]: wall on line y = j below cell row j (j in [0, ny]); wallY[j * (nx+1) + i]:
                // wall on line x = i left of cell column i (i in [0, nx]).
                std::vector<char> wallX((size_t)nx * (ny + 1), 1), wallY((size_t)(nx + 1) * ny, 1);
                std::vector<char> seen((size_t)nx * ny, 0);
                const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
                auto removeBetween = [&](int i, int j, int d)
                {
                    if (d == 0)
                        wallY[(size_t)j * (nx + 1) + i + 1] = 0;
                    else if (d == 1)
                        wallY[(size_t)j * (nx + 1) + i] = 0;
                    else if (d == 2)
                        wallX[(size_t)(j + 1) * nx + i] = 0;
                    else
                        wallX[(size_t)j * nx + i] = 0;
                };
                // Iterative DFS from the centre cell (where problems put the start).
                std::vector<std::pair<int, int>> stack{{nx / 2, ny / 2}};
                seen[(size_t)(ny / 2) * nx + nx / 2] = 1;
                while (!stack.empty())
                {
                    auto [i, j] = stack.back();
                    int order[4] = {0, 1, 2, 3};
                    for (int k = 3; k > 0; --k)
                        std::swap(order[k], order[rng.uniformInt(0, k)]);
                    bool moved = false;
                    for (int d : order)
                    {
                        int a = i + dx[d], b = j + dy[d];
                        if (a < 0 || b < 0 || a >= nx || b >= ny || seen[(size_t)b * nx + a])
                            continue;
                        removeBetween(i, j, d);
                        seen[(size_t)b * nx + a] = 1;
                        stack.push_back({a, b});
                        moved = true;
                        break;
                    }
                    if (!moved)
                        stack.pop_back();
                }
                // Loops: knock out some interior walls that the DFS left standing.
                int loops = (int)std::lround(param(p, "loops") * nx * ny);
                for (int k = 0, attempts = 0; k < loops && attempts < 100 * (loops + 1); ++attempts)
                {
                    int i = rng.uniformInt(0, nx - 1), j = rng.uniformInt(0, ny - 1), d = rng.uniformInt(0, 3);
                    int a = i + dx[d], b = j + dy[d];
                    if (a < 0 || b < 0 || a >= nx || b >= ny)
                        continue;
                    char &w = d == 0 ? wallY[(size_t)j * (nx + 1) + i + 1] :
                              d == 1 ? wallY[(size_t)j * (nx + 1) + i] :
                              d == 2 ? wallX[(size_t)(j + 1) * nx + i] :
                                       wallX[(size_t)j * nx + i];
                    if (w)
                    {
                        w = 0;
                        ++k;
                    }
                }
                const double x0 = -nx * c / 2, y0 = -ny * c / 2;
                TriangleMesh mesh;
                mesh.addBox({x0 - t / 2, y0 - t / 2, -kSlab}, {-x0 + t / 2, -y0 + t / 2, 0.0});
                mesh.addBox({x0 - t / 2, y0 - t / 2, h}, {-x0 + t / 2, -y0 + t / 2, h + kSlab});
                // Runs of consecutive wall pieces become one box each; t/2 overhang closes the corners.
                for (int j = 0; j <= ny; ++j)
                    for (int i = 0; i < nx;)
                    {
                        if (!wallX[(size_t)j * nx + i])
                        {
                            ++i;
                            continue;
                        }
                        int e = i;
                        while (e < nx && wallX[(size_t)j * nx + e])
                            ++e;
                        double y = y0 + j * c;
                        mesh.addBox({x0 + i * c - t / 2, y - t / 2, 0.0}, {x0 + e * c + t / 2, y + t / 2, h});
                        i = e;
                    }
                for (int i = 0; i <= nx; ++i)
                    for (int j = 0; j < ny;)
                    {
                        if (!wallY[(size_t)j * (nx + 1) + i])
                        {
                            ++j;
                            continue;
                        }
                        int e = j;
                        while (e < ny && wallY[(size_t)e * (nx + 1) + i])
                            ++e;
                        double x = x0 + i * c;
                        mesh.addBox({x - t / 2, y0 + j * c - t / 2, 0.0}, {x + t / 2, y0 + e * c + t / 2, h});
                        j = e;
                    }
                return mesh;
            }
        }  // namespace

        const Generator &mazeGenerator()
        {
            static const Generator g{"maze", &defaults, &extent, &build};
            return g;
        }
    }  // namespace procedural
}  // namespace ompl_scope
