/* ompl_scope fuzzing: loadStl on arbitrary bytes (binary and ASCII STL). */
#include "FuzzSupport.h"
#include "FuzzTargets.h"

#include "ompl_scope/world/Loaders.h"

namespace ompl_scope
{
    namespace fuzz
    {
        namespace stl
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size)
            {
                TempInput in(data, size, ".stl");
                return underContract([&] { loadStl(in.path()); });
            }
        }  // namespace stl
    }      // namespace fuzz
}  // namespace ompl_scope

OMPL_SCOPE_FUZZ_ENTRY(ompl_scope::fuzz::stl)
