/* ompl_scope_explore: one exploration run of one planner on one problem. */
#include "harness/Cli.h"
#include "harness/ReplayWriter.h"
#include "harness/RunOutputs.h"
#include "ompl_scope/sim/ExplorationSetup.h"
#include "ompl_scope/util/Error.h"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace
{
    const char *kUsage =
        "usage: ompl_scope_explore --problem FILE --planner NAME [--seed N] [--deterministic]\n"
        "                          [--time-limit S] [--maps DIR] [--param key=value ...] [--threads N]\n"
        "                          [--no-replay] --out DIR\n";

    struct Args
    {
        std::string problem, planner, maps, out;
        std::uint32_t seed{1};
        bool deterministic{false};
        bool replay{true};
        double timeLimit{0};
        unsigned threads{0};  // all cores: one exploration has the machine
        std::vector<std::string> params;
    };

    Args parse(int argc, char **argv)
    {
        Args a;
        for (int i = 1; i < argc; ++i)
        {
            const std::string f = argv[i];
            auto value = [&]() { return ompl_scope::harness::cliValue(argc, argv, i); };
            if (f == "--problem")
                a.problem = value();
            else if (f == "--planner")
                a.planner = value();
            else if (f == "--maps")
                a.maps = value();
            else if (f == "--out")
                a.out = value();
            else if (f == "--seed")
            {
                const double s = ompl_scope::harness::cliNumber(f, value());
                if (s < 0 || s > 4294967295.0 || s != (double)(std::uint32_t)s)
                    throw ompl_scope::InputError("command line", f, "expected an integer in [0, 2^32)");
                a.seed = (std::uint32_t)s;
            }
            else if (f == "--deterministic")
                a.deterministic = true;
            else if (f == "--no-replay")
                a.replay = false;
            else if (f == "--time-limit")
            {
                a.timeLimit = ompl_scope::harness::cliNumber(f, value());
                if (a.timeLimit <= 0)
                    throw ompl_scope::InputError("command line", f, "expected a positive number of seconds");
            }
            else if (f == "--param")
                a.params.push_back(value());
            else if (f == "--threads")
            {
                const double n = ompl_scope::harness::cliNumber(f, value());
                if (n < 0 || n > 256 || n != (double)(unsigned)n)
                    throw ompl_scope::InputError("command line", f, "expected an integer in [0, 256] (0: all cores)");
                a.threads = (unsigned)n;
            }
            else if (f == "--help" || f == "-h")
            {
                std::cout << kUsage;
                std::exit(0);
            }
            else
                throw ompl_scope::InputError("command line", f, "unknown option");
        }
        if (a.problem.empty() || a.planner.empty() || a.out.empty())
            throw ompl_scope::InputError("command line", "", "--problem, --planner and --out are required");
        return a;
    }
}  // namespace

int main(int argc, char **argv)
{
    using namespace ompl_scope;
    return harness::guardedMain(
        "ompl_scope_explore",
        [&]()
        {
            const Args a = parse(argc, argv);
            ompl::RNG::setSeed(a.seed == 0 ? 1 : a.seed);  // before any RNG exists
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            SimOptions opt;
            opt.deterministic = a.deterministic;
            opt.seed = a.seed;
            opt.time_limit_s = a.timeLimit;
            opt.threads = a.threads;
            opt.progress = [](double t, double cov)
            {
                std::fprintf(stderr, "\r[explore] t = %6.1f s  coverage = %8.1f m^3", t, cov);
                std::fflush(stderr);
            };
            // Everything that can reject the input happens before the output folder exists.
            ExplorationSetup setup(a.problem, a.maps, opt);
            auto planner = setup.setPlannerByName(a.planner);
            applyPlannerParams(*planner, a.params);
            setup.setup();
            harness::ReplayRecorder recorder(setup.simulator(), *setup.explorationPlanner());
            harness::ReplayAssets assets;
            if (a.replay)
            {
                assets = harness::ReplayAssets::load();
                recorder.attach(setup.simulator());
            }
            const double limit = (a.timeLimit > 0 ? a.timeLimit : setup.problem().time_limit) * 50.0 + 600.0;
            setup.solve(limit);  // the wall-clock ptc only guards against a hung run
            std::fprintf(stderr, "\n");
            auto *ep = setup.explorationPlanner();
            const ExplorationResult &r = ep->lastResult();
            RunInfo info{setup.problem().name, a.planner, a.seed, a.deterministic};
            if (a.replay)
                harness::reportReplay(
                    "explore", harness::writeReplay(a.out, assets, info, r, setup.simulator(), *ep, recorder), r);
            writeRunOutputs(a.out, info, r, setup.simulator(), *ep);
            std::printf("%s", summaryJson(info, r).c_str());
            return 0;
        });
}
