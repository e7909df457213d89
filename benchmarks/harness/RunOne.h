/* ompl_scope harness: one run of one planner on one problem through ompl::tools::Benchmark. */
#pragma once

#include "harness/Study.h"

#include <string>

namespace ompl_scope
{
    namespace harness
    {
        /** \brief Runs job in this process (the hidden --run-one mode of ompl_scope_benchmark):
            ompl::RNG::setSeed first, then one ompl::tools::Benchmark run (runCount 1, simplify
            off) whose post-run event adds the exploration metrics as SQL-safe run properties and
            writes the explore outputs into job.dir. Benchmark's own log of that run, with the
            progress replaced by coverage over simulated time, becomes the run's record (written
            last, atomically). runTimeout is the wall-clock guard (Benchmark's maxTime). */
        void runOne(const Job &job, const std::string &maps, double runTimeout);

        /** \brief Arguments that make ompl_scope_benchmark --run-one execute job. */
        std::vector<std::string> runOneArgs(const Job &job, const std::string &maps, double runTimeout);
        /** \brief Inverse of runOneArgs (argv after "--run-one"). */
        Job parseRunOneArgs(const std::vector<std::string> &args, std::string &maps, double &runTimeout);
    }  // namespace harness
}  // namespace ompl_scope
