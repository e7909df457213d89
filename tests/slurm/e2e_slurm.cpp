/* benchmarks/slurm/submit.sh against a real Slurm (munged, slurmctld and one slurmd of the test's
   own, see LocalSlurm.h): a small deterministic study submitted as 3 array tasks and a merge job
   gives, run by run on every deterministic column of results.db, the runs of the same study run
   unsplit here; so does a second submission whose array task is killed mid-run and which is then
   submitted again (only the killed task re-runs, the runs it had finished are kept). */
#include "LocalSlurm.h"

#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <regex>
#include <set>

using namespace ompl_scope_test;

namespace
{
    const std::string kSource = OMPL_SCOPE_SOURCE_DIR;
    const std::string kBin = std::string(OMPL_SCOPE_BINARY_DIR) + "/bin/ompl_scope_benchmark";
    const std::string kSubmit = kSource + "/benchmarks/slurm/submit.sh";
    const double kJobTimeout = 300;  // s, per wait (a whole array, a merge); the study needs about one

    /** The study: 2 planners x 3 runs on the harness's tiny maze (and its oracle). */
    std::vector<std::string> studyArgs()
    {
        return {"--problems", kSource + "/tests/data/bench_tiny.yaml",
                "--planners", "nearest_frontier,fuel",
                "--runs",     "3",
                "--jobs",     "1"};
    }

    std::string join(const std::vector<std::string> &args)
    {
        std::string s;
        for (const auto &a : args)
            s += " " + quote(a);
        return s;
    }

    /** A line of the test's account, with the seconds since the first one. */
    void report(const std::string &line)
    {
        static const auto t0 = std::chrono::steady_clock::now();
        const long s = (long)std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cout << "[slurm +" << s << " s] " << line << std::endl;
    }

    std::string describe(const std::map<std::string, std::string> &states)
    {
        std::string s;
        for (const auto &kv : states)
            s += (s.empty() ? "" : ", ") + kv.first + " " + kv.second;
        return s.empty() ? "(unknown to Slurm)" : s;
    }

    /** experiment/planner/run -> the run's deterministic values (tests/slurm/deterministic_runs.py). */
    std::map<std::string, std::string> deterministicRuns(const std::string &db)
    {
        std::string o;
        EXPECT_EQ(
            shell("/usr/bin/python3 " + quote(kSource + "/tests/slurm/deterministic_runs.py") + " " + quote(db), o), 0)
            << o;
        std::map<std::string, std::string> runs;
        std::istringstream lines(o);
        std::string line;
        while (std::getline(lines, line))
            runs[line.substr(0, line.find('\t'))] = line.substr(line.find('\t') + 1);
        return runs;
    }

    /** Modification times of the finished records under a shard folder (path -> mtime). */
    std::map<std::string, fs::file_time_type> records(const std::string &shard, bool withOracle = true)
    {
        std::map<std::string, fs::file_time_type> out;
        std::error_code ec;
        for (auto it = fs::recursive_directory_iterator(shard + "/runs", ec); !ec && it != fs::end(it);
             it.increment(ec))
            if (it->path().filename() == "record.log" &&
                (withOracle || it->path().parent_path().parent_path().filename() != "oracle"))
                out[it->path().string()] = fs::last_write_time(it->path());
        return out;
    }

    class SlurmE2E : public ::testing::Test
    {
    protected:
        void SetUp() override
        {
            root_ = "/tmp/ompl_scope_e2e_slurm_" + std::to_string(getpid());
            fs::remove_all(root_);
            fs::create_directories(root_);
            try
            {
                slurm_ = std::make_unique<LocalSlurm>(root_ + "/cluster");
            }
            catch (const std::exception &e)
            {
                FAIL() << "Slurm did not start: " << e.what();
            }
            report("cluster up: munged, slurmctld, slurmd (node " + std::string(LocalSlurm::kNode) + ", " +
                   std::to_string(slurm_->cpus()) + " cores), " + slurm_->conf());
        }

        void TearDown() override
        {
            if (HasFailure() && slurm_)
            {
                std::string o;
                shell("tail -n 20 " + root_ + "/pass*/slurm/logs/*", o);
                std::cerr << "daemon logs:" << slurm_->logs() << "\njob logs:\n" << o << std::endl;
            }
            slurm_.reset();
            std::error_code ec;
            fs::remove_all(root_, ec);
        }

