/* ompl_scope_tsp FILE [--open-from K] [--seed S]: solves a TSPLIB instance with the TSP stage.
   Prints the cost on the first line and the tour (1-based node ids) on the second.
   Exit status: 0 ok, 2 bad input or usage, 1 internal error. */
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "ompl_scope/tsp/Solver.h"
#include "ompl_scope/tsp/Tsplib.h"
#include "ompl_scope/util/Error.h"

namespace
{
    const char *kUsage = "usage: ompl_scope_tsp FILE [--open-from K] [--seed S]";

    /** Parses a non-negative integer option value or throws InputError naming the option. */
    long parseCount(const std::string &file, const std::string &option, const char *text)
    {
        if (text == nullptr)
            throw ompl_scope::InputError(file, option, "missing value");
        char *end = nullptr;
        const long v = std::strtol(text, &end, 10);
        if (end == text || *end != '\0' || v < 0 || v > 4294967295L)
            throw ompl_scope::InputError(file, option,
                                         std::string("expected a non-negative integer, got '") + text + "'");
        return v;
    }
}  // namespace

int main(int argc, char **argv)
{
    std::string file;
    try
    {
        long openFrom = -1;
        ompl_scope::tsp::SolverOptions options;
        for (int i = 1; i < argc; ++i)
        {
            const std::string arg = argv[i];
            if (arg == "--help" || arg == "-h")
            {
                std::cout << kUsage << "\n";
                return 0;
            }
            if (arg == "--open-from" || arg == "--seed")
            {
                const long v = parseCount(file.empty() ? "<args>" : file, arg, i + 1 < argc ? argv[i + 1] : nullptr);
                ++i;
                if (arg == "--seed")
                    options.seed = (std::uint32_t)v;
                else
                    openFrom = v;
            }
            else if (!arg.empty() && arg[0] == '-')
                throw ompl_scope::InputError(file.empty() ? "<args>" : file, arg,
                                             std::string("unknown option (") + kUsage + ")");
            else if (file.empty())
                file = arg;
            else
                throw ompl_scope::InputError(file, arg, std::string("unexpected second file (") + kUsage + ")");
        }
        if (file.empty())
            throw ompl_scope::InputError("<args>", "FILE", std::string("missing (") + kUsage + ")");
        const ompl_scope::tsp::TsplibInstance instance = ompl_scope::tsp::readTsplib(file);
        const int n = instance.costs.size();
        if (openFrom == 0 || openFrom > n)
            throw ompl_scope::InputError(
                file, "--open-from",
                "expected a node in 1.." + std::to_string(n) + ", got " + std::to_string(openFrom));
        const ompl_scope::tsp::Tour tour =
            openFrom > 0 ? ompl_scope::tsp::solveOpenPath(instance.costs, (int)openFrom - 1, options) :
                           ompl_scope::tsp::solveTour(instance.costs, options);
        std::ostringstream out;
        out.precision(15);
        out << tour.cost << "\n";
        for (std::size_t k = 0; k < tour.order.size(); ++k)
            out << (k ? " " : "") << tour.order[k] + 1;
        out << "\n";
        std::cout << out.str() << std::flush;
        return std::cout ? 0 : 1;
    }
    catch (const ompl_scope::InputError &e)
    {
        std::cerr << "ompl_scope_tsp: " << e.what() << "\n";
        return 2;
    }
    catch (const std::exception &e)
    {
        std::cerr << "ompl_scope_tsp: " << (file.empty() ? "<args>" : file) << ": internal error: " << e.what() << "\n";
        return 1;
    }
}
