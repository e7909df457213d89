// Downstream use of an installed ompl_scope: (a) SCOPE explores a procedural maze through
// ExplorationSetup, (b) ompl::tools::Benchmark compares two of the library's planners.
// Usage: downstream_example [benchmark.log] [simulated seconds per run]
#include <ompl_scope/sim/ExplorationSetup.h>

#include <ompl/tools/benchmark/Benchmark.h>

#include <cstdlib>
#include <iostream>

int main(int argc, char **argv)
{
    const std::string log = argc > 1 ? argv[1] : "downstream.log";
    ompl_scope::Problem problem;  // a 3 x 3 maze generated in memory: no scene files needed
    problem.name = "downstream_maze";
    problem.scene.generator = "maze";
    problem.scene.params = {{"cells_x", 3}, {"cells_y", 3}};
    problem.map_bounds = {{-4.5, -4.5, -0.5}, {4.5, 4.5, 3.5}};
    problem.task_box = {{-3.4, -3.4, 0.0}, {3.4, 3.4, 2.5}};
    problem.start = {0.0, 0.0, 1.0};
    problem.sensor.width = 40;  // a coarse camera keeps the example quick
    problem.sensor.height = 30;
    ompl_scope::SimOptions options;
    options.deterministic = true;  // fixed planning charge: the same output on every machine
    options.time_limit_s = argc > 2 ? std::atof(argv[2]) : 30.0;
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

    // (a) One exploration with SCOPE. solve()'s argument is a wall-clock guard; the run itself
    // ends on the simulated time limit or when nothing reachable is left to explore.
    ompl_scope::ExplorationSetup setup(problem, options);
    setup.setPlannerByName("scope");
    const ompl::base::PlannerStatus status = setup.solve(600.0);
    const ompl_scope::ExplorationResult &r = setup.explorationPlanner()->lastResult();
    std::cout << "scope: status " << status.asString() << ", terminated_by " << r.terminated_by << ", coverage "
              << r.coverage_m3 << " of " << r.task_box_volume_m3 << " m^3, path length " << r.path_length_m
              << " m, time " << r.exploration_time_s << " s, collisions " << r.collisions << std::endl;

    // (b) Benchmark: planners are allocated by name on the setup's SpaceInformation.
    const ompl_scope::PlannerRegistry registry = ompl_scope::PlannerRegistry::builtin();
    ompl::tools::Benchmark benchmark(setup, problem.name);
    benchmark.addPlannerAllocator(registry.allocator("nearest_frontier"));
    benchmark.addPlannerAllocator(registry.allocator("fuel"));
    ompl::tools::Benchmark::Request request(600.0, 8192.0, 1);
    request.displayProgress = false;
    request.saveConsoleOutput = false;  // otherwise Benchmark writes <host>_<date>.console into the cwd
    request.simplify = false;           // the flown path is the result; do not rewrite it
    benchmark.benchmark(request);
    if (!benchmark.saveResultsToFile(log.c_str()))
        return 1;
    for (const auto &pl : benchmark.getRecordedExperimentData().planners)
        std::cout << "benchmark: " << pl.name << " runs " << pl.runs.size() << " solved "
                  << (pl.runs.empty() ? "?" : pl.runs[0].at("solved BOOLEAN")) << "\n";
    std::cout << "benchmark log: " << log << "\n";
    return 0;
}
