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
        };

        /** \brief Every record under <out>/runs (sorted by problem, label, run). */
        std::vector<RecordRef> findRecords(const std::string &out);

        /** \brief The log of one problem from its records (all of one problem): header and planner
            settings from the records Benchmark wrote, planners sorted by label, runs by index,
            t_over_oracle added to every run and t_oracle to the experiment when an "oracle"
            record is among them. */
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
