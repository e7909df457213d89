/* Heuristic TSP on random Euclidean instances: time per solve and gap to a strong reference. */
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "ompl_scope/tsp/Solver.h"

using namespace ompl_scope::tsp;

namespace
{
    CostMatrix instance(int n)
    {
        std::mt19937 gen(1000 + n);
        std::uniform_real_distribution<double> u(0.0, 1000.0);
        std::vector<std::array<double, 2>> pts(n);
        for (auto &p : pts)
            p = {u(gen), u(gen)};
        return CostMatrix::euclidean(pts);
    }

    /** Best tour cost over 50 restarts (computed once per n, outside the timed loop). */
    double reference(int n, const CostMatrix &c)
    {
        static std::map<int, double> cache;
        auto it = cache.find(n);
        if (it != cache.end())
            return it->second;
        SolverOptions many;
        many.restarts = 50;
        return cache[n] = solveTour(c, many).cost;
    }

    void BM_TspHeuristic(benchmark::State &state)
    {
        const int n = (int)state.range(0);
        const CostMatrix c = instance(n);
        const double ref = reference(n, c);
        SolverOptions options;  // defaults: 4 restarts; n > exactLimit, so always the heuristic
        double gapSum = 0.0;
        std::uint32_t seed = 1;
        for (auto _ : state)
        {
            options.seed = seed++;
            const Tour t = solveTour(c, options);
            benchmark::DoNotOptimize(t.cost);
            gapSum += (t.cost - ref) / ref;
        }
        state.counters["gap_pct"] = 100.0 * gapSum / (double)state.iterations();
    }
}  // namespace

BENCHMARK(BM_TspHeuristic)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
