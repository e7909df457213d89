/* ompl_scope_benchmark end to end on a tiny maze: the logs it writes import into
   ompl_benchmark_statistics without a warning and the views query; a study split into shards and
   merged, and a study interrupted and resumed, give the same runs with the same values as the
   uninterrupted one (deterministic mode). */
#include "harness/Assemble.h"
#include "harness/OmplLog.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <thread>

namespace fs = std::filesystem;
using namespace ompl_scope::harness;

namespace
{
    const std::string kBin = std::string(OMPL_SCOPE_BINARY_DIR) + "/bin/ompl_scope_benchmark";
    const std::string kProblem = std::string(OMPL_SCOPE_SOURCE_DIR) + "/tests/data/bench_tiny.yaml";

    std::string root()
    {
        return "/tmp/ompl_scope_e2e_benchmark_" + std::to_string(getpid());
    }

    std::vector<std::string> study(const std::string &out, std::vector<std::string> extra = {})
    {
        std::vector<std::string> a = {
            kBin,     "--problems", kProblem,       "--planners",     "nearest_frontier,not_a_planner",
            "--runs", "3",          "--no-figures", "--oracle-cache", root() + "/oracle_cache",
            "--out",  out};
        a.insert(a.end(), extra.begin(), extra.end());
        return a;
    }

    int run(const std::vector<std::string> &argv, std::string *output = nullptr)
    {
        std::string o;
        const int rc = runCommand(argv, o);
        if (output)
            *output = o;
        if (rc != 0)
            std::cerr << o;
        return rc;
    }

    /** (planner, run index) -> the run's values that repeat in deterministic mode, + progress. */
    std::map<std::string, std::string> deterministicRuns(const std::string &logPath)
    {
        const OmplLog log = parseLogFile(logPath);
        std::map<std::string, std::string> out;
        for (const auto &p : log.planners)
            for (std::size_t i = 0; i < p.runs.size(); ++i)
            {
                std::string v;
                for (const auto &kv : p.runs[i])
                {
                    const std::string &k = kv.first;
                    const bool wall = k == "time REAL" || k == "memory REAL" || k == "wall_time_s REAL" ||
                                      k == "peak_rss_mb REAL" || k == "process_peak_rss_mb REAL" ||
                                      k.rfind("planning_time_", 0) == 0 || k.rfind("replan_time_", 0) == 0 ||
                                      k.rfind("cycle_time_", 0) == 0 || k.rfind("stage_", 0) == 0 ||
                                      k.rfind("perception_", 0) == 0;
                    if (!wall)
                        v += k + "=" + kv.second + ";";
                }
                for (const auto &s : p.progress.at(i))
                    for (std::size_t c = 0; c < s.size(); ++c)
                        if (p.progressNames.at(c) != "planning_time_so_far_s REAL")  // wall clock
                            v += s[c] + ",";
                out[p.name + "/" + p.runs[i].at("run_index INTEGER")] = v;
            }
        return out;
    }

    class BenchmarkE2E : public ::testing::Test
    {
    protected:
        static void SetUpTestSuite()
        {
            fs::remove_all(root());
            fs::create_directories(root());
            ASSERT_EQ(run(study(root() + "/full")), 0);
        }
        static void TearDownTestSuite() { fs::remove_all(root()); }
        static std::string fullLog() { return root() + "/full/bench_tiny.log"; }
    };
}  // namespace

