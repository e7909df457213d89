/* Micro-benchmarks of the per-frame perception path: depth capture, map integration, frontier. */
#include "ompl_scope/frontier/Frontier.h"
#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/sensing/DepthCamera.h"
#include "ompl_scope/world/Problem.h"

#include <benchmark/benchmark.h>

namespace
{
    using namespace ompl_scope;

    struct Fixture
    {
        Problem problem;
        Scene scene;
        Fixture()
        {
            problem = loadProblem(OMPL_SCOPE_SOURCE_DIR "/problems/office.yaml");
            scene = buildScene(problem);
        }
    };
    Fixture &fixture()
    {
        static Fixture f;  // built once per benchmark process
        return f;
    }

    void BM_Capture(benchmark::State &state)
    {
        Fixture &f = fixture();
        DepthCamera cam(f.problem.sensor);
        double yaw = 0;
        for (auto _ : state)
        {
            DepthFrame fr = cam.capture(*f.scene.truth, f.problem.start, yaw);
            benchmark::DoNotOptimize(fr.ends.data());
            yaw += 0.3;
        }
    }
    BENCHMARK(BM_Capture)->Unit(benchmark::kMillisecond);

    void BM_Integrate(benchmark::State &state)
    {
        Fixture &f = fixture();
        DepthCamera cam(f.problem.sensor);
        ExplorationMap map(GridGeometry::fromBox(f.problem.map_bounds, f.problem.resolution), f.problem.task_box);
        if (state.range(0))
            map.trackClearance(0.2);
        std::vector<DepthFrame> frames;
        for (int i = 0; i < 16; ++i)
            frames.push_back(cam.capture(*f.scene.truth, f.problem.start, i * 0.4));
        std::size_t k = 0;
        for (auto _ : state)
        {
            const MapUpdate &u = map.integrate(frames[k++ % frames.size()]);
            benchmark::DoNotOptimize(u.changed.size());
        }
    }
    BENCHMARK(BM_Integrate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