        /** Runs submit.sh into out (expecting its exit code); returns the array job id ("" when none) and the merge job id. */
        std::pair<std::string, std::string> submit(const std::string &out, std::string &output, int expectedExit = 0)
        {
            std::vector<std::string> a = {
                "--shards", "3",  "--cpus-per-task", "1", "--sbatch",       "--time=00:15:00",
                "--bin",    kBin, "--out",           out, "--oracle-cache", root_ + "/oracle_cache"};
            const auto s = studyArgs();
            a.insert(a.end(), s.begin(), s.end());
            EXPECT_EQ(shell(quote(kSubmit) + join(a), output), expectedExit) << output;
            std::smatch m;
            std::string array, merge;
            if (std::regex_search(output, m, std::regex("submitted array job ([0-9]+)")))
                array = m[1];
            if (std::regex_search(output, m, std::regex("submitted merge job ([0-9]+)")))
                merge = m[1];
            std::string shown = output;
            while (!shown.empty() && shown.back() == '\n')
                shown.pop_back();
            report("submit.sh: " + std::regex_replace(shown, std::regex("\n"), "\n[slurm]   "));
            return {array, merge};
        }

        /** Waits (bounded) until every task of job id has left PENDING/RUNNING; returns the states. */
        std::map<std::string, std::string> waitForEnd(const std::string &id)
        {
            std::map<std::string, std::string> st;
            const bool ended = waitFor(
                [&]
                {
                    st = slurm_->states(id);
                    for (const auto &kv : st)
                        if (kv.second.rfind("PENDING", 0) == 0 || kv.second.rfind("RUNNING", 0) == 0 ||
                            kv.second.rfind("COMPLETING", 0) == 0 || kv.second.rfind("CONFIGURING", 0) == 0)
                            return false;
                    return !st.empty();
                },
                kJobTimeout);
            EXPECT_TRUE(ended) << "job " << id << " still " << describe(st) << " after " << kJobTimeout << " s";
            return st;
        }

        /** The merged study of out equals the unsplit one, run by run. */
        void expectSameRuns(const std::string &out, const std::map<std::string, std::string> &local)
        {
            const auto merged = deterministicRuns(out + "/all/results.db");
            EXPECT_EQ(merged.size(), local.size());
            std::size_t same = 0;
            for (const auto &kv : local)
            {
                ASSERT_EQ(merged.count(kv.first), 1u) << kv.first << " is not in " << out << "/all/results.db";
                EXPECT_EQ(merged.at(kv.first), kv.second) << kv.first;
                same += merged.at(kv.first) == kv.second;
            }
            report("runs merged: " + std::to_string(merged.size()) +
                   "; identical to the unsplit study: " + std::to_string(same) + " of " + std::to_string(local.size()));
        }

        std::string root_;
        std::unique_ptr<LocalSlurm> slurm_;
    };
}  // namespace