TEST_F(BenchmarkE2E, LogImportsWithoutWarningAndViewsQuery)
{
    ASSERT_TRUE(fs::exists(fullLog()));
    ASSERT_TRUE(fs::exists(root() + "/full/results.db"));
    ASSERT_TRUE(fs::exists(root() + "/full/table.md"));
    ASSERT_TRUE(fs::exists(root() + "/full/table.csv"));
    // Import the log again on its own and look at everything the importer says.
    std::string out;
    const std::string db = root() + "/check.db";
    ASSERT_EQ(run({"/usr/bin/python3", "/usr/bin/ompl_benchmark_statistics", fullLog(), "-d", db}, &out), 0);
    EXPECT_EQ(out.find("arning"), std::string::npos) << out;
    EXPECT_EQ(out.find("rror"), std::string::npos) << out;
    const std::string q =
        "import sqlite3,sys\n"
        "c=sqlite3.connect(sys.argv[1])\n"
        "b=c.execute('SELECT * FROM bestPlannerConfigs').fetchall()\n"
        "e=c.execute('SELECT * FROM bestPlannerConfigsPerExperiment').fetchall()\n"
        "n=c.execute('SELECT COUNT(*) FROM runs').fetchone()[0]\n"
        "s=c.execute('SELECT COUNT(*) FROM runs WHERE solved=1').fetchone()[0]\n"
        "p=c.execute('SELECT COUNT(*) FROM progress').fetchone()[0]\n"
        "t=c.execute('SELECT oracle_exploration_time_s FROM experiments').fetchone()[0]\n"
        "r=c.execute('SELECT MIN(exploration_time_over_oracle) FROM runs').fetchone()[0]\n"
        "print(len(b),len(e),n,s,p>0,t>0,r>0)\n";
    ASSERT_EQ(run({"/usr/bin/python3", "-c", q, db}, &out), 0);
    // 2 planners (nearest_frontier, oracle) in the views; 3 + 1 runs, all completed.
    EXPECT_EQ(out, "2 2 4 4 True True True\n");
    // The planner that is not registered was skipped, the oracle's time is in the table.
    const OmplLog log = parseLogFile(fullLog());
    ASSERT_EQ(log.planners.size(), 2u);
    EXPECT_EQ(log.planners[0].name, "geometric_nearest_frontier");
    EXPECT_EQ(log.planners[1].name, "geometric_oracle");
    for (const auto &r : log.planners[0].runs)
        EXPECT_EQ(r.at("collisions INTEGER"), "0");
    std::string table;
    std::ifstream tf(root() + "/full/table.md");
    std::getline(tf, table, '\0');
    EXPECT_NE(table.find("T_oracle"), std::string::npos);
    EXPECT_NE(table.find("| nearest_frontier |"), std::string::npos);
}

