/* The harness's OMPL log model: it must reproduce what Benchmark writes, byte for byte, and its
   study bookkeeping (shards, planner labels) must partition the runs exactly. */
#include "harness/Assemble.h"
#include "harness/OmplLog.h"
#include "harness/Runner.h"
#include "harness/Study.h"

#include <gtest/gtest.h>

#include <ompl/base/PlannerStatus.h>
#include <cstdlib>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

using namespace ompl_scope::harness;
namespace fs = std::filesystem;

namespace
{
    // Shaped like Benchmark::saveResultsToStream's output (OMPL 1.5.2, Debian's empty version).
    const char *kLog =
        "OMPL version \n"
        "Experiment office\n"
        "1 experiment properties\n"
        "deterministic BOOLEAN = 1\n"
        "Running on vm\n"
        "Starting at 2026-12-14 17:22:13\n"
        "<<<|\n"
        "Properties of the state space\n"
        "  - dimension: 4\n"
        "|>>>\n"
        "<<<|\n"
        "Architecture: x86_64\n"
        "|>>>\n"
        "7 is the random seed\n"
        "1000 seconds per run\n"
        "16384 MB per run\n"
        "1 runs per planner\n"
        "12.5 seconds spent to collect the data\n"
        "1 enum type\n"
        "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|Approximate solution|Exact solution|Crash|Unknown status\n"
        "1 planners\n"
        "geometric_scope\n"
        "2 common properties\n"
        "replan_before_end = 0.5\n"
        "replan_period = 0.5\n"
        "3 properties for each run\n"
        "exploration_time_s REAL\n"
        "solved BOOLEAN\n"
        "time REAL\n"
        "2 runs\n"
        "20.5; 1; 3.25; \n"
        "; 0; 4; \n"
        "3 progress properties for each run\n"
        "coverage_m3 REAL\n"
        "coverage_task_box_fraction REAL\n"
        "time REAL\n"
        "2 runs\n"
        "1,0.1,0,;2,0.2,1,;\n"
        "\n"
        ".\n";

    /** A record of one finished run as RunOne leaves it: progress on whole seconds up to its end,
        then its final state at the end. */
    OmplLog record(const std::string &label, int run, double end, double finalCoverage)
    {
        std::istringstream in(kLog);
        OmplLog log = parseLog(in);
        log.experiment = "grid";
        LogPlanner &p = log.planners.at(0);
        p.name = "geometric_" + label;
        p.runs = {{{"exploration_time_s REAL", std::to_string(end)},
                   {"run_index INTEGER", std::to_string(run)},
                   {"status ENUM", "6"}}};
        p.progressNames = progressNames();
        std::vector<std::vector<std::string>> samples;
        for (int k = 0; k < end - 1e-6; ++k)
            samples.push_back({std::to_string(k), std::to_string(10.0 * k), "0", "0", "0", "5"});
        samples.push_back({std::to_string(end), std::to_string(finalCoverage), "0", "0", "0", "0"});
        p.progress = {samples};
        return log;
    }

    RecordRef put(const std::string &root, const OmplLog &log, const std::string &label, int run)
    {
        RecordRef r{"grid", label, run, runDir(root, "grid", label, run)};
        fs::create_directories(r.dir);
        r.file = recordPath(r.dir);
        std::ofstream o(r.file);
        writeLog(o, log);
        return r;
    }
}  // namespace

TEST(OmplLog, RoundTripIsExact)
{
    std::istringstream in(kLog);
    const OmplLog log = parseLog(in);
    ASSERT_EQ(log.planners.size(), 1u);
    const LogPlanner &p = log.planners[0];
    EXPECT_EQ(log.experiment, "office");
    EXPECT_EQ(p.name, "geometric_scope");
    ASSERT_EQ(p.runs.size(), 2u);
    EXPECT_EQ(p.runs[0].at("exploration_time_s REAL"), "20.5");
    EXPECT_EQ(p.runs[1].count("exploration_time_s REAL"), 0u);  // empty = missing
    ASSERT_EQ(p.progress.size(), 2u);
    EXPECT_EQ(p.progress[0].size(), 2u);
    EXPECT_EQ(p.progress[0][1][1], "0.2");
    EXPECT_TRUE(p.progress[1].empty());
    std::ostringstream out;
    writeLog(out, log);
    EXPECT_EQ(out.str(), kLog);
}

