#include "harness/RunOne.h"

#include "harness/Assemble.h"
#include "harness/OmplLog.h"
#include "harness/ReplayWriter.h"
#include "harness/RunOutputs.h"
#include "ompl_scope/sim/ExplorationSetup.h"
#include "ompl_scope/util/AtomicFile.h"
#include "ompl_scope/util/Error.h"
#include "ompl_scope/util/PeakMemory.h"
#include "ompl_scope/world/Observability.h"

#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace ompl_scope
{
    namespace harness
    {
        namespace
        {
            std::string num(double v)
            {
                if (!std::isfinite(v))
                    return "";
                char b[64];
                std::snprintf(b, sizeof b, "%.10g", v);
                return b;
            }

            /** Exploration metrics as run properties. Every name is an SQL-safe word that says what
                it is and ends in its unit; none is an experiment or progress property's name too
                (Planner Arena joins the three tables, and a shared name hides one of them). */
            void addProperties(ompl::tools::Benchmark::RunProperties &run, const Job &job, const ExplorationResult &r)
            {
                const SeriesStats plan = SeriesStats::of(r.planning_ms), total = SeriesStats::of(r.total_ms);
                run["exploration_completed BOOLEAN"] = r.completed ? "1" : "0";
                run["terminated_by VARCHAR(32)"] = r.terminated_by;
                run["exploration_time_s REAL"] = num(r.exploration_time_s);
                run["wall_time_s REAL"] = num(r.wall_time_s);
                run["planning_time_mean_ms REAL"] = num(plan.mean);
                run["planning_time_std_ms REAL"] = num(plan.std);
                run["planning_time_p95_ms REAL"] = num(plan.p95);
                run["planning_time_max_ms REAL"] = num(plan.max);
                // Iterations that planned anew (without the planner's Keep answers).
                const SeriesStats replan = SeriesStats::of(r.replan_ms);
                run["replans INTEGER"] = std::to_string(r.replan_ms.size());
                run["replan_time_mean_ms REAL"] = num(replan.mean);
                run["replan_time_p95_ms REAL"] = num(replan.p95);
                run["cycle_time_mean_ms REAL"] = num(total.mean);
                for (const auto &kv : r.stage_ms)
                    run["stage_" + sqlName(kv.first) + "_mean_ms REAL"] =
                        num(r.iterations ? kv.second.first / r.iterations : 0.0);
                for (const auto &kv : r.perception_ms)
                    run["perception_" + sqlName(kv.first) + "_mean_ms REAL"] =
                        num(r.frames ? kv.second / r.frames : 0.0);
                run["flight_speed_mps REAL"] = num(r.meanSpeed());
                run["path_length_m REAL"] = num(r.path_length_m);
                run["final_coverage_m3 REAL"] = num(r.coverage_m3);
                run["final_coverage_task_box_fraction REAL"] =
                    num(r.task_box_volume_m3 > 0 ? r.coverage_m3 / r.task_box_volume_m3 : 0.0);
                run["collisions INTEGER"] = std::to_string(r.collisions);
                run["planning_iterations INTEGER"] = std::to_string(r.iterations);
                run["frames INTEGER"] = std::to_string(r.frames);
                run["failed_goals INTEGER"] = std::to_string(r.failed_goals);
                run["blocked_paths INTEGER"] = std::to_string(r.blocked_paths);
                run["brakes INTEGER"] = std::to_string(r.brakes);
                run["path_brakes INTEGER"] = std::to_string(r.path_brakes);
                run["frontier_cells_left INTEGER"] = std::to_string(r.frontier_cells_left);
                run["loiters INTEGER"] = std::to_string(r.loiters);
                run["alternations INTEGER"] = std::to_string(r.alternations);
                run["peak_rss_mb REAL"] = num(r.peak_rss_mb);
                run["run_index INTEGER"] = std::to_string(job.run);
                run["run_seed INTEGER"] = std::to_string(job.seed);
            }

            /** Progress over simulated time on the grid t = 0, 1, 2, ... s (the state at the last
                frame at or before each t), then the final state at the run's exploration time:
                unlike Benchmark's wall-clock polling it repeats exactly in deterministic mode (but
                for the planning time, a wall-clock measure), and the assembled log extends every
                run to a common horizon (padProgress). */
            void replaceProgress(LogPlanner &pl, const ExplorationResult &r)
            {
                pl.progressNames = progressNames();
                const double box = r.task_box_volume_m3 > 0 ? r.task_box_volume_m3 : 1.0;
                auto sample = [&](double t, double cov, double path, double plan, std::size_t frontier) {
                    return std::vector<std::string>{num(t),    num(cov),  num(cov / box),
                                                    num(path), num(plan), std::to_string(frontier)};
                };
                std::vector<std::vector<std::string>> samples;
                const double end = r.exploration_time_s;
                std::size_t i = 0;
                for (double k = 0.0; k < end - 1e-6 && !r.progress.empty(); k += 1.0)
                {
                    while (i + 1 < r.progress.size() && r.progress[i + 1].t <= k + 1e-9)
                        ++i;
                    const ProgressSample &p = r.progress[i];
                    samples.push_back(sample(k, p.coverage_m3, p.path_length_m, p.planning_s, p.frontier_cells));
                }
                double planning = 0.0;
                for (double ms : r.planning_ms)
                    planning += ms / 1000.0;
                samples.push_back(sample(end, r.coverage_m3, r.path_length_m, planning, r.frontier_cells_left));
                pl.progress = {samples};
            }

            void writeExtras(const std::string &dir, const ExplorationResult &r, const Simulator &sim)
            {
                writeFileAtomically((std::filesystem::path(dir) / "planning_ms.csv").string(),
                                    [&](std::ostream &o)
                                    {
                                        o << "iteration,planning_ms,total_ms\n";
                                        for (std::size_t i = 0; i < r.planning_ms.size(); ++i)
                                            o << i << ',' << num(r.planning_ms[i]) << ','
                                              << (i < r.total_ms.size() ? num(r.total_ms[i]) : "") << "\n";
                                    });
                const GridGeometry &g = sim.map().geometry();
                const Box3 &tb = sim.problem().task_box;
                writeFileAtomically((std::filesystem::path(dir) / "map_meta.json").string(),
                                    [&](std::ostream &o)
                                    {
                                        o << "{\"origin\": [" << num(g.origin.x()) << ", " << num(g.origin.y()) << ", "
                                          << num(g.origin.z()) << "], \"resolution\": " << num(g.res) << ", \"dims\": ["
                                          << g.dims.x() << ", " << g.dims.y() << ", " << g.dims.z()
                                          << "], \"task_box\": {\"min\": [" << num(tb.min.x()) << ", "
                                          << num(tb.min.y()) << ", " << num(tb.min.z()) << "], \"max\": ["
                                          << num(tb.max.x()) << ", " << num(tb.max.y()) << ", " << num(tb.max.z())
                                          << "]}}\n";
                                    });
            }
        }  // namespace

        void runOne(const Job &job, const std::string &maps, double runTimeout)
        {
            ompl::RNG::setSeed(job.seed == 0 ? 1 : job.seed);  // before any RNG exists
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            SimOptions opt;
            opt.deterministic = job.deterministic;
            opt.seed = job.seed;
            opt.time_limit_s = job.timeLimit;
            opt.threads = job.threads;
            ExplorationSetup setup(job.problemFile, maps, opt);
            const PlannerRegistry registry = PlannerRegistry::builtin();
            auto planner = registry.allocate(job.planner.base, setup.getSpaceInformation());
            planner->setName(job.planner.label);
            applyPlannerParams(*planner, job.planner.params);
            setup.setPlanner(planner);

            ompl::tools::Benchmark b(setup, setup.problem().name);
            b.addPlanner(planner);
            b.addExperimentParameter("deterministic", "BOOLEAN", job.deterministic ? "1" : "0");
            const double limit = job.timeLimit > 0 ? job.timeLimit : setup.problem().time_limit;
            b.addExperimentParameter("sim_time_limit_s", "REAL", num(limit));
            const Box3 &tb = setup.problem().task_box;
            const Eigen::Vector3d ext = tb.max - tb.min;
            b.addExperimentParameter("task_box_volume_m3", "REAL", num(ext.x() * ext.y() * ext.z()));
            if (job.planner.base == "oracle")
            {
                // The oracle knows the truth, and runs once per scene (cached): it also records
                // what any planner could ever see there, the ceiling of the coverage column.
                ObservabilityOptions oo;
                oo.clearance = setup.problem().vehicle.radius;
                oo.range = setup.problem().sensor.range;
                oo.vfov_deg = setup.problem().sensor.vfov_deg;
                const ObservabilityReport obs =
                    analyseObservability(*setup.simulator().scene().truth, tb, setup.problem().start, oo);
                b.addExperimentParameter("observable_volume_m3", "REAL", num(obs.observable_m3));
            }
            ReplayRecorder recorder(setup.simulator(), *planner->as<ExplorationPlanner>());
            ReplayAssets assets;
            if (job.replay)
            {
                assets = ReplayAssets::load();
                recorder.attach(setup.simulator());
            }
            std::filesystem::create_directories(job.dir);
            b.setPostRunEvent(
                [&](const ompl::base::PlannerPtr &p, ompl::tools::Benchmark::RunProperties &run)
                {
                    auto *ep = dynamic_cast<ExplorationPlanner *>(p.get());
                    if (ep == nullptr)
                        return;
                    addProperties(run, job, ep->lastResult());
                    RunInfo info{setup.problem().name, job.planner.label, job.seed, job.deterministic};
                    if (job.replay)
                        reportReplay(
                            "benchmark",
                            writeReplay(job.dir, assets, info, ep->lastResult(), setup.simulator(), *ep, recorder),
                            ep->lastResult());
                    writeRunOutputs(job.dir, info, ep->lastResult(), setup.simulator(), *ep);
                    writeExtras(job.dir, ep->lastResult(), setup.simulator());
                    // peak_rss_mb ends with the exploration; this one includes writing the outputs
                    // (map, replay, skeleton) and, for the oracle, its observability analysis.
                    run["process_peak_rss_mb REAL"] = num(peakRssMb());
                });

            ompl::tools::Benchmark::Request req;
            req.maxTime = runTimeout > 0 ? runTimeout : limit * 20.0 + 300.0;
            req.maxMem = 16384.0;
            req.runCount = 1;
            req.displayProgress = false;
            req.saveConsoleOutput = false;
            req.simplify = false;  // simplification is untimed and would rewrite the tour
            b.benchmark(req);

            std::ostringstream ss;
            b.saveResultsToStream(ss);
            std::istringstream in(ss.str());
            OmplLog log = parseLog(in);
            if (log.planners.size() != 1 || log.planners[0].runs.size() != 1)
                throw std::runtime_error("Benchmark did not record exactly one run");
            auto *ep = dynamic_cast<ExplorationPlanner *>(planner.get());
            replaceProgress(log.planners[0], ep->lastResult());
            log.seed = std::to_string(job.seed);
            writeFileAtomically(recordPath(job.dir), [&](std::ostream &o) { writeLog(o, log); });
        }

        std::vector<std::string> runOneArgs(const Job &job, const std::string &maps, double runTimeout)
        {
            std::vector<std::string> a = {"--problem",      job.problemFile,
                                          "--label",        job.planner.label,
                                          "--base",         job.planner.base,
                                          "--run",          std::to_string(job.run),
                                          "--seed",         std::to_string(job.seed),
                                          "--time-limit",   num(job.timeLimit),
                                          "--dir",          job.dir,
                                          "--maps",         maps,
                                          "--run-timeout",  num(runTimeout),
                                          "--problem-name", job.problem,
                                          "--threads",      std::to_string(job.threads)};
            if (job.deterministic)
                a.push_back("--deterministic");
            if (!job.replay)
                a.push_back("--no-replay");
            for (const auto &p : job.planner.params)
            {
                a.push_back("--param");
                a.push_back(p);
            }
            return a;
        }

        Job parseRunOneArgs(const std::vector<std::string> &args, std::string &maps, double &runTimeout)
        {
            Job j;
            j.deterministic = false;
            for (std::size_t i = 0; i < args.size(); ++i)
            {
                const std::string &f = args[i];
                auto v = [&]() -> const std::string &
                {
                    if (i + 1 >= args.size())
                        throw InputError("--run-one", f, "missing value");
                    return args[++i];
                };
                if (f == "--problem")
                    j.problemFile = v();
                else if (f == "--problem-name")
                    j.problem = v();
                else if (f == "--label")
                    j.planner.label = v();
                else if (f == "--base")
                    j.planner.base = v();
                else if (f == "--run")
                    j.run = std::stoi(v());
                else if (f == "--seed")
                    j.seed = (std::uint32_t)std::stoul(v());
                else if (f == "--time-limit")
                    j.timeLimit = v().empty() ? 0.0 : std::stod(args[i]);
                else if (f == "--dir")
                    j.dir = v();
                else if (f == "--maps")
                    maps = v();
                else if (f == "--run-timeout")
                    runTimeout = v().empty() ? 0.0 : std::stod(args[i]);
                else if (f == "--deterministic")
                    j.deterministic = true;
                else if (f == "--no-replay")
                    j.replay = false;
                else if (f == "--threads")
                    j.threads = (unsigned)std::stoul(v());
                else if (f == "--param")
                    j.planner.params.push_back(v());
                else
                    throw InputError("--run-one", f, "unknown option");
            }
            return j;
        }
    }  // namespace harness
}  // namespace ompl_scope
