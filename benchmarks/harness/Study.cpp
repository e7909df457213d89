#include "harness/Study.h"

#include "harness/OmplLog.h"
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/Problem.h"

#include <cstdio>
#include <filesystem>

namespace ompl_scope
{
    namespace harness
    {
        std::string problemName(const std::string &file, const std::string &maps)
        {
            return loadProblem(file, maps).name;
        }

        std::vector<Job> enumerateJobs(const StudyOptions &o)
        {
            std::vector<Job> jobs;
            for (const auto &file : o.problems)
            {
                const std::string name = problemName(file, o.maps);
                for (int r = 0; r < o.runs; ++r)
                    for (const auto &p : o.planners)
                    {
                        Job j;
                        j.problemFile = file;
                        j.problem = name;
                        j.planner = p;
                        j.run = r;
                        j.seed = o.seed + (std::uint32_t)r;
                        j.timeLimit = o.timeLimit;
                        j.deterministic = !o.wallClock;
                        j.replay = o.replay;
                        j.dir = runDir(o.out, name, p.label, r);
                        jobs.push_back(std::move(j));
                    }
            }
            return jobs;
        }

        std::vector<Job> shard(const std::vector<Job> &all, int i, int n)
        {
            std::vector<Job> out;
            for (std::size_t k = 0; k < all.size(); ++k)
                if ((int)(k % (std::size_t)n) == i - 1)
                    out.push_back(all[k]);
            return out;
        }

        Job oracleJob(const StudyOptions &o, const std::string &problemFile)
        {
            Job j;
            j.problemFile = problemFile;
            j.problem = problemName(problemFile, o.maps);
            j.planner = PlannerSpec{"oracle", "oracle", {}};
            j.run = 0;
            j.seed = 1;
            j.timeLimit = 0;  // T_oracle is the full exploration, whatever the study's limit
            j.deterministic = true;
            j.replay = o.replay;
            j.dir = runDir(o.out, j.problem, "oracle", 0);
            return j;
        }

        std::string runDir(const std::string &out, const std::string &problem, const std::string &label, int run)
        {
            return (std::filesystem::path(out) / "runs" / problem / label / std::to_string(run)).string();
        }

        std::string recordPath(const std::string &dir)
        {
            return (std::filesystem::path(dir) / "record.log").string();
        }

        std::vector<PlannerSpec> parsePlanners(const std::string &list)
        {
            std::vector<PlannerSpec> out;
            std::size_t pos = 0;
            while (pos <= list.size())
            {
                const auto comma = list.find(',', pos);
                const std::string tok = list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
                pos = comma == std::string::npos ? list.size() + 1 : comma + 1;
                if (tok.empty())
                    continue;
                PlannerSpec s;
                const auto eq = tok.find('=');
                s.label = tok.substr(0, eq);
                s.base = eq == std::string::npos ? tok : tok.substr(eq + 1);
                if (!sqlSafeName(s.label))
                    throw InputError("--planners", s.label, "labels must be lower-case words of [a-z0-9_]");
                for (const auto &o : out)
                    if (o.label == s.label)
                        throw InputError("--planners", s.label, "label given twice");
                out.push_back(s);
            }
            if (out.empty())
                throw InputError("--planners", list, "expected a comma-separated list of planners");
            return out;
        }

        void parseShard(const std::string &s, int &i, int &n)
        {
            if (std::sscanf(s.c_str(), "%d/%d", &i, &n) != 2 || n < 1 || i < 1 || i > n)
                throw InputError("--shard", s, "expected i/N with 1 <= i <= N");
        }

        std::string fnv1a(const std::string &text)
        {
            std::uint64_t h = 1469598103934665603ull;
            for (unsigned char c : text)
            {
                h ^= c;
                h *= 1099511628211ull;
            }
            char b[17];
            std::snprintf(b, sizeof b, "%016llx", (unsigned long long)h);
            return b;
        }
    }  // namespace harness
}  // namespace ompl_scope