TEST(OmplLog, RejectsTruncatedLogs)
{
    std::string s = kLog;
    s = s.substr(0, s.size() - 2);  // no final "."
    std::istringstream in(s);
    EXPECT_THROW(parseLog(in), std::runtime_error);
    std::string bad = kLog;
    bad.replace(bad.find("20.5; 1; 3.25; "), 15, "20.5; 1; ");  // a value short
    std::istringstream in2(bad);
    EXPECT_THROW(parseLog(in2), std::runtime_error);
}

TEST(OmplLog, SqlSafeNames)
{
    EXPECT_TRUE(sqlSafeName("planning_time_p95_ms"));
    EXPECT_FALSE(sqlSafeName("planning-ms"));
    EXPECT_FALSE(sqlSafeName("planning.ms"));
    EXPECT_FALSE(sqlSafeName("index"));
    EXPECT_FALSE(sqlSafeName("9lives"));
    EXPECT_EQ(sqlName("A*-search.step"), "a__search_step");
    EXPECT_TRUE(sqlSafeName(sqlName("Trajectory Stage")));
}

TEST(Study, ShardsPartitionTheRuns)
{
    std::vector<Job> all;
    for (int i = 0; i < 11; ++i)
    {
        Job j;
        j.run = i;
        all.push_back(j);
    }
    std::multiset<int> seen;
    for (int s = 1; s <= 3; ++s)
        for (const auto &j : shard(all, s, 3))
            seen.insert(j.run);
    EXPECT_EQ(seen.size(), all.size());
    for (int i = 0; i < 11; ++i)
        EXPECT_EQ(seen.count(i), 1u);
    EXPECT_EQ(shard(all, 1, 1).size(), all.size());
}

TEST(Study, PlannerLabels)
{
    const auto p = parsePlanners("scope,scope_wo_pir=scope,fuel");
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(p[1].label, "scope_wo_pir");
    EXPECT_EQ(p[1].base, "scope");
    EXPECT_THROW(parsePlanners("scope,scope"), std::runtime_error);
    EXPECT_THROW(parsePlanners("Bad-Name"), std::runtime_error);
    int i = 0, n = 0;
    parseShard("2/3", i, n);
    EXPECT_EQ(i, 2);
    EXPECT_EQ(n, 3);
    EXPECT_THROW(parseShard("4/3", i, n), std::runtime_error);
}

TEST(Runner, ThreadsPerRunShareTheCores)
{
    EXPECT_EQ(threadsPerRun(2, 2), 1u);  // two cores, --jobs 2: one core per run
    EXPECT_EQ(threadsPerRun(2, 1), 2u);
    EXPECT_EQ(threadsPerRun(8, 3), 2u);  // rounded down: never more threads than cores
    EXPECT_EQ(threadsPerRun(2, 4), 1u);  // more runs than cores: still one each
    EXPECT_EQ(threadsPerRun(0, 2), 1u);  // core count unknown
    EXPECT_EQ(threadsPerRun(4, 0), 4u);  // jobs below 1 count as 1
}

TEST(Runner, AvailableCoresAreCappedBySlurmCpusPerTask)
{
    const char *was = std::getenv("SLURM_CPUS_PER_TASK");
    const std::string saved = was ? was : "";
    unsetenv("SLURM_CPUS_PER_TASK");
    const unsigned mine = availableCores();  // the affinity mask's cores
    EXPECT_GE(mine, 1u);
    setenv("SLURM_CPUS_PER_TASK", "1", 1);
    EXPECT_EQ(availableCores(), 1u);
    setenv("SLURM_CPUS_PER_TASK", "100000", 1);  // more than the mask: the mask
    EXPECT_EQ(availableCores(), mine);
    setenv("SLURM_CPUS_PER_TASK", "x", 1);  // not a count: ignored
    EXPECT_EQ(availableCores(), mine);
    if (was)
        setenv("SLURM_CPUS_PER_TASK", saved.c_str(), 1);
    else
        unsetenv("SLURM_CPUS_PER_TASK");
}

