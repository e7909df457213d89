/* ompl_scope_benchmark: planner comparison studies on ompl::tools::Benchmark, one child process
   per run, OMPL logs + results.db + Table I + figures. See benchmarks/README.md. */
#include "harness/Assemble.h"
#include "harness/Cli.h"
#include "harness/ReplayWriter.h"
#include "harness/RunOne.h"
#include "harness/Runner.h"
#include "harness/Study.h"
#include "ompl_scope/planners/Registry.h"
#include "ompl_scope/util/AtomicFile.h"
#include "ompl_scope/util/Error.h"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace ompl_scope;
using namespace ompl_scope::harness;

namespace
{
    const char *kUsage =
        "usage: ompl_scope_benchmark --problems FILE... --planners a,b[=base],... --runs N --out DIR\n"
        "         [--seed S] [--jobs J] [--shard i/N] [--time-limit S] [--maps DIR]\n"
        "         [--param label.key=value ...] [--wall-clock] [--resume] [--no-oracle]\n"
        "         [--oracle-cache DIR] [--no-figures] [--no-replay] [--run-timeout S]\n"
        "       ompl_scope_benchmark --merge DIR... --out DIR [--no-figures]\n";

    double number(const std::string &flag, const std::string &v)
    {
        return cliNumber(flag, v);
    }

    std::string selfPath()
    {
        return fs::read_symlink("/proc/self/exe").string();
    }

    /** Re-assembles logs, builds results.db, the table and the figures; prints table.md. */
    int finish(const std::string &out, const std::vector<RecordRef> &records, bool figures)
    {
        if (records.empty())
        {
            std::fprintf(stderr, "[benchmark] no finished runs in %s\n", out.c_str());
            return 1;
        }
        const auto logs = writeLogs(out, records);
        std::string output;
        const int rc = buildDatabase(out, logs, output);
        if (!output.empty())
            std::fprintf(stderr, "[ompl_benchmark_statistics] %s", output.c_str());
        if (rc != 0)
        {
            std::fprintf(stderr, "[benchmark] ompl_benchmark_statistics failed (exit %d)\n", rc);
            return 1;
        }
        output.clear();
        const int rr = buildReports(out, figures, output);
        if (!output.empty())
            std::fprintf(stderr, "%s", output.c_str());
        std::vector<StudyRun> runs;
        for (const auto &r : records)
            runs.push_back({r.problem, r.label, r.run, fs::relative(r.dir, out).string(),
                            fs::exists(fs::path(r.dir) / "replay.html")});
        writeStudyPage(out, runs);
        std::ifstream t(fs::path(out) / "table.md");
        std::cout << t.rdbuf();
        return rr == 0 ? 0 : 1;
    }

    std::vector<RecordRef> recordsOf(const std::string &out, const std::vector<Job> &jobs)
    {
        std::set<std::string> wanted;
        for (const auto &j : jobs)
            wanted.insert(j.dir);
        std::vector<RecordRef> keep;
        for (const auto &r : findRecords(out))
            if (wanted.count(r.dir))
                keep.push_back(r);
        return keep;
    }

    std::string readFile(const std::string &p)
    {
        std::ifstream f(p);
        std::stringstream ss;
        ss << f.rdbuf();
        return ss.str();
    }

