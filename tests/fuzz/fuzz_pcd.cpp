/* ompl_scope fuzzing: loadPcd on arbitrary bytes (PCD v0.7, DATA ascii and binary). */
#include "FuzzSupport.h"
#include "FuzzTargets.h"

#include "ompl_scope/world/Loaders.h"

namespace ompl_scope
{
    namespace fuzz
    {
        namespace pcd
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size)
            {
                TempInput in(data, size, ".pcd");
                return underContract([&] { loadPcd(in.path()); });
            }
        }  // namespace pcd
    }      // namespace fuzz
}  // namespace ompl_scope

OMPL_SCOPE_FUZZ_ENTRY(ompl_scope::fuzz::pcd)
