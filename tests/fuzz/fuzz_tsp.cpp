/* ompl_scope fuzzing: the TSPLIB reader on arbitrary bytes, in memory (parseTsplib). */
#include "FuzzSupport.h"
#include "FuzzTargets.h"

#include "ompl_scope/tsp/Tsplib.h"

#include <sstream>

namespace ompl_scope
{
    namespace fuzz
    {
        namespace tsp
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size)
            {
                std::istringstream in(std::string(reinterpret_cast<const char *>(data), size));
                return underContract([&] { ompl_scope::tsp::parseTsplib(in, "<fuzz input>"); });
            }
        }  // namespace tsp
    }      // namespace fuzz
}  // namespace ompl_scope

OMPL_SCOPE_FUZZ_ENTRY(ompl_scope::fuzz::tsp)