TEST_F(BenchmarkE2E, AnalysisScriptsReadTheStudy)
{
    const std::string analysis = std::string(OMPL_SCOPE_SOURCE_DIR) + "/analysis/";
    const std::string db = root() + "/full/results.db";
    // A planner paired with itself: every difference is exactly zero over its 3 seeds.
    std::string out;
    ASSERT_EQ(
        run({"/usr/bin/python3", analysis + "paired.py", db + ":nearest_frontier", db + ":nearest_frontier"}, &out), 0);
    EXPECT_NE(out.find("| bench_tiny | " + db + ":nearest_frontier | 3 |"), std::string::npos) << out;
    EXPECT_NE(out.find("+0.0 ± 0.0 (3) |"), std::string::npos) << out;
    // A label that is not in the database: an error naming it, non-zero exit.
    EXPECT_NE(runCommand({"/usr/bin/python3", analysis + "paired.py", db + ":nearest_frontier", db + ":nope"}, out), 0);
    EXPECT_NE(out.find("no runs of planner 'nope'"), std::string::npos) << out;
    // The same runs twice in one run set (two databases of the same seeds): refused.
    EXPECT_NE(runCommand({"/usr/bin/python3", analysis + "paired.py", db + "," + db + ":nearest_frontier",
                          db + ":nearest_frontier"},
                         out),
              0);
    EXPECT_NE(out.find("in another database"), std::string::npos) << out;
    // stops.py on a run folder: one row, with the detour columns of the goals.csv it wrote.
    const std::string runDir = root() + "/full/runs/bench_tiny/nearest_frontier/0";
    ASSERT_EQ(run({"/usr/bin/python3", analysis + "stops.py", runDir}, &out), 0);
    EXPECT_NE(out.find("| " + runDir + " |"), std::string::npos) << out;
    EXPECT_EQ(out.find("| - | - | - |"), std::string::npos) << out;
    EXPECT_NE(out.find(" % | "), std::string::npos) << out;        // the share passed at speed,
    EXPECT_EQ(out.find("| - | - |\n"), std::string::npos) << out;  // and the stops by cause
    EXPECT_NE(out.find("| new goal off the velocity (median, deg) |"), std::string::npos) << out;
    // pace.py on the study: a row per scene and planner, its shares and the yawing columns filled.
    ASSERT_EQ(run({"/usr/bin/python3", analysis + "pace.py", root() + "/full"}, &out), 0);
    EXPECT_NE(out.find("| bench_tiny | nearest_frontier | "), std::string::npos) << out;
    EXPECT_NE(out.find("| yawing at 1.2 rad/s or more | speed meanwhile (m/s) |"), std::string::npos) << out;
    EXPECT_EQ(out.find("nan"), std::string::npos) << out;
    // gap.py on the study: a row per scene and planner; with the baseline's own runs filed as SCOPE's
    // too, SCOPE's gap to it is zero in both parts.
    ASSERT_EQ(run({"/usr/bin/python3", analysis + "gap.py", root() + "/full"}, &out), 0);
    EXPECT_NE(out.find("| bench_tiny | nearest_frontier | 3 | "), std::string::npos) << out;
    EXPECT_EQ(out.find("nan"), std::string::npos) << out;
    const std::filesystem::path asScope = root() + "/full/runs/bench_tiny/scope";
    std::filesystem::copy(root() + "/full/runs/bench_tiny/nearest_frontier", asScope,
                          std::filesystem::copy_options::recursive);
    ASSERT_EQ(run({"/usr/bin/python3", analysis + "gap.py", root() + "/full"}, &out), 0);
    EXPECT_NE(out.find("| +0.0 | +0.0 (best: nearest_frontier) |"), std::string::npos) << out;
    std::filesystem::remove_all(asScope);
    // criteria.py on a copy of the database whose nearest_frontier runs are filed as SCOPE's and
    // as FUEL's as well: equal times and speeds pass the time check and the speed's "highest" but
    // not its 1.8 m/s floor on this small scene, and a 0 % reduction fails.
    const std::string dup = root() + "/criteria.db";
    const std::string mk =
        "import shutil,sqlite3,sys\n"
        "shutil.copy(sys.argv[1],sys.argv[2])\n"
        "c=sqlite3.connect(sys.argv[2])\n"
        "old=c.execute(\"SELECT id FROM plannerConfigs WHERE name='geometric_nearest_frontier'\").fetchone()[0]\n"
        "c.execute(\"UPDATE plannerConfigs SET name='geometric_scope' WHERE id=?\",(old,))\n"
        "c.execute(\"INSERT INTO plannerConfigs(name,settings) VALUES('geometric_fuel','')\")\n"
        "new=c.execute(\"SELECT id FROM plannerConfigs WHERE name='geometric_fuel'\").fetchone()[0]\n"
        "cols=[r[1] for r in c.execute('PRAGMA table_info(runs)') if r[1] not in ('id','plannerid')]\n"
        "c.execute('INSERT INTO runs(plannerid,%s) SELECT ?,%s FROM runs WHERE plannerid=?'%(','.join(cols),','.join(cols)),(new,old))\n"
        "c.commit()\n";
    ASSERT_EQ(run({"/usr/bin/python3", "-c", mk, root() + "/full/results.db", dup}, &out), 0);
    ASSERT_EQ(run({"/usr/bin/python3", analysis + "criteria.py", dup}, &out), 0);
    EXPECT_NE(out.find("| bench_tiny | "), std::string::npos) << out;
    EXPECT_NE(out.find(" / fuel "), std::string::npos) << out;
    EXPECT_NE(out.find("| yes | "), std::string::npos) << out;     // the time: equal
    EXPECT_NE(out.find("| 0.0 % of "), std::string::npos) << out;  // no reduction
    EXPECT_EQ(out.find("nan"), std::string::npos) << out;
    EXPECT_NE(runCommand({"/usr/bin/python3", analysis + "criteria.py", root() + "/nope.db"}, out), 0);
    // results.py: the study as Table I and as a scale study, into a document outside the
    // repository (its figures beside it), titled by title.txt, ending with the negative results.
    const std::filesystem::path studies = root() + "/studies", doc = root() + "/doc/RESULTS.md";
    std::filesystem::create_directories(studies / "scale");
    std::filesystem::create_directories(doc.parent_path());
    std::filesystem::create_directory_symlink(root() + "/full", studies / "table1");
    std::filesystem::create_directory_symlink(root() + "/full", studies / "scale" / "tiny");
    std::ofstream(root() + "/full/title.txt") << "The tiny study\n";
    ASSERT_EQ(run({"/usr/bin/python3", analysis + "results.py", studies.string(), "--out", doc.string(), "--note",
                   "test conditions"},
                  &out),
              0)
        << out;
    std::string text;
    std::ifstream df(doc);
    std::getline(df, text, '\0');
    EXPECT_NE(text.find("Conditions: test conditions"), std::string::npos) << text;
    EXPECT_NE(text.find("## The tiny study"), std::string::npos) << text;
    EXPECT_NE(text.find("### The tiny study"), std::string::npos) << text;  // the scale table's heading
    EXPECT_NE(text.find("| bench_tiny | "), std::string::npos) << text;
    EXPECT_NE(text.find("| with the outputs (MB) |"), std::string::npos) << text;
    EXPECT_NE(text.rfind("## Negative results"), std::string::npos) << text;
    EXPECT_GT(text.rfind("## Negative results"), text.find("## The tiny study"));
    EXPECT_TRUE(std::filesystem::exists(doc.parent_path() / "results" / "scale" / "tiny" / "scale.md"));
    // Every figure it shows is found from the document's folder: the study's copies beside it, and
    // those of the committed analyses (benchmarks/results/*.md) in the repository.
    int figures = 0;
    const std::regex link(R"(\]\(([^)\s]+\.png)\))");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it, ++figures)
        EXPECT_TRUE(std::filesystem::exists(doc.parent_path() / (*it)[1].str())) << (*it)[1].str();
    EXPECT_GT(figures, 0);
    std::filesystem::remove(root() + "/full/title.txt");
    // A studies folder without any study is an error that names it, and writes nothing.
    std::filesystem::create_directories(root() + "/empty_studies");
    EXPECT_EQ(
        run({"/usr/bin/python3", analysis + "results.py", root() + "/empty_studies", "--out", root() + "/doc/EMPTY.md"},
            &out),
        2);
    EXPECT_NE(out.find("empty_studies"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(root() + "/doc/EMPTY.md"));
}

