/* Time parameterisation of a typical 17 m path with four corners (free space), the case
   tests/trajectory/test_time_parameterization.cpp checks for behaviour. */
#include <benchmark/benchmark.h>

#include "ompl_scope/trajectory/TimeParameterization.h"

using namespace ompl_scope;

namespace
{
    void BM_TimeParameterization(benchmark::State &state)
    {
        const VehicleLimits lim;
        TimeParameterization tp([](const Eigen::Vector3d &, const Eigen::Vector3d &) { return true; }, lim);
        const Waypoints w{{0, 0, 1}, {4, 1, 1}, {6, 5, 1.5}, {10, 6, 1.5}, {12, 10, 1}};
        double duration = 0.0;
        for (auto _ : state)
        {
            auto tr = tp.compute(w, Eigen::Vector3d(1, -1, 0), 0.0, 1.0);
            if (!tr)
            {
                state.SkipWithError("no trajectory");
                break;
            }
            duration = tr->duration();
            benchmark::DoNotOptimize(duration);
        }
        state.counters["flight_s"] = duration;
    }
    BENCHMARK(BM_TimeParameterization)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