TEST_F(SlurmE2E, ArrayStudyMergesToTheUnsplitRunsAndAKilledTaskReRuns)
{
    ASSERT_TRUE(slurm_);
    // The same study unsplit, here (its own oracle cache, two runs at a time).
    std::string o;
    auto local = studyArgs();
    local.insert(local.end(),
                 {"--jobs", "2", "--no-figures", "--oracle-cache", root_ + "/local_cache", "--out", root_ + "/local"});
    ASSERT_EQ(shell(quote(kBin) + join(local), o), 0) << o;
    const auto unsplit = deterministicRuns(root_ + "/local/results.db");
    ASSERT_EQ(unsplit.size(), 7u);  // 2 planners x 3 runs + the oracle
    report("unsplit study here: " + std::to_string(unsplit.size()) + " runs");

    // 1. Submitted once: the array's tasks and then the merge complete.
    const std::string pass1 = root_ + "/pass1";
    const auto [array1, merge1] = submit(pass1, o);
    ASSERT_FALSE(array1.empty());
    ASSERT_FALSE(merge1.empty());
    const auto tasks1 = waitForEnd(array1);
    const auto merged1 = waitForEnd(merge1);
    report("states: " + describe(tasks1) + "; merge " + describe(merged1));
    ASSERT_EQ(tasks1.size(), 3u);
    for (const auto &kv : tasks1)
        EXPECT_EQ(kv.second, "COMPLETED") << kv.first;
    ASSERT_EQ(merged1.at(merge1), "COMPLETED");
    expectSameRuns(pass1, unsplit);
    EXPECT_TRUE(fs::exists(pass1 + "/all/table.md"));
    std::ifstream command(pass1 + "/all/command.txt");
    std::string line;
    EXPECT_TRUE(std::getline(command, line) && line.rfind("benchmarks/slurm/submit.sh --shards 3 ", 0) == 0) << line;
    EXPECT_FALSE(fs::is_empty(pass1 + "/all/figures"));
    std::string logs;
    shell("grep -l '(1 already done)' " + pass1 + "/slurm/logs/shard-* | wc -l", logs);
    report("oracle run by " + std::to_string(3 - std::stoi(logs)) +
           " of the 3 tasks, taken from the cache by the others");
    // The three tasks shared one oracle cache: one whole entry, no temporary left.
    std::vector<std::string> entries;
    for (const auto &e : fs::directory_iterator(root_ + "/oracle_cache"))
        entries.push_back(e.path().filename().string());
    ASSERT_EQ(entries.size(), 1u) << join(entries);
    EXPECT_TRUE(fs::exists(root_ + "/oracle_cache/" + entries.front() + "/record.log"));

    // 2. Submitted again into a new folder; one array task is killed (SIGKILL, as when its node
    // dies) after its first run finished and before its last.
    const std::string pass2 = root_ + "/pass2";
    const auto [array2, merge2] = submit(pass2, o);
    ASSERT_FALSE(array2.empty());
    // Typed again while that array is in the queue: refused (two copies of a shard would race).
    submit(pass2, o, 2);
    EXPECT_NE(o.find("still queued or running"), std::string::npos) << o;
    const std::string victim = array2 + "_2";
    ASSERT_TRUE(waitFor([&] { return !records(pass2 + "/shard2", false).empty(); }, kJobTimeout))
        << "shard 2 finished no run";
    ASSERT_EQ(shell("scancel --signal=KILL " + victim, o), 0) << o;
    const auto tasks2 = waitForEnd(array2);
    const auto merged2 = waitForEnd(merge2);
    const auto kept = records(pass2 + "/shard2");
    report("killed " + victim + " after " + std::to_string(kept.size()) +
           " finished runs (oracle included); states: " + describe(tasks2) + "; merge " + describe(merged2));
    ASSERT_EQ(tasks2.size(), 3u);
    EXPECT_EQ(tasks2.at(array2 + "_1"), "COMPLETED");
    EXPECT_EQ(tasks2.at(array2 + "_3"), "COMPLETED");
    ASSERT_NE(tasks2.at(victim), "COMPLETED") << "shard 2 finished before it was killed";
    EXPECT_FALSE(fs::exists(pass2 + "/slurm/done/2"));
    EXPECT_NE(merged2.at(merge2), "COMPLETED");
    EXPECT_FALSE(fs::exists(pass2 + "/all"));
    // Records of the shard's 2 runs + oracle: the killed task left fewer.
    ASSERT_LT(kept.size(), 3u);
    const auto shard1 = records(pass2 + "/shard1"), shard3 = records(pass2 + "/shard3");

    // 3. The same command again: only shard 2 is submitted; its finished runs and the other
    // shards are kept as they were.
    const auto [array3, merge3] = submit(pass2, o);
    EXPECT_NE(o.find("shards 2 of 3"), std::string::npos) << o;
    ASSERT_FALSE(array3.empty());
    const auto tasks3 = waitForEnd(array3);
    const auto merged3 = waitForEnd(merge3);
    report("re-submitted: states " + describe(tasks3) + "; merge " + describe(merged3));
    ASSERT_EQ(tasks3.size(), 1u);
    EXPECT_EQ(tasks3.begin()->first, array3 + "_2");
    EXPECT_EQ(tasks3.begin()->second, "COMPLETED");
    ASSERT_EQ(merged3.at(merge3), "COMPLETED");
    const auto after = records(pass2 + "/shard2");
    EXPECT_EQ(after.size(), 3u);
    for (const auto &kv : kept)
        EXPECT_TRUE(after.count(kv.first) && after.at(kv.first) == kv.second) << kv.first << " was run again";
    EXPECT_EQ(records(pass2 + "/shard1"), shard1);
    EXPECT_EQ(records(pass2 + "/shard3"), shard3);
    expectSameRuns(pass2, unsplit);
}