TEST(Assemble, ProgressOnOneGridAndFinishedRunsHoldTheirFinalValues)
{
    const std::string root = "/tmp/ompl_scope_test_assemble_" + std::to_string(getpid());
    fs::remove_all(root);
    std::vector<RecordRef> refs = {put(root, record("a", 0, 3.4, 31.0), "a", 0),
                                   put(root, record("a", 1, 5.0, 50.0), "a", 1),
                                   put(root, record("b", 0, 2.0, 20.0), "b", 0)};
    const OmplLog log = assembleLog(refs);
    ASSERT_EQ(log.planners.size(), 2u);
    EXPECT_EQ(log.versionLine.rfind("ompl_scope version ", 0), 0u);
    for (const auto &p : log.planners)
        for (const auto &samples : p.progress)
        {
            // t = 0, 1, ..., 5 (the longest run's end) for every run.
            ASSERT_EQ(samples.size(), 6u) << p.name;
            for (std::size_t k = 0; k < samples.size(); ++k)
                EXPECT_EQ(std::stod(samples[k].at(0)), (double)k) << p.name;
        }
    const auto &shortRun = log.planners[0].progress[0];
    EXPECT_EQ(std::stod(shortRun[3].at(1)), 30.0);  // a sample of the run itself
    EXPECT_EQ(std::stod(shortRun[4].at(1)), 31.0);  // its final coverage, held
    EXPECT_EQ(std::stod(shortRun[5].at(1)), 31.0);
    EXPECT_EQ(shortRun[5].at(5), "0");
    EXPECT_EQ(std::stod(log.planners[1].progress[0][2].at(1)), 20.0);  // ended on the grid: its final
    fs::remove_all(root);
}

TEST(Assemble, CrashedRunIsInTheLogWithOmplsCrashStatus)
{
    const std::string root = "/tmp/ompl_scope_test_crash_" + std::to_string(getpid());
    fs::remove_all(root);
    put(root, record("a", 0, 3.0, 30.0), "a", 0);
    Job job;
    job.problem = "grid";
    job.planner.label = "a";
    job.run = 1;
    job.seed = 2;
    job.dir = runDir(root, "grid", "a", 1);
    writeCrashRecord(job, "signal 9", 1.5);
    // Found as crashed; a finished record in the same folder would win.
    const auto refs = findRecords(root);
    ASSERT_EQ(refs.size(), 2u);
    EXPECT_FALSE(refs[0].crashed);
    EXPECT_TRUE(refs[1].crashed);
    EXPECT_EQ(refs[1].file, crashRecordPath(job.dir));
    const OmplLog log = assembleLog(refs);
    ASSERT_EQ(log.planners.size(), 1u);
    const LogPlanner &p = log.planners[0];
    EXPECT_EQ(log.planners[0].common.size(), 2u);  // the settings of the finished run's record
    ASSERT_EQ(p.runs.size(), 2u);
    EXPECT_EQ(p.runs[1].at("status ENUM"), std::to_string((int)ompl::base::PlannerStatus::CRASH));
    EXPECT_EQ(p.runs[1].at("solved BOOLEAN"), "0");
    EXPECT_EQ(p.runs[1].at("run_index INTEGER"), "1");
    EXPECT_EQ(p.runs[1].count("exploration_time_s REAL"), 0u);
    EXPECT_TRUE(p.progress.at(1).empty());
    // The log says what status 7 means, as Benchmark's does.
    ASSERT_FALSE(log.enums.empty());
    EXPECT_NE(log.enums[0].find("|Crash|"), std::string::npos);
    // And it imports: the status enum and the run are in the database.
    const std::string path = root + "/grid.log";
    {
        std::ofstream o(path);
        writeLog(o, log);
    }
    std::string out;
    ASSERT_EQ(runCommand({"/usr/bin/python3", "/usr/bin/ompl_benchmark_statistics", path, "-d", root + "/r.db"}, out),
              0)
        << out;
    out.clear();
    ASSERT_EQ(runCommand({"/usr/bin/sqlite3", root + "/r.db", "SELECT COUNT(*), SUM(status = 7) FROM runs"}, out), 0);
    EXPECT_EQ(out, "2|1\n");
    fs::remove_all(root);
}
