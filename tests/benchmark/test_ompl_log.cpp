/* The harness's OMPL log model: it must reproduce what Benchmark writes, byte for byte, and its
   study bookkeeping (shards, planner labels) must partition the runs exactly. */
#include "harness/OmplLog.h"
#include "harness/Runner.h"
#include "harness/Study.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <sstream>

using namespace ompl_scope::harness;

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
        "exploration_time REAL\n"
        "solved BOOLEAN\n"
        "time REAL\n"
        "2 runs\n"
        "20.5; 1; 3.25; \n"
        "; 0; 4; \n"
        "3 progress properties for each run\n"
        "coverage REAL\n"
        "coverage_fraction REAL\n"
        "time REAL\n"
        "2 runs\n"
        "1,0.1,0,;2,0.2,1,;\n"
        "\n"
        ".\n";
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
    EXPECT_EQ(p.runs[0].at("exploration_time REAL"), "20.5");
    EXPECT_EQ(p.runs[1].count("exploration_time REAL"), 0u);  // empty = missing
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
    EXPECT_TRUE(sqlSafeName("planning_ms_p95"));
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
