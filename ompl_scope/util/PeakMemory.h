/* ompl_scope: the process's peak resident memory. */
#pragma once

#include <sys/resource.h>

namespace ompl_scope
{
    /** \brief Peak resident set size of this process so far (MB; Linux reports ru_maxrss in kB). */
    inline double peakRssMb()
    {
        rusage ru{};
        getrusage(RUSAGE_SELF, &ru);
        return ru.ru_maxrss / 1024.0;
    }
}  // namespace ompl_scope
