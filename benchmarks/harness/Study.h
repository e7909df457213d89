/* ompl_scope harness: a study as a list of runs, its options, and where each run's files live. */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ompl_scope
{
    namespace harness
    {
        /** \brief A planner column of a study: a label (what the log and tables call it) and the
            registered planner it allocates ("scope_wo_pir=scope" makes an ablation column). */
        struct PlannerSpec
        {
            /** \brief Label (SQL-safe word). */
            std::string label;
            /** \brief Registered planner name. */
            std::string base;
            /** \brief "key=value" parameters for this label (from --param label.key=value). */
            std::vector<std::string> params;
        };

        /** \brief Options of a study (the command line). */
        struct StudyOptions
        {
            /** \brief Problem files. */
            std::vector<std::string> problems;
            /** \brief Planner columns. */
            std::vector<PlannerSpec> planners;
            /** \brief Runs per planner. */
            int runs{1};
            /** \brief Seed of run 0; run i uses seed + i, the same for every planner. */
            std::uint32_t seed{1};
            /** \brief Parallel child processes. */
            int jobs{1};
            /** \brief Shard i of n (1-based); 1/1 runs everything. */
            int shardIndex{1}, shardCount{1};
            /** \brief Simulated-time limit (s); <= 0 takes each problem's. */
            double timeLimit{0};
            /** \brief Maps folder. */
            std::string maps;
            /** \brief Output folder. */
            std::string out;
            /** \brief Charge measured planning time to the sim clock (off: the fixed charge). */
            bool wallClock{false};
            /** \brief Skip runs whose record exists. */
            bool resume{false};
            /** \brief Run the known-map oracle per problem (T_oracle). */
            bool oracle{true};
            /** \brief Folder caching oracle runs across studies (empty: none). */
            std::string oracleCache;
            /** \brief Write figures at the end. */
            bool figures{true};
            /** \brief Write each run's replay.html. */
            bool replay{true};
            /** \brief Wall-clock guard per run (s): Benchmark's maxTime. <= 0: derived from limit. */
            double runTimeout{0};
        };

        /** \brief One exploration run of the study. */
        struct Job
        {
            /** \brief Problem file. */
            std::string problemFile;
            /** \brief Problem name (log name). */
            std::string problem;
            /** \brief Planner column. */
            PlannerSpec planner;
            /** \brief Run index (0-based). */
            int run{0};
            /** \brief Seed of the run. */
            std::uint32_t seed{1};
            /** \brief Simulated-time limit (s; <= 0: the problem's). */
            double timeLimit{0};
            /** \brief Deterministic mode. */
            bool deterministic{true};
            /** \brief Run folder. */
            std::string dir;
            /** \brief Perception threads of the run (SimOptions::threads; no effect on results). */
            unsigned threads{1};
            /** \brief Write the run's replay.html. */
            bool replay{true};
        };

        /** \brief Name the study's problem file gets (its `name:`, else the stem). */
        std::string problemName(const std::string &file, const std::string &maps);

        /** \brief Every (problem, planner, run) of the study in a fixed order (problem-major,
            then run, then planner), before sharding. */
        std::vector<Job> enumerateJobs(const StudyOptions &o);
        /** \brief The jobs of shard i/n: every n-th job starting at i-1 (round robin, so that each
            shard gets a mix of planners and problems). */
        std::vector<Job> shard(const std::vector<Job> &all, int i, int n);
        /** \brief The oracle job of a problem (run 0, seed 1, the problem's own time limit). */
        Job oracleJob(const StudyOptions &o, const std::string &problemFile);

        /** \brief Run folder: <out>/runs/<problem>/<label>/<run>. */
        std::string runDir(const std::string &out, const std::string &problem, const std::string &label, int run);
        /** \brief The per-run record file (written last, atomically: it marks a finished run). */
        std::string recordPath(const std::string &dir);

        /** \brief Parses "label" or "label=base" lists ("a,b=c"). */
        std::vector<PlannerSpec> parsePlanners(const std::string &list);
        /** \brief Parses "i/n". */
        void parseShard(const std::string &s, int &i, int &n);
        /** \brief 64-bit FNV-1a of text, as 16 hex digits (stable cache keys). */
        std::string fnv1a(const std::string &text);
    }  // namespace harness
}  // namespace ompl_scope
