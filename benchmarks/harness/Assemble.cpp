#include "harness/Assemble.h"

#include "ompl_scope/util/AtomicFile.h"

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

namespace fs = std::filesystem;

namespace ompl_scope
{
    namespace harness
    {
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
                        if (fs::exists(recordPath(r.path().string())))
                            refs.push_back({p.path().filename().string(), l.path().filename().string(), std::stoi(idx),
                                            r.path().string()});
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
            std::map<std::string, std::vector<std::pair<int, OmplLog>>> byLabel;
            for (const auto &r : records)
                byLabel[r.label].emplace_back(r.run, parseLogFile(recordPath(r.dir)));
            double tOracle = -1.0;
            auto oracle = byLabel.find("oracle");
            if (oracle != byLabel.end())
            {
                const auto &run = oracle->second.front().second.planners.at(0).runs.at(0);
                auto it = run.find("exploration_time REAL");
                auto ok = run.find("completed BOOLEAN");
                if (it != run.end() && ok != run.end() && ok->second == "1")
                    tOracle = std::stod(it->second);
            }
            // Header: the first non-oracle record (the oracle's when alone).
            const OmplLog *first = nullptr;
            for (const auto &kv : byLabel)
                if (first == nullptr || (kv.first != "oracle" && first == &oracle->second.front().second))
                    first = &kv.second.front().second;
            out = *first;
            out.planners.clear();
            double total = 0.0;
            std::size_t maxRuns = 0;
            std::set<std::string> seenProps;
            for (const auto &kv : out.properties)
                seenProps.insert(kv.first);
            for (auto &kv : byLabel)
            {
                std::sort(kv.second.begin(), kv.second.end(),
                          [](const auto &a, const auto &b) { return a.first < b.first; });
                LogPlanner pl = kv.second.front().second.planners.at(0);
                pl.runs.clear();
                pl.progress.clear();
                for (const auto &rl : kv.second)
                {
                    const LogPlanner &src = rl.second.planners.at(0);
                    auto run = src.runs.at(0);
                    if (tOracle > 0)
                    {
                        auto it = run.find("exploration_time REAL");
                        if (it != run.end())
                        {
                            char b[64];
                            std::snprintf(b, sizeof b, "%.10g", std::stod(it->second) / tOracle);
                            run["t_over_oracle REAL"] = b;
                        }
                    }
                    pl.runs.push_back(run);
                    if (!src.progress.empty())
                        pl.progress.push_back(src.progress.at(0));
                    else if (!pl.progressNames.empty())
                        pl.progress.emplace_back();
                    total += std::stod(rl.second.totalDuration);
                    for (const auto &p : rl.second.properties)
                        if (seenProps.insert(p.first).second)
                            out.properties.push_back(p);
                }
                if (kv.first != "oracle")
                    maxRuns = std::max(maxRuns, kv.second.size());
                out.planners.push_back(std::move(pl));
            }
            if (tOracle > 0)
            {
                char b[64];
                std::snprintf(b, sizeof b, "%.10g", tOracle);
                out.properties.emplace_back("t_oracle REAL", b);
            }
            char b[64];
            std::snprintf(b, sizeof b, "%.6g", total);
            out.totalDuration = b;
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
