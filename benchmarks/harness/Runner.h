/* ompl_scope harness: runs jobs in child processes, J at a time, with a progress bar. */
#pragma once

#include "harness/Study.h"

#include <functional>
#include <string>
#include <vector>

namespace ompl_scope
{
    namespace harness
    {
        /** \brief Outcome of a batch. */
        struct BatchResult
        {
            /** \brief Runs that left a record. */
            std::size_t finished{0};
            /** \brief Runs that crashed or failed (no record; a crash record instead). */
            std::vector<std::string> failed;
            /** \brief True when SIGINT/SIGTERM stopped the batch early. */
            bool interrupted{false};
        };

        /** \brief Cores this process may use: its CPU affinity mask, and no more than
            SLURM_CPUS_PER_TASK when that is set (0 when unknown). */
        unsigned availableCores();

        /** \brief Perception threads per child when jobs run at once on cores: the cores shared
            out, at least one (cores may be 0, "unknown", as std::thread::hardware_concurrency()
            is allowed to say). */
        unsigned threadsPerRun(unsigned cores, int jobs);

        /** \brief Runs each job as "self --run-one ..." (stdout and stderr into <dir>/child.log), at
            most jobs at a time. A child that exits without a record counts as failed, leaves a
            crash record (writeCrashRecord) and does not stop the others. onFinished(job) runs in this process after each finished run (the log
            re-assembly). SIGINT/SIGTERM: no new runs start, running ones get SIGINT, and the batch
            returns once they are gone. Progress (finished / total, failures, ETA) goes to stderr. */
        BatchResult runBatch(const std::string &self, const std::vector<Job> &todo, std::size_t alreadyDone, int jobs,
                             const std::string &maps, double runTimeout,
                             const std::function<void(const Job &)> &onFinished);
    }  // namespace harness
}  // namespace ompl_scope