TEST_F(BenchmarkE2E, ShardsMergeToTheSameRuns)
{
    std::vector<std::string> dirs;
    for (int i = 1; i <= 3; ++i)
    {
        dirs.push_back(root() + "/shard" + std::to_string(i));
        ASSERT_EQ(run(study(dirs.back(), {"--shard", std::to_string(i) + "/3"})), 0);
    }
    std::vector<std::string> m = {kBin, "--merge"};
    m.insert(m.end(), dirs.begin(), dirs.end());
    m.insert(m.end(), {"--out", root() + "/merged", "--no-figures"});
    ASSERT_EQ(run(m), 0);
    const auto full = deterministicRuns(fullLog());
    const auto merged = deterministicRuns(root() + "/merged/bench_tiny.log");
    EXPECT_EQ(full.size(), 4u);
    EXPECT_EQ(merged.size(), full.size());
    // One experiment for the problem, not one per shard (what Planner Arena lists as problems).
    std::string out;
    ASSERT_EQ(run({"/usr/bin/sqlite3", root() + "/merged/results.db",
                   "SELECT COUNT(*), COUNT(DISTINCT name), SUM(runcount) FROM experiments"},
                  &out),
              0);
    EXPECT_EQ(out, "1|1|3\n");
    for (const auto &kv : full)
    {
        ASSERT_EQ(merged.count(kv.first), 1u) << kv.first;
        EXPECT_EQ(merged.at(kv.first), kv.second) << kv.first;
    }
}

