/* ompl_scope fuzzing: loadProblem on arbitrary bytes. Relative scene paths resolve against
   $OMPL_SCOPE_MAPS (run_fuzzers.sh points it at the shared maps when they are there). */
#include "FuzzSupport.h"
#include "FuzzTargets.h"

#include "ompl_scope/world/Problem.h"

namespace ompl_scope
{
    namespace fuzz
    {
        namespace problem
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size)
            {
                TempInput in(data, size, ".yaml");
                return underContract([&] { loadProblem(in.path()); });
            }
        }  // namespace problem
    }      // namespace fuzz
}  // namespace ompl_scope

OMPL_SCOPE_FUZZ_ENTRY(ompl_scope::fuzz::problem)
