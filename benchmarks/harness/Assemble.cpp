#include "harness/Assemble.h"

#include "ompl_scope/util/AtomicFile.h"

#include <ompl/base/PlannerStatus.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

namespace fs = std::filesystem;

namespace ompl_scope
{
    namespace harness
    {
        namespace
        {
            std::string num(double v, int digits = 10)
            {
                char b[64];
                std::snprintf(b, sizeof b, "%.*g", digits, v);
                return b;
            }

            /** The status enum line as Benchmark::saveResultsToStream writes it. */
            std::string statusEnumLine()
            {
                std::string line = "status";
                for (int i = 0; i < ompl::base::PlannerStatus::TYPE_COUNT; ++i)
                    line += "|" + ompl::base::PlannerStatus((ompl::base::PlannerStatus::StatusType)i).asString();
                return line;
            }

            const std::string *findValue(const LogPlanner &pl, std::size_t run, const std::string &name)
            {
                const auto &r = pl.runs.at(run);
                auto it = r.find(name);
                return it == r.end() ? nullptr : &it->second;
            }

            /** A record's samples (whole seconds, then the final state at the run's end) on the
                grid 0, 1, ..., ceil(horizon): the whole seconds as they are, every later point the
                final state. A crashed run (no samples) stays empty. */
            std::vector<std::vector<std::string>> onGrid(const std::vector<std::vector<std::string>> &samples,
                                                         double horizon)
            {
                std::vector<std::vector<std::string>> out;
                if (samples.empty())
                    return out;
                for (const auto &s : samples)
                {
                    const double t = std::stod(s.at(0));
                    if (std::fabs(t - std::round(t)) < 1e-6)
                        out.push_back(s);
                }
                const auto &last = samples.back();
                const double end = std::stod(last.at(0));
                for (double k = std::floor(end + 1e-6) + 1.0; k < horizon + 1.0 - 1e-6; k += 1.0)
                {
                    out.push_back(last);
                    out.back().at(0) = num(k);
                }
                return out;
            }

            /** The oracle's exploration time and the observable volume as experiment properties,
                and every run's (and progress sample's) share of them. */
            void addOracleRatios(OmplLog &log)
            {
                double tOracle = -1.0, observable = -1.0;
                for (const auto &kv : log.properties)
                    if (kv.first == "observable_volume_m3 REAL")
                        observable = std::stod(kv.second);
                for (const auto &pl : log.planners)
                    if (pl.name == "geometric_oracle" && !pl.runs.empty())
                    {
                        const std::string *t = findValue(pl, 0, "exploration_time_s REAL");
                        const std::string *ok = findValue(pl, 0, "exploration_completed BOOLEAN");
                        if (t != nullptr && ok != nullptr && *ok == "1")
                            tOracle = std::stod(*t);
                    }
                if (tOracle > 0)
                    log.properties.emplace_back("oracle_exploration_time_s REAL", num(tOracle));
                for (auto &pl : log.planners)
                    for (std::size_t i = 0; i < pl.runs.size(); ++i)
                    {
                        const std::string *t = findValue(pl, i, "exploration_time_s REAL");
                        const std::string *cov = findValue(pl, i, "final_coverage_m3 REAL");
                        if (tOracle > 0 && t != nullptr)
                            pl.runs[i]["exploration_time_over_oracle REAL"] = num(std::stod(*t) / tOracle);
                        if (observable > 0 && cov != nullptr)
                            pl.runs[i]["final_coverage_observable_fraction REAL"] = num(std::stod(*cov) / observable);
                    }
                if (observable <= 0)
                    return;
                for (auto &pl : log.planners)
                {
                    pl.progressNames.push_back("coverage_observable_fraction REAL");
                    for (auto &samples : pl.progress)
                        for (auto &s : samples)
                            s.push_back(num(std::stod(s.at(1)) / observable));
                }
            }
        }  // namespace

        std::string crashRecordPath(const std::string &dir)
        {
            return (fs::path(dir) / "crash.log").string();
        }

        const std::vector<std::string> &progressNames()
        {
            static const std::vector<std::string> names = {"time REAL",
                                                           "coverage_m3 REAL",
                                                           "coverage_task_box_fraction REAL",
                                                           "path_flown_m REAL",
                                                           "planning_time_so_far_s REAL",
                                                           "frontier_cells INTEGER"};
            return names;
        }