TEST_F(BenchmarkE2E, InterruptedStudyResumesToTheSameRuns)
{
    const std::string out = root() + "/resumed";
    const auto argv = study(out);
    const pid_t pid = fork();
    if (pid == 0)
    {
        std::vector<char *> a;
        for (const auto &s : argv)
            a.push_back(const_cast<char *>(s.c_str()));
        a.push_back(nullptr);
        execv(a[0], a.data());
        _exit(127);
    }
    // Interrupt once the oracle and one run have finished.
    const auto t0 = std::chrono::steady_clock::now();
    while (findRecords(out).size() < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    // The log holds exactly the finished runs and imports.
    const std::size_t finished = findRecords(out).size();
    EXPECT_GE(finished, 2u);
    EXPECT_LT(finished, 4u);
    EXPECT_EQ(deterministicRuns(out + "/bench_tiny.log").size(), finished);
    std::string o;
    ASSERT_EQ(run({"/usr/bin/python3", "/usr/bin/ompl_benchmark_statistics", out + "/bench_tiny.log", "-d",
                   root() + "/partial.db"},
                  &o),
              0);
    EXPECT_EQ(o.find("arning"), std::string::npos) << o;

    ASSERT_EQ(run(study(out, {"--resume"}), &o), 0);
    EXPECT_NE(o.find("already done"), std::string::npos);
    const auto full = deterministicRuns(fullLog());
    const auto resumed = deterministicRuns(out + "/bench_tiny.log");
    EXPECT_EQ(resumed.size(), full.size());
    for (const auto &kv : full)
    {
        ASSERT_EQ(resumed.count(kv.first), 1u) << kv.first;
        EXPECT_EQ(resumed.at(kv.first), kv.second) << kv.first;
    }
}

TEST_F(BenchmarkE2E, DatabaseSharesNoNameBetweenExperimentsRunsAndProgress)
{
    // Planner Arena joins plannerConfigs, runs, experiments and progress (dplyr suffixes on shared
    // names): a name in two of them hides one (a filter on it fails, a progress curve shows the
    // run's final value). Only the keys it renames first, and the time of runs and progress (the
    // app reads the latter as time.progress), may be shared.
    const std::string q =
        "import sqlite3,sys\n"
        "c=sqlite3.connect(sys.argv[1])\n"
        "cols=lambda t:{r[1] for r in c.execute('PRAGMA table_info(%s)'%t)}\n"
        "e=cols('experiments')-{'id'}|{'experiment'}\n"
        "p=cols('plannerConfigs')-{'id','name'}|{'planner','planner.id'}\n"
        "r=cols('runs')-{'id'}|{'run.id'}\n"
        "g=cols('progress')-{'time'}\n"
        "shared=sorted((e&r)|(e&g)|(r&g)|(p&r)|(p&g)|(p&e))\n"
        "print('shared:', ','.join(shared))\n"
        "n=c.execute('SELECT COUNT(DISTINCT runid), COUNT(DISTINCT time), COUNT(*), "
        "SUM(time <> ROUND(time)) FROM progress').fetchone()\n"
        "print('grid:', n[0] * n[1] == n[2], n[3])\n"
        "m=c.execute('SELECT MIN(d) FROM (SELECT MAX(coverage_m3) - MIN(coverage_m3) AS d "
        "FROM progress GROUP BY runid)').fetchone()[0]\n"
        "print('rises:', m > 0)\n";
    std::string out;
    ASSERT_EQ(run({"/usr/bin/python3", "-c", q, root() + "/full/results.db"}, &out), 0);
    // Every run sampled at the same whole seconds; every coverage curve rises.
    EXPECT_EQ(out, "shared: \ngrid: True 0\nrises: True\n");
}

TEST_F(BenchmarkE2E, KilledRunIsCountedAsCrashed)
{
    const std::string out = root() + "/killed";
    const auto argv = study(out, {"--jobs", "1"});
    const pid_t pid = fork();
    if (pid == 0)
    {
        std::vector<char *> a;
        for (const auto &s : argv)
            a.push_back(const_cast<char *>(s.c_str()));
        a.push_back(nullptr);
        execv(a[0], a.data());
        _exit(127);
    }
    // kill -9 the child that runs run 1 (its command line says "--run 1").
    const auto t0 = std::chrono::steady_clock::now();
    pid_t child = 0;
    while (child == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        std::ifstream f("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
        for (pid_t c; f >> c;)
        {
            std::ifstream cf("/proc/" + std::to_string(c) + "/cmdline");
            std::string cmd;
            std::getline(cf, cmd, '\1');
            if (cmd.find(std::string("--run\0"
                                     "1\0",
                                     8)) != std::string::npos)
                child = c;
        }
    }
    ASSERT_GT(child, 0);
    kill(child, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 3);
    // All three runs in the log, one of them with OMPL's crash status; the table counts it.
    const OmplLog log = parseLogFile(out + "/bench_tiny.log");
    ASSERT_EQ(log.planners.at(0).name, "geometric_nearest_frontier");
    const auto &runs = log.planners[0].runs;
    ASSERT_EQ(runs.size(), 3u);
    EXPECT_EQ(runs[1].at("status ENUM"), "7");
    EXPECT_EQ(runs[1].at("run_index INTEGER"), "1");
    EXPECT_EQ(runs[0].at("status ENUM"), "6");
    std::string table;
    std::ifstream tf(out + "/table.md");
    std::getline(tf, table, '\0');
    EXPECT_NE(table.find("| 2/3 (1 crashed) |"), std::string::npos) << table;
    // --resume runs it again: the crash record does not count as done.
    std::string o;
    ASSERT_EQ(run(study(out, {"--resume"}), &o), 0);
    EXPECT_NE(o.find("4 runs (3 already done)"), std::string::npos) << o;  // with the oracle
    EXPECT_EQ(parseLogFile(out + "/bench_tiny.log").planners[0].runs[1].at("status ENUM"), "6");
}