    /** Copies a finished run's folder, its record last: an interrupted copy is an unfinished run. */
    void copyRun(const std::string &src, const std::string &dst, std::string record = std::string())
    {
        if (record.empty())
            record = recordPath(src);
        const fs::path name = fs::path(record).filename();
        fs::create_directories(dst);
        for (const auto &f : fs::directory_iterator(src))
            if (f.path().filename() != name)
                fs::copy(f.path(), fs::path(dst) / f.path().filename(),
                         fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        fs::copy_file(record, fs::path(dst) / name, fs::copy_options::overwrite_existing);
    }

    /** Puts a finished oracle run into the cache as entry: copied under a temporary name unique to
        this host and process, then renamed, so studies sharing the cache (array tasks, other
        hosts) see no entry or a whole one. When two studies computed the same entry, the first
        rename wins and the other copy is dropped: the oracle is deterministic, both are one run. */
    void publishToCache(const std::string &run, const std::string &entry)
    {
        char host[256] = {};
        gethostname(host, sizeof host - 1);
        const std::string tmp = entry + ".tmp." + host + "." + std::to_string(getpid());
        std::error_code ec;
        fs::remove_all(tmp, ec);
        fs::create_directories(fs::path(entry).parent_path());
        copyRun(run, tmp);
        if (std::rename(tmp.c_str(), entry.c_str()) != 0 && !fs::exists(recordPath(entry)))
        {
            // A folder without a record is no entry (a copy cut short before renames were used).
            fs::remove_all(entry, ec);
            if (std::rename(tmp.c_str(), entry.c_str()) == 0)
                return;
        }
        fs::remove_all(tmp, ec);
    }

    int merge(const std::vector<std::string> &dirs, const std::string &out, bool figures)
    {
        fs::create_directories(out);
        std::size_t copied = 0;
        for (const auto &d : dirs)
        {
            if (fs::exists(out) && fs::equivalent(d, out))
                continue;
            for (const auto &r : findRecords(d))
            {
                const std::string dst = runDir(out, r.problem, r.label, r.run);
                // A finished run wins over a crashed one of another input.
                if (fs::exists(recordPath(dst)) || (r.crashed && fs::exists(crashRecordPath(dst))))
                {
                    if (r.label != "oracle")
                        std::fprintf(stderr,
                                     "[benchmark] warning: %s/%s/%d is in more than one input; keeping the first\n",
                                     r.problem.c_str(), r.label.c_str(), r.run);
                    continue;
                }
                fs::remove(crashRecordPath(dst));
                copyRun(r.dir, dst, r.file);
                ++copied;
            }
        }
        std::fprintf(stderr, "[benchmark] merged %zu runs into %s\n", copied, out.c_str());
        return finish(out, findRecords(out), figures);
    }
}  // namespace

namespace
{
    /** command.txt in the study folder: how the study was made (the results document quotes it). */
    void writeCommandLine(const std::string &out, int argc, char **argv)
    {
        writeFileAtomically((fs::path(out) / "command.txt").string(),
                            [&](std::ostream &f)
                            {
                                f << "build/bin/ompl_scope_benchmark";
                                for (int i = 1; i < argc; ++i)
                                    f << ' ' << argv[i];
                                f << '\n';
                            });
    }
}  // namespace

int main(int argc, char **argv)
{
    try
    {
        std::vector<std::string> args(argv + 1, argv + argc);
        if (!args.empty() && args[0] == "--run-one")
        {
            std::string maps;
            double timeout = 0;
            const Job job = parseRunOneArgs(std::vector<std::string>(args.begin() + 1, args.end()), maps, timeout);
            runOne(job, maps, timeout);
            return 0;
        }

        StudyOptions o;
        std::vector<std::string> mergeDirs, params;
        bool mergeMode = false;
        std::string plannerList;
        for (std::size_t i = 0; i < args.size(); ++i)
        {
            const std::string f = args[i];
            auto v = [&]() -> std::string
            {
                if (i + 1 >= args.size())
                    throw InputError("command line", f, "missing value");
                return args[++i];
            };
            auto many = [&](std::vector<std::string> &dst)
            {
                while (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0)
                    dst.push_back(args[++i]);
                if (dst.empty())
                    throw InputError("command line", f, "missing value");
            };
            if (f == "--problems")
                many(o.problems);
            else if (f == "--planners")
                plannerList = v();
            else if (f == "--runs")
                o.runs = (int)number(f, v());
            else if (f == "--seed")
                o.seed = (std::uint32_t)number(f, v());
            else if (f == "--jobs")
                o.jobs = std::max(1, (int)number(f, v()));
            else if (f == "--shard")
                parseShard(v(), o.shardIndex, o.shardCount);
            else if (f == "--time-limit")
                o.timeLimit = number(f, v());
            else if (f == "--maps")
                o.maps = v();
            else if (f == "--param")
                params.push_back(v());
            else if (f == "--out")
                o.out = v();
            else if (f == "--wall-clock")
                o.wallClock = true;
            else if (f == "--resume")
                o.resume = true;
            else if (f == "--no-oracle")
                o.oracle = false;
            else if (f == "--oracle-cache")
                o.oracleCache = v();
            else if (f == "--no-figures")
                o.figures = false;
            else if (f == "--no-replay")
                o.replay = false;
            else if (f == "--run-timeout")
                o.runTimeout = number(f, v());
            else if (f == "--merge")
            {
                mergeMode = true;
                many(mergeDirs);
            }
            else if (f == "--help" || f == "-h")
            {
                std::cout << kUsage;
                return 0;
            }
            else
                throw InputError("command line", f, "unknown option");
        }
        if (o.out.empty())
            throw InputError("command line", "--out", "required");
        if (mergeMode)
            return merge(mergeDirs, o.out, o.figures);
        if (o.problems.empty() || plannerList.empty() || o.runs < 1)
            throw InputError("command line", "", "--problems, --planners and --runs N >= 1 are required");

        // Planners: skip (with a warning) the ones not registered, so a study can name planners
        // that are still being written.
        const PlannerRegistry registry = PlannerRegistry::builtin();
        for (auto &p : parsePlanners(plannerList))
        {
            if (!registry.has(p.base))
            {
                std::fprintf(stderr, "[benchmark] warning: planner '%s' is not registered; skipped\n", p.base.c_str());
                continue;
            }
            o.planners.push_back(p);
        }
        for (const auto &a : params)
        {
            const auto dot = a.find('.');
            const auto eq = a.find('=');
            if (dot == std::string::npos || eq == std::string::npos || dot > eq)
                throw InputError("--param", a, "expected planner.key=value");
            bool used = false;
            for (auto &p : o.planners)
                if (p.label == a.substr(0, dot))
                {
                    p.params.push_back(a.substr(dot + 1));
                    used = true;
                }
            if (!used)
                std::fprintf(stderr, "[benchmark] warning: --param %s names no planner of the study\n", a.c_str());
        }
        if (o.planners.empty())
            throw InputError("--planners", plannerList, "none of these planners is registered");

        fs::create_directories(o.out);
        writeCommandLine(o.out, argc, argv);
        const auto all = enumerateJobs(o);
        std::vector<Job> jobs = shard(all, o.shardIndex, o.shardCount);
        if (o.oracle && registry.has("oracle"))
        {
            std::vector<Job> oracles;
            for (const auto &file : o.problems)
                oracles.push_back(oracleJob(o, file));
            jobs.insert(jobs.begin(), oracles.begin(), oracles.end());
        }
        else if (o.oracle)
            std::fprintf(stderr, "[benchmark] warning: no 'oracle' planner registered; no T_oracle\n");

        // Oracle cache: the oracle is deterministic, so a run keyed by the problem file's text
        // is reused across studies.
        auto cacheDir = [&](const Job &j) {
            return (fs::path(o.oracleCache) / (j.problem + "-" + fnv1a(readFile(j.problemFile) + "|oracle-v2")))
                .string();
        };
        std::vector<Job> todo;
        std::size_t done = 0;
        for (const auto &j : jobs)
        {
            const bool isOracle = j.planner.label == "oracle";
            if ((o.resume || isOracle) && fs::exists(recordPath(j.dir)))
            {
                ++done;
                continue;
            }
            if (isOracle && !o.oracleCache.empty() && fs::exists(recordPath(cacheDir(j))))
            {
                copyRun(cacheDir(j), j.dir);
                ++done;
                continue;
            }
            todo.push_back(j);
        }
        std::fprintf(stderr, "[benchmark] %zu runs (%zu already done), %d at a time, shard %d/%d\n", jobs.size(), done,
                     o.jobs, o.shardIndex, o.shardCount);
        const std::string self = selfPath();
        auto onFinished = [&](const Job &j)
        {
            // Every finished run is in its problem's log at once, so nothing is lost on a crash.
            std::vector<Job> same;
            for (const auto &k : jobs)
                if (k.problem == j.problem)
                    same.push_back(k);
            writeLogs(o.out, recordsOf(o.out, same));
            if (j.planner.label == "oracle" && !o.oracleCache.empty())
                publishToCache(j.dir, cacheDir(j));
        };
        const BatchResult br = runBatch(self, todo, done, o.jobs, o.maps, o.runTimeout, onFinished);
        for (const auto &f : br.failed)
            std::fprintf(stderr, "[benchmark] failed: %s\n", f.c_str());
        const int rc = finish(o.out, recordsOf(o.out, jobs), o.figures);
        if (br.interrupted)
        {
            std::fprintf(stderr, "[benchmark] interrupted: logs hold the finished runs; rerun with --resume\n");
            return 130;
        }
        return br.failed.empty() ? rc : 3;
    }
    catch (const InputError &e)
    {
        std::fprintf(stderr, "ompl_scope_benchmark: %s\n%s", e.what(), kUsage);
        return 2;
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "ompl_scope_benchmark: error: %s\n", e.what());
        return 1;
    }
}
