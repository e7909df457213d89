/* ompl_scope: internals shared by the procedural scene generators (not installed API). */
#pragma once

#include "ompl_scope/world/Grid.h"
#include "ompl_scope/world/Scene.h"

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace ompl_scope
{
    namespace procedural
    {
        /** \brief Generator settings by name. */
        using Params = std::map<std::string, double>;

        /** \brief Seeded random source with its own mappings, because std::uniform_*_distribution
            differ between standard libraries and scenes must be identical everywhere. */
        class Rng
        {
        public:
            /** \brief Generator seeded with seed. */
            explicit Rng(std::uint32_t seed) : engine_(seed) {}
            /** \brief Uniform in the open interval (0, 1). */
            double uniform01() { return ((double)engine_() + 0.5) / 4294967296.0; }
            /** \brief Uniform in (lo, hi). */
            double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
            /** \brief Uniform integer in [lo, hi] (lo <= hi). */
            int uniformInt(int lo, int hi) { return lo + (int)(engine_() % (std::uint32_t)(hi - lo + 1)); }
            /** \brief True with probability p. */
            bool chance(double p) { return uniform01() < p; }

        private:
            std::mt19937 engine_;
        };

        /** \brief An opening in a wall: [a, b] along the wall, open from the wall's foot up to top. */
        struct Opening
        {
            /** \brief Start along the wall (m). */
            double a;
            /** \brief End along the wall (m). */
            double b;
            /** \brief Height of the opening's top above the wall's foot (a lintel closes the rest). */
            double top;
        };

        /** \brief Appends a wall of thickness t centred on the line {axis-coordinate == c} (axis 0: the
            wall runs along x at y = c; axis 1: along y at x = c), spanning [a0, a1], z in [z0, z1],
            with the given openings cut out. */
        void addWall(TriangleMesh &mesh, int axis, double c, double a0, double a1, double t, double z0, double z1,
                     std::vector<Opening> openings);

        /** \brief Appends the rectangle [x0,x1]x[y0,y1]x[z0,z1] minus the hole [hx0,hx1]x[hy0,hy1]
            (clipped to the rectangle) as up to four boxes: a slab with a stairwell. */
        void addSlabWithHole(TriangleMesh &mesh, double x0, double y0, double x1, double y1, double z0, double z1,
                             double hx0, double hy0, double hx1, double hy1);

        /** \brief Door opening of width dw centred uniformly in [a, b] (kept 0.3 m from both ends),
            2.2 m high. */
        Opening door(double a, double b, double dw, Rng &rng);

        /** \brief Reads a parameter that merge() filled in. */
        double param(const Params &p, const std::string &key);

        /** \brief Throws InputError("<api>", key, ...) unless lo <= p[key] <= hi. */
        void requireRange(const Params &p, const std::string &key, double lo, double hi);

        /** \brief Throws InputError("<api>", "bounds", ...) unless extent lies inside bounds. */
        void requireInside(const Box3 &extent, const Box3 &bounds, const std::string &generator);

        /** \brief One generator: defaults, validation (ranges and fit in bounds), construction. */
        struct Generator
        {
            /** \brief Name as problem files spell it. */
            const char *name;
            /** \brief Default of every accepted parameter. */
            Params (*defaults)();
            /** \brief Checks merged parameters and returns the box the scene will occupy. */
            Box3 (*extent)(const Params &p);
            /** \brief Builds the mesh from merged, checked parameters. */
            TriangleMesh (*build)(const Params &p, Rng &rng);
        };

        /** \brief Generators defined in ProceduralOffice.cpp, ProceduralMaze.cpp, ProceduralTunnel.cpp,
            ProceduralTwoFloor.cpp and ProceduralStoreys.cpp. */
        const Generator &officeGenerator();
        /** \brief See officeGenerator(). */
        const Generator &mazeGenerator();
        /** \brief See officeGenerator(). */
        const Generator &tunnelGenerator();
        /** \brief See officeGenerator(). */
        const Generator &twoFloorGenerator();
        /** \brief See officeGenerator(). */
        const Generator &threeStoreyGenerator();
        /** \brief See officeGenerator(). */
        const Generator &atriumGenerator();
        /** \brief See officeGenerator(). */
        const Generator &rampGenerator();
    }  // namespace procedural
}  // namespace ompl_scope
