/* The lattice A* as FUEL's cost matrix runs it (0.4 m lattice, heuristic weight 1e4, node tests
   only, 1000 expansions), on the fully known map of problems/maze.yaml: every pair of 24 free
   points spread over the maze (seeded), so most pairs are a bounded search round the walls. One
   iteration is the 276 searches; its time is what one full FUEL replan over that many pairs pays.
   For instruction counts: valgrind --tool=callgrind --toggle-collect='*PathSearch::search*'
   bench_path_search --benchmark_min_time=0 (one iteration and the counts of its searches). */
#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/mapping/OctomapMirror.h"
#include "ompl_scope/trajectory/PathSearch.h"
#include "ompl_scope/world/Problem.h"

#include <benchmark/benchmark.h>
#include <ompl/base/SpaceInformation.h>

#include <random>

namespace
{
    using namespace ompl_scope;

    /** The maze's truth as a fully known map, with the vehicle's checker on it. */
    struct KnownMaze
    {
        Problem problem{loadProblem(OMPL_SCOPE_SOURCE_DIR "/problems/maze.yaml")};
        Scene scene{buildScene(problem)};
        ExplorationMap map{scene.truth->geometry(), problem.task_box};
        OctomapMirror mirror{map};
        ompl::base::SpaceInformationPtr si{
            std::make_shared<ompl::base::SpaceInformation>(makeExplorationStateSpace(problem.map_bounds))};
        std::shared_ptr<MapValidityChecker> checker;
        std::vector<Eigen::Vector3d> points;
        KnownMaze()
        {
            map.trackClearance(problem.vehicle.radius);
            const GridGeometry &g = map.geometry();
            for (std::size_t i = 0; i < g.size(); ++i)
            {
                const Cell c = g.cellOfIndex(i);
                map.set(c, scene.truth->occupied(c) ? Voxel::Occupied : Voxel::Free);
            }
            mirror.apply(map.commit());
            checker = std::make_shared<MapValidityChecker>(si, map, mirror, problem.vehicle.radius);
            checker->setSearchWallGuard(false);
            std::mt19937 rng(7);
            const Box3 &b = problem.task_box;
            std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y());
            while (points.size() < 24)
            {
                const auto s = checker->searchStart(Eigen::Vector3d(ux(rng), uy(rng), 1.0));
                if (s && checker->isFreeInGrid(*s))
                    points.push_back(*s);
            }
        }
    };

    /** The 276 searches; bounded to the map's grid when state.range(0) is 1 (the dense node index). */
    void BM_FuelCostSearches(benchmark::State &state)
    {
        static KnownMaze w;
        const MapValidityChecker &c = *w.checker;
        PathSearch search([&c](const Eigen::Vector3d &p) { return c.isFreeInGrid(p); },
                          [&c](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
                          { return c.segmentFreeInGrid(a, b); });
        search.params().step = 0.4;
        search.params().heuristic_weight = 1e4;
        search.params().check_edges = false;
        search.params().max_expansions = 1000;
        search.params().time_budget = 1e12;
        if (state.range(0) == 1)
            search.params().bounds = w.map.geometry().bounds();
        std::size_t found = 0, expansions = 0;
        for (auto _ : state)
        {
            found = expansions = 0;
            for (std::size_t i = 0; i < w.points.size(); ++i)
                for (std::size_t j = i + 1; j < w.points.size(); ++j)
                {
                    found += search.search(w.points[i], w.points[j]).has_value();
                    expansions += search.stats().expansions;
                }
        }
        state.counters["found"] = (double)found;
        state.counters["expansions"] = (double)expansions;
    }
    BENCHMARK(BM_FuelCostSearches)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
