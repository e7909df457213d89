/* ompl_scope harness: per-problem OMPL logs assembled from finished runs' records, and what is made
   from them (results.db, table, figures). */
#pragma once

#include "harness/OmplLog.h"
#include "harness/Study.h"

#include <string>
#include <vector>

namespace ompl_scope
{
    namespace harness
    {
        /** \brief A finished run found on disk. */
        struct RecordRef
        {
            /** \brief Problem (folder name). */
            std::string problem;
            /** \brief Planner label (folder name). */
            std::string label;
            /** \brief Run index. */
            int run{0};
            /** \brief Run folder. */
            std::string dir;
            /** \brief The record file: recordPath(dir), or crashRecordPath(dir) for a crashed run. */
            std::string file;
            /** \brief True for a crashed run's record. */
            bool crashed{false};
        };

        /** \brief The record a run whose process died leaves instead of recordPath(dir) (so that
            --resume runs it again). */
        std::string crashRecordPath(const std::string &dir);

        /** \brief Writes crashRecordPath(job.dir): the run with OMPL's crash status
            (ompl::base::PlannerStatus::CRASH), not solved, the wall time until it died, its index,
            seed and why (terminated_by), every other property missing. */
        void writeCrashRecord(const Job &job, const std::string &why, double wallSeconds);

        /** \brief Progress property names of a record (the first is the simulated time). The
            assembled log adds coverage_observable_fraction when the problem's observable volume is
            known. */
        const std::vector<std::string> &progressNames();

        /** \brief Every record under <out>/runs (sorted by problem, label, run); a finished run's
            record wins over a crash record in the same folder. */
        std::vector<RecordRef> findRecords(const std::string &out);

        /** \brief The log of one problem from its records (all of one problem): header and planner
            settings from the records Benchmark wrote (a crash record's only when nothing else is
            there), planners sorted by label, runs by index. Progress is put on one grid for all
            runs: every whole simulated second up to the longest run's end, a run that ended
            earlier holding its final values. With an "oracle" record, the experiment gets
            oracle_exploration_time_s (when it completed) and observable_volume_m3, every run
            exploration_time_over_oracle and final_coverage_observable_fraction, every progress
            sample coverage_observable_fraction. */
        OmplLog assembleLog(const std::vector<RecordRef> &records);

        /** \brief Writes <out>/<problem>.log atomically for every problem of records; returns the
            paths. */
        std::vector<std::string> writeLogs(const std::string &out, const std::vector<RecordRef> &records);

        /** \brief Runs /usr/bin/ompl_benchmark_statistics on logs into <out>/results.db (through a
            temporary name); returns its exit code and puts its output into output. */
        int buildDatabase(const std::string &out, const std::vector<std::string> &logs, std::string &output);

        /** \brief Runs analysis/table.py and (when figures) analysis/figures.py on results.db. */
        int buildReports(const std::string &out, bool figures, std::string &output);

        /** \brief Runs a command (argv), returns its exit code; stdout+stderr go into output. */
        int runCommand(const std::vector<std::string> &argv, std::string &output);
    }  // namespace harness
}  // namespace ompl_scope