        void writeCrashRecord(const Job &job, const std::string &why, double wallSeconds)
        {
            OmplLog log;
            log.experiment = job.problem;
            log.seed = std::to_string(job.seed);
            log.runCount = "1";
            log.totalDuration = num(wallSeconds);
            log.enums = {statusEnumLine()};
            LogPlanner pl;
            pl.name = "geometric_" + job.planner.label;
            pl.runs.push_back({{"status ENUM", std::to_string((int)ompl::base::PlannerStatus::CRASH)},
                               {"solved BOOLEAN", "0"},
                               {"exploration_completed BOOLEAN", "0"},
                               {"time REAL", num(wallSeconds)},
                               {"terminated_by VARCHAR(32)", "crash"},
                               {"crash_cause VARCHAR(64)", why},
                               {"run_index INTEGER", std::to_string(job.run)},
                               {"run_seed INTEGER", std::to_string(job.seed)}});
            log.planners.push_back(std::move(pl));
            fs::create_directories(job.dir);
            writeFileAtomically(crashRecordPath(job.dir), [&](std::ostream &o) { writeLog(o, log); });
        }

        std::vector<RecordRef> findRecords(const std::string &out)
        {
            std::vector<RecordRef> refs;
            const fs::path root = fs::path(out) / "runs";
            if (!fs::is_directory(root))
                return refs;
            for (const auto &p : fs::directory_iterator(root))
            {
                if (!p.is_directory())
                    continue;
                for (const auto &l : fs::directory_iterator(p.path()))
                {
                    if (!l.is_directory())
                        continue;
                    for (const auto &r : fs::directory_iterator(l.path()))
                    {
                        const std::string idx = r.path().filename().string();
                        if (!r.is_directory() || idx.empty() ||
                            idx.find_first_not_of("0123456789") != std::string::npos)
                            continue;
                        RecordRef ref{p.path().filename().string(), l.path().filename().string(), std::stoi(idx),
                                      r.path().string()};
                        ref.file = recordPath(ref.dir);
                        if (!fs::exists(ref.file))
                        {
                            ref.file = crashRecordPath(ref.dir);
                            ref.crashed = true;
                        }
                        if (fs::exists(ref.file))
                            refs.push_back(ref);
                    }
                }
            }
            std::sort(refs.begin(), refs.end(),
                      [](const RecordRef &a, const RecordRef &b)
                      { return std::tie(a.problem, a.label, a.run) < std::tie(b.problem, b.label, b.run); });
            return refs;
        }

        OmplLog assembleLog(const std::vector<RecordRef> &records)
        {
            OmplLog out;
            if (records.empty())
                return out;
            struct Rec
            {
                int run;
                bool crashed;
                OmplLog log;
            };
            std::map<std::string, std::vector<Rec>> byLabel;
            for (const auto &r : records)
                byLabel[r.label].push_back({r.run, r.crashed, parseLogFile(r.file)});
            // Header: the first finished non-oracle record (the oracle's, or a crash record's, when
            // nothing better is there).
            auto rank = [](const std::string &label, const Rec &r)
            { return (r.crashed ? 2 : 0) + (label == "oracle"); };
            const OmplLog *first = nullptr;
            int bestRank = 99;
            for (const auto &kv : byLabel)
                for (const auto &r : kv.second)
                    if (rank(kv.first, r) < bestRank)
                    {
                        bestRank = rank(kv.first, r);
                        first = &r.log;
                    }
            out = *first;
            // The software under test, as the viewer's version column ("ompl_scope 0.1.0").
            out.versionLine = "ompl_scope version " OMPL_SCOPE_VERSION;
            out.planners.clear();
            double total = 0.0, horizon = 0.0;
            std::size_t maxRuns = 0;
            std::set<std::string> seenProps;
            for (const auto &kv : out.properties)
                seenProps.insert(kv.first);
            for (auto &kv : byLabel)
            {
                std::sort(kv.second.begin(), kv.second.end(), [](const Rec &a, const Rec &b) { return a.run < b.run; });
                // Planner settings: Benchmark's, from a finished run's record when there is one.
                const Rec *settings = &kv.second.front();
                for (const auto &r : kv.second)
                    if (!r.crashed)
                    {
                        settings = &r;
                        break;
                    }
                LogPlanner pl = settings->log.planners.at(0);
                pl.runs.clear();
                pl.progress.clear();
                pl.progressNames = progressNames();
                for (const auto &rec : kv.second)
                {
                    const LogPlanner &src = rec.log.planners.at(0);
                    pl.runs.push_back(src.runs.at(0));
                    pl.progress.push_back(src.progress.empty() ? std::vector<std::vector<std::string>>{} :
                                                                 src.progress.at(0));
                    if (!pl.progress.back().empty())
                        horizon = std::max(horizon, std::stod(pl.progress.back().back().at(0)));
                    total += std::stod(rec.log.totalDuration);
                    for (const auto &p : rec.log.properties)
                        if (seenProps.insert(p.first).second)
                            out.properties.push_back(p);
                }
                if (kv.first != "oracle")
                    maxRuns = std::max(maxRuns, kv.second.size());
                out.planners.push_back(std::move(pl));
            }
            addOracleRatios(out);
            for (auto &pl : out.planners)
                for (auto &samples : pl.progress)
                    samples = onGrid(samples, horizon);
            out.totalDuration = num(total, 6);
            out.runCount = std::to_string(maxRuns == 0 ? 1 : maxRuns);
            return out;
        }

