/* Micro-benchmarks of the per-frame perception path: depth capture, map integration (with the
   OctoMap mirror), frontier update, and the whole frame, replayed along a real flight.

   The flight is a 20 s deterministic nearest_frontier run on problems/office.yaml, or on the
   problem in OMPL_SCOPE_BENCH_PROBLEM with its scene files in OMPL_SCOPE_BENCH_MAPS (e.g. the
   EPEE scenes in ../shared/maps); OMPL_SCOPE_BENCH_POSES=trajectory.csv of a run replays
   that run's poses instead of flying. Each iteration of a BM_Frame* benchmark is one 15 Hz frame
   of the flight (in order, restarting from an empty map at its end), so its time per iteration is
   the per-frame cost the simulator pays; the 10x real-time budget of a whole frame is
   1000 / 15 / 10 = 6.7 ms. OMPL_SCOPE_BENCH_ITERATIONS=N fixes the iterations of the BM_Frame*
   benchmarks, for instruction counts: e.g. with N = the flight's frames,
   valgrind --tool=callgrind --toggle-collect='*senseFrame*' --toggle-collect='*mapFrame*'
   --toggle-collect='*frontierFrame*' bench_perception --benchmark_filter='BM_Frame$', and divide
   each function's inclusive count by N. */
#include "ompl_scope/frontier/Frontier.h"
#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/mapping/OctomapMirror.h"
#include "ompl_scope/sensing/DepthCamera.h"
#include "ompl_scope/sim/ExplorationSetup.h"
#include "ompl_scope/world/Problem.h"

#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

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

    /** The poses of a short real flight, with the scene it flew in. */
    struct Flight
    {
        std::unique_ptr<ExplorationSetup> setup;
        std::vector<FlownSample> poses;
        Flight()
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            const char *file = std::getenv("OMPL_SCOPE_BENCH_PROBLEM");
            const char *maps = std::getenv("OMPL_SCOPE_BENCH_MAPS");
            const char *posesFile = std::getenv("OMPL_SCOPE_BENCH_POSES");
            SimOptions opt;
            opt.deterministic = true;
            opt.time_limit_s = 20.0;
            setup = std::make_unique<ExplorationSetup>(file ? file : OMPL_SCOPE_SOURCE_DIR "/problems/office.yaml",
                                                       maps ? maps : "", opt);
            if (posesFile)
            {
                // trajectory.csv of a run: t,x,y,z,yaw,vx,vy,vz
                std::ifstream in(posesFile);
                std::string line;
                std::getline(in, line);
                while (std::getline(in, line))
                {
                    std::replace(line.begin(), line.end(), ',', ' ');
                    std::istringstream ls(line);
                    FlownSample s{};
                    if (ls >> s.t >> s.p.x() >> s.p.y() >> s.p.z() >> s.yaw)
                        poses.push_back(s);
                }
                if (poses.empty())
                    throw std::runtime_error(std::string(posesFile) + ": no poses");
                return;
            }
            setup->setPlannerByName("nearest_frontier");
            setup->setup();
            setup->solve(600.0);
            poses = setup->explorationPlanner()->lastResult().trajectory;
        }
        const Problem &problem() const { return setup->problem(); }
        const TruthGrid &truth() const { return *setup->simulator().scene().truth; }
    };
    Flight &flight()
    {
        static Flight f;
        return f;
    }

    /** Perception state of a fresh run, replaying the flight's frames in order. */
    struct Replay
    {
        const Flight &f;
        DepthCamera camera;
        ExplorationMap map;
        OctomapMirror mirror;
        FrontierManager frontier;
        std::size_t next{0};
        explicit Replay(const Flight &fl)
          : f(fl)
          , camera(fl.problem().sensor)
          , map(GridGeometry::fromBox(fl.problem().map_bounds, fl.problem().resolution), fl.problem().task_box)
          , mirror(map)
          , frontier(map, camera, fl.problem().vehicle.radius)
        {
            map.trackClearance(fl.problem().vehicle.radius);
        }
        void restart()
        {
            map.reset();
            mirror.reset();
            frontier.reset();
            next = 0;
        }
        const FlownSample &pose()
        {
            if (next == f.poses.size())
                restart();
            return f.poses[next++];
        }
    };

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

    // The three stages of a frame, out of line so that callgrind can count each
    // (--toggle-collect='*senseFrame*' and so on).
    [[gnu::noinline]] DepthFrame senseFrame(Replay &r, const FlownSample &s)
    {
        return r.camera.capture(r.f.truth(), s.p, s.yaw);
    }
    [[gnu::noinline]] const MapUpdate &mapFrame(Replay &r, const DepthFrame &frame)
    {
        const MapUpdate &u = r.map.integrate(frame);
        r.mirror.apply(u);
        return u;
    }
    [[gnu::noinline]] void frontierFrame(Replay &r, const MapUpdate &u)
    {
        r.frontier.update(u);
    }

    /** Sensing of one frame of the flight. */
    void BM_FrameSensing(benchmark::State &state)
    {
        Replay r(flight());
        for (auto _ : state)
        {
            DepthFrame fr = senseFrame(r, r.pose());
            benchmark::DoNotOptimize(fr.ends.data());
        }
    }

    /** Mapping of one frame of the flight: integrate and the OctoMap mirror (sensing untimed). */
    void BM_FrameMapping(benchmark::State &state)
    {
        Replay r(flight());
        for (auto _ : state)
        {
            state.PauseTiming();
            const DepthFrame fr = senseFrame(r, r.pose());
            state.ResumeTiming();
            mapFrame(r, fr);
        }
    }

    /** Frontier update of one frame of the flight (sensing and mapping untimed). */
    void BM_FrameFrontier(benchmark::State &state)
    {
        Replay r(flight());
        for (auto _ : state)
        {
            state.PauseTiming();
            const MapUpdate &u = mapFrame(r, senseFrame(r, r.pose()));
            state.ResumeTiming();
            frontierFrame(r, u);
        }
    }

    /** One whole frame of the flight: sensing, mapping, mirror, frontier. */
    void BM_Frame(benchmark::State &state)
    {
        Replay r(flight());
        for (auto _ : state)
            frontierFrame(r, mapFrame(r, senseFrame(r, r.pose())));
        state.counters["frames"] = (double)r.f.poses.size();
    }
}  // namespace

int main(int argc, char **argv)
{
    const char *iters = std::getenv("OMPL_SCOPE_BENCH_ITERATIONS");
    const std::pair<const char *, void (*)(benchmark::State &)> frames[] = {{"BM_FrameSensing", BM_FrameSensing},
                                                                            {"BM_FrameMapping", BM_FrameMapping},
                                                                            {"BM_FrameFrontier", BM_FrameFrontier},
                                                                            {"BM_Frame", BM_Frame}};
    for (const auto &f : frames)
    {
        auto *b = benchmark::RegisterBenchmark(f.first, f.second)->Unit(benchmark::kMillisecond);
        if (iters)
            b->Iterations(std::atol(iters));
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
