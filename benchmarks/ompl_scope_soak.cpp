/* ompl_scope_soak: many explorations in ONE process, resident memory after each, and a bound on
   its growth. The benchmark harness runs every exploration in its own child process, which hides
   leaks from its own memory column; a user who reuses the planners in a long-lived process (a
   ROS node, a study driver) does not get that protection, so this tool checks it. */
#include "harness/Cli.h"
#include "ompl_scope/sim/ExplorationSetup.h"
#include "ompl_scope/util/AtomicFile.h"
#include "ompl_scope/util/Error.h"

#include <malloc.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
    const char *kUsage =
        "usage: ompl_scope_soak --problems FILE... --planners a,b,... --rounds N [--maps DIR] [--seed S]\n"
        "                       [--time-limit S] [--max-growth F] [--out CSV]\n"
        "  Runs every planner on every problem N times in this process (round r uses seed S + r) and\n"
        "  prints the resident memory after each run; exits 1 when the median over the last round's\n"
        "  runs exceeds the median over round 2's by more than the fraction F (default 0.10).\n";

    struct Args
    {
        std::vector<std::string> problems, planners;
        std::string maps, out;
        int rounds{0};
        std::uint32_t seed{1};
        double timeLimit{0}, maxGrowth{0.10};
    };

    Args parse(int argc, char **argv)
    {
        using ompl_scope::InputError;
        using ompl_scope::harness::cliNumber;
        Args a;
        for (int i = 1; i < argc; ++i)
        {
            const std::string f = argv[i];
            auto value = [&]() { return ompl_scope::harness::cliValue(argc, argv, i); };
            if (f == "--problems")
            {
                while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
                    a.problems.push_back(argv[++i]);
            }
            else if (f == "--planners")
            {
                std::stringstream ss(value());
                for (std::string p; std::getline(ss, p, ',');)
                    if (!p.empty())
                        a.planners.push_back(p);
            }
            else if (f == "--rounds")
            {
                const double r = cliNumber(f, value());
                if (r < 2 || r > 100000 || r != (int)r)
                    throw InputError("command line", f, "expected an integer >= 2 (growth is measured from round 2)");
                a.rounds = (int)r;
            }
            else if (f == "--seed")
            {
                const double s = cliNumber(f, value());
                if (s < 0 || s > 4294967295.0 || s != (double)(std::uint32_t)s)
                    throw InputError("command line", f, "expected an integer in [0, 2^32)");
                a.seed = (std::uint32_t)s;
            }
            else if (f == "--time-limit")
            {
                a.timeLimit = cliNumber(f, value());
                if (a.timeLimit <= 0)
                    throw InputError("command line", f, "expected a positive number of seconds");
            }
            else if (f == "--max-growth")
            {
                a.maxGrowth = cliNumber(f, value());
                if (a.maxGrowth < 0)
                    throw InputError("command line", f, "expected a fraction >= 0");
            }
            else if (f == "--maps")
                a.maps = value();
            else if (f == "--out")
                a.out = value();
            else if (f == "--help" || f == "-h")
            {
                std::cout << kUsage;
                std::exit(0);
            }
            else
                throw InputError("command line", f, "unknown option");
        }
        if (a.problems.empty() || a.planners.empty() || a.rounds == 0)
            throw InputError("command line", "", "--problems, --planners and --rounds are required");
        return a;
    }

    // Resident set now (MB). malloc_trim first, so that memory the allocator keeps cached
    // but no object owns does not read as growth.
    double residentMb()
    {
        malloc_trim(0);
        std::ifstream in("/proc/self/statm");
        long pages = 0, resident = 0;
        in >> pages >> resident;
        return (double)resident * (double)sysconf(_SC_PAGESIZE) / (1024.0 * 1024.0);
    }
}  // namespace

int main(int argc, char **argv)
{
    using namespace ompl_scope;
    return harness::guardedMain(
        "ompl_scope_soak",
        [&]()
        {
            const Args a = parse(argc, argv);
            ompl::RNG::setSeed(a.seed == 0 ? 1 : a.seed);
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            std::ostringstream csv;
            csv << "index,round,problem,planner,seed,completed,terminated_by,exploration_time_s,coverage_m3,collisions,"
                   "resident_mb\n";
            std::printf("%s", csv.str().c_str());
            // A round's level is the median over its runs: what the allocator keeps after one run
            // swings by a megabyte or two either way (trimmed or not), a leak moves every run.
            double afterRound2 = 0, last = 0;
            int index = 0, failures = 0;
            for (int r = 1; r <= a.rounds; ++r)
            {
                std::vector<double> round;
                for (const auto &problem : a.problems)
                    for (const auto &name : a.planners)
                    {
                        SimOptions opt;
                        opt.deterministic = true;
                        opt.seed = a.seed + (std::uint32_t)(r - 1);
                        opt.time_limit_s = a.timeLimit;
                        opt.threads = 0;  // one process has the machine
                        double mb = 0;
                        std::string line;
                        {
                            ExplorationSetup setup(problem, a.maps, opt);
                            setup.setPlannerByName(name);
                            setup.setup();
                            const double limit =
                                (a.timeLimit > 0 ? a.timeLimit : setup.problem().time_limit) * 50.0 + 600.0;
                            setup.solve(limit);
                            const ExplorationResult &res = setup.explorationPlanner()->lastResult();
                            failures += res.collisions > 0 ? 1 : 0;
                            char b[512];
                            std::snprintf(b, sizeof b, "%d,%d,%s,%s,%u,%d,%s,%.3f,%.2f,%zu", ++index, r,
                                          setup.problem().name.c_str(), name.c_str(), opt.seed, (int)res.completed,
                                          res.terminated_by.c_str(), res.exploration_time_s, res.coverage_m3,
                                          res.collisions);
                            line = b;
                        }  // everything of this run is released here
                        mb = residentMb();
                        char b[64];
                        std::snprintf(b, sizeof b, ",%.1f\n", mb);
                        line += b;
                        csv << line;
                        std::printf("%s", line.c_str());
                        std::fflush(stdout);
                        round.push_back(mb);
                    }
                std::sort(round.begin(), round.end());
                const std::size_t h = round.size() / 2;
                last = round.size() % 2 ? round[h] : 0.5 * (round[h - 1] + round[h]);
                if (r == 2)
                    afterRound2 = last;
            }
            if (!a.out.empty())
                writeFileAtomically(a.out, [&](std::ostream &o) { o << csv.str(); });
            const double growth = afterRound2 > 0 ? last / afterRound2 - 1.0 : 0.0;
            std::fprintf(
                stderr,
                "[soak] resident, median over round 2: %.1f MB, over round %d: %.1f MB (%+.1f %%, bound %.1f %%)\n",
                afterRound2, a.rounds, last, 100.0 * growth, 100.0 * a.maxGrowth);
            if (failures > 0)
            {
                std::fprintf(stderr, "[soak] %d runs touched the truth\n", failures);
                return 1;
            }
            return growth > a.maxGrowth ? 1 : 0;
        });
}