        std::vector<std::string> writeLogs(const std::string &out, const std::vector<RecordRef> &records)
        {
            std::map<std::string, std::vector<RecordRef>> byProblem;
            for (const auto &r : records)
                byProblem[r.problem].push_back(r);
            std::vector<std::string> paths;
            for (const auto &kv : byProblem)
            {
                const OmplLog log = assembleLog(kv.second);
                const std::string path = (fs::path(out) / (kv.first + ".log")).string();
                writeFileAtomically(path, [&](std::ostream &o) { writeLog(o, log); });
                paths.push_back(path);
            }
            return paths;
        }

        int runCommand(const std::vector<std::string> &argv, std::string &output)
        {
            int fds[2];
            if (pipe(fds) != 0)
                return -1;
            const pid_t pid = fork();
            if (pid == 0)
            {
                dup2(fds[1], 1);
                dup2(fds[1], 2);
                close(fds[0]);
                close(fds[1]);
                std::vector<char *> a;
                for (const auto &s : argv)
                    a.push_back(const_cast<char *>(s.c_str()));
                a.push_back(nullptr);
                execv(a[0], a.data());
                _exit(127);
            }
            close(fds[1]);
            char buf[4096];
            ssize_t n;
            while ((n = read(fds[0], buf, sizeof buf)) > 0)
                output.append(buf, (std::size_t)n);
            close(fds[0]);
            int status = 0;
            waitpid(pid, &status, 0);
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }

        int buildDatabase(const std::string &out, const std::vector<std::string> &logs, std::string &output)
        {
            const std::string db = (fs::path(out) / "results.db").string();
            const std::string tmp = temporaryNameFor(db);
            fs::remove(tmp);
            std::vector<std::string> argv = {"/usr/bin/python3", "/usr/bin/ompl_benchmark_statistics"};
            argv.insert(argv.end(), logs.begin(), logs.end());
            argv.push_back("-d");
            argv.push_back(tmp);
            const int rc = runCommand(argv, output);
            if (rc == 0)
                fs::rename(tmp, db);
            else
                fs::remove(tmp);
            return rc;
        }

        int buildReports(const std::string &out, bool figures, std::string &output)
        {
            const std::string db = (fs::path(out) / "results.db").string();
            const std::string analysis = std::string(OMPL_SCOPE_SOURCE_DIR) + "/analysis/";
            int rc = runCommand({"/usr/bin/python3", analysis + "table.py", db, out}, output);
            if (figures)
            {
                const int rf = runCommand(
                    {"/usr/bin/python3", analysis + "figures.py", db, (fs::path(out) / "figures").string()}, output);
                rc = rc != 0 ? rc : rf;
            }
            return rc;
        }
    }  // namespace harness
}  // namespace ompl_scope
