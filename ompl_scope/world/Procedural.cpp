/* ompl_scope: procedural scene generators: dispatch and shared wall/slab helpers. */
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/Problem.h"
#include "ompl_scope/world/detail/ProceduralDetail.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ompl_scope
{
    namespace procedural
    {
        namespace
        {
            const Generator *findGenerator(const std::string &name)
            {
                for (const Generator *g :
                     {&officeGenerator(), &mazeGenerator(), &tunnelGenerator(), &twoFloorGenerator(),
                      &threeStoreyGenerator(), &atriumGenerator(), &rampGenerator()})
                    if (name == g->name)
                        return g;
                return nullptr;
            }

            std::string boxText(const Box3 &b)
            {
                std::ostringstream s;
                s << "[" << b.min.x() << ", " << b.min.y() << ", " << b.min.z() << "] .. [" << b.max.x() << ", "
                  << b.max.y() << ", " << b.max.z() << "]";
                return s.str();
            }

            /** Defaults overridden by the user's values; a key the generator does not know is an error
                rather than silently ignored, so typos surface. */
            Params merge(const Generator &g, const Params &user)
            {
                Params p = g.defaults();
                for (const auto &kv : user)
                {
                    if (p.count(kv.first) == 0)
                    {
                        std::string keys;
                        for (const auto &d : p)
                            keys += (keys.empty() ? "" : ", ") + d.first;
                        throw InputError(
                            "<api>", kv.first,
                            std::string("unknown key for generator ") + g.name + " (expected one of " + keys + ")");
                    }
                    if (!std::isfinite(kv.second))
                        throw InputError("<api>", kv.first, "must be a finite number");
                    p[kv.first] = kv.second;
                }
                return p;
            }

            const Generator &require(const std::string &name)
            {
                const Generator *g = findGenerator(name);
                if (g == nullptr)
                    throw InputError("<api>", "generator",
                                     "unknown generator '" + name +
                                         "' (expected office, maze, tunnel, two_floor, three_storey, atrium or ramp)");
                return *g;
            }
        }  // namespace

        void addWall(TriangleMesh &mesh, int axis, double c, double a0, double a1, double t, double z0, double z1,
                     std::vector<Opening> openings)
        {
            std::sort(openings.begin(), openings.end(), [](const Opening &l, const Opening &r) { return l.a < r.a; });
            // Emits one box of the wall between along-wall coordinates [u0, u1] and heights [h0, h1].
            auto piece = [&](double u0, double u1, double h0, double h1)
            {
                if (u1 - u0 < 1e-9 || h1 - h0 < 1e-9)
                    return;
                if (axis == 0)
                    mesh.addBox({u0, c - t / 2, h0}, {u1, c + t / 2, h1});
                else
                    mesh.addBox({c - t / 2, u0, h0}, {c + t / 2, u1, h1});
            };
            double u = a0;
            for (const Opening &o : openings)
            {
                double a = std::max(o.a, a0), b = std::min(o.b, a1);
                if (b <= a)
                    continue;
                piece(u, a, z0, z1);
                piece(a, b, z0 + o.top, z1);  // lintel above the opening
                u = std::max(u, b);
            }
            piece(u, a1, z0, z1);
        }

        void addSlabWithHole(TriangleMesh &mesh, double x0, double y0, double x1, double y1, double z0, double z1,
                             double hx0, double hy0, double hx1, double hy1)
        {
            hx0 = std::max(hx0, x0);
            hy0 = std::max(hy0, y0);
            hx1 = std::min(hx1, x1);
            hy1 = std::min(hy1, y1);
            if (hx1 <= hx0 || hy1 <= hy0)
            {
                mesh.addBox({x0, y0, z0}, {x1, y1, z1});
                return;
            }
            auto box = [&](double ax, double ay, double bx, double by)
            {
                if (bx - ax > 1e-9 && by - ay > 1e-9)
                    mesh.addBox({ax, ay, z0}, {bx, by, z1});
            };
            box(x0, y0, x1, hy0);    // in front of the hole
            box(x0, hy1, x1, y1);    // behind it
            box(x0, hy0, hx0, hy1);  // left of it
            box(hx1, hy0, x1, hy1);  // right of it
        }

        Opening door(double a, double b, double dw, Rng &rng)
        {
            const double c = rng.uniform(a + 0.3 + dw / 2, b - 0.3 - dw / 2);
            return {c - dw / 2, c + dw / 2, 2.2};
        }

        double param(const Params &p, const std::string &key)
        {
            auto it = p.find(key);
            if (it == p.end())
                throw InputError("<api>", key, "internal: parameter without a default");
            return it->second;
        }

        void requireRange(const Params &p, const std::string &key, double lo, double hi)
        {
            double v = param(p, key);
            if (!(v >= lo && v <= hi))
            {
                std::ostringstream s;
                s << "must be in [" << lo << ", " << hi << "], got " << v;
                throw InputError("<api>", key, s.str());
            }
        }

        void requireInside(const Box3 &extent, const Box3 &bounds, const std::string &generator)
        {
            if (!bounds.contains(extent.min) || !bounds.contains(extent.max))
                throw InputError("<api>", "bounds",
                                 "the " + generator + " scene occupies " + boxText(extent) +
                                     ", which does not fit inside the bounds " + boxText(bounds) +
                                     " (enlarge map_bounds or shrink size_x/size_y)");
        }
    }  // namespace procedural

    std::map<std::string, double> generatorDefaults(const std::string &generator)
    {
        return procedural::require(generator).defaults();
    }

    Box3 generatorExtent(const std::string &generator, const std::map<std::string, double> &params)
    {
        const procedural::Generator &g = procedural::require(generator);
        return g.extent(procedural::merge(g, params));
    }

    TriangleMesh generateScene(const std::string &generator, std::uint32_t seed, const Box3 &bounds,
                               const std::map<std::string, double> &params)
    {
        const procedural::Generator &g = procedural::require(generator);
        procedural::Params p = procedural::merge(g, params);
        procedural::requireInside(g.extent(p), bounds, generator);
        procedural::Rng rng(seed);
        return g.build(p, rng);
    }
}  // namespace ompl_scope
