/* ompl_scope fuzzing: the fuzz targets, one namespace each (named as tests/fuzz/seeds/<target>). */
#pragma once

#include <cstddef>
#include <cstdint>

namespace ompl_scope
{
    namespace fuzz
    {
        /** \brief loadStl (binary and ASCII STL). */
        namespace stl
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size);
        }
        /** \brief loadPcd (DATA ascii and binary). */
        namespace pcd
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size);
        }
        /** \brief loadOctomap as .bt and as .ot, then buildScene on a small problem over it. */
        namespace octomap
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size);
        }
        /** \brief loadProblem (problem YAML). */
        namespace problem
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size);
        }
        /** \brief tsp::parseTsplib (TSPLIB text, in memory). */
        namespace tsp
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size);
        }
    }  // namespace fuzz
}  // namespace ompl_scope
