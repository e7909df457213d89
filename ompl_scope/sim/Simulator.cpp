#include "ompl_scope/sim/Simulator.h"

#include "ompl_scope/planners/GoalHistory.h"
#include "ompl_scope/sim/Flight.h"
#include "ompl_scope/sim/TrajectoryStage.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <random>

namespace ob = ompl::base;

namespace ompl_scope
{
    namespace
    {
        using Clock = std::chrono::steady_clock;
        double msSince(Clock::time_point t0)
        {
            return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        }
        double peakRssMb()
        {
            rusage ru{};
            getrusage(RUSAGE_SELF, &ru);
            return ru.ru_maxrss / 1024.0;
        }
        void appendUpdate(MapUpdate &acc, const MapUpdate &u)
        {
            acc.changed.insert(acc.changed.end(), u.changed.begin(), u.changed.end());
            acc.box.extend(u.box);
        }
    }  // namespace

    Simulator::Simulator(const Problem &problem, std::shared_ptr<const Scene> scene, const SimOptions &options)
      : problem_(problem), scene_(std::move(scene)), options_(options)
    {
        const GridGeometry g = GridGeometry::fromBox(problem_.map_bounds, problem_.resolution);
        map_ = std::make_unique<ExplorationMap>(g, problem_.task_box);
        map_->trackClearance(problem_.vehicle.radius);
        mirror_ = std::make_unique<OctomapMirror>(*map_);
        camera_ = std::make_unique<DepthCamera>(problem_.sensor, options_.seed);
        if (options_.threads != 1)
        {
            workers_ = std::make_unique<WorkerPool>(options_.threads);
            map_->setWorkers(workers_.get());
            camera_->setWorkers(workers_.get());
        }
        frontier_ = std::make_unique<FrontierManager>(*map_, *camera_, problem_.vehicle.radius, options_.frontier);
    }

    Simulator::~Simulator() = default;

    void Simulator::attach(const ob::SpaceInformationPtr &si)
    {
        si_ = si;
        checker_ = std::make_shared<MapValidityChecker>(si, *map_, *mirror_, problem_.vehicle.radius);
        // A search stopped by the clock under load would make a deterministic run differ.
        checker_->setSearchWallGuard(!options_.deterministic);
        si->setStateValidityChecker(checker_);
        si->setMotionValidator(std::make_shared<MapMotionValidator>(si, checker_));
    }

    void Simulator::initialObservation()
    {
        // The vehicle occupies its start: take the cells around it as observed (their true state).
        const GridGeometry &g = map_->geometry();
        const double r = options_.start_clear_radius;
        const Cell lo = g.cellOf(problem_.start - Eigen::Vector3d::Constant(r));
        const Cell hi = g.cellOf(problem_.start + Eigen::Vector3d::Constant(r));
        for (int z = lo.z(); z <= hi.z(); ++z)
            for (int y = lo.y(); y <= hi.y(); ++y)
                for (int x = lo.x(); x <= hi.x(); ++x)
                {
                    const Cell c(x, y, z);
                    if (g.inside(c) && (g.center(c) - problem_.start).norm() <= r)
                        map_->set(c, scene_->truth->occupied(c) ? Voxel::Occupied : Voxel::Free);
                }
    }

    std::size_t Simulator::auditSegment(const Eigen::Vector3d &a, const Eigen::Vector3d &b, bool &inCollision) const
    {
        // Ground truth: the vehicle sphere against the FCL model, every 5 cm; count episodes.
        std::size_t episodes = 0;
        const int n = std::max(1, (int)std::ceil((b - a).norm() / 0.05));
        for (int i = 1; i <= n; ++i)
        {
            const bool hit = scene_->fclModel->sphereCollides(a + (b - a) * ((double)i / n), problem_.vehicle.radius);
            if (hit && !inCollision)
                ++episodes;
            inCollision = hit;
        }
        return episodes;
    }

    bool Simulator::loitering(std::vector<std::pair<Eigen::Vector3d, double>> &goals) const
    {
        const std::size_t k = (std::size_t)std::max(2, options_.loiter_goals);
        if (goals.size() > k)
            goals.erase(goals.begin(), goals.end() - k);
        return goals.size() >= k &&
               goalsCircleOneSpot(goals, map_->coverage(), options_.loiter_radius, options_.loiter_gain);
    }

    ExplorationResult Simulator::run(ExplorationPlanner &planner, const ob::PlannerTerminationCondition &ptc)
    {
        const ob::SpaceInformationPtr si = si_.lock();
        if (!checker_ || !si)
            throw std::runtime_error("Simulator::run: attach() a SpaceInformation first");
        const auto wall0 = Clock::now();
        ExplorationResult res;
        res.task_box_volume_m3 = problem_.task_box.volume();
        completed_ = false;

        map_->reset();
        mirror_->reset();
        frontier_->reset();
        blacklist_.clear();
        camera_->seed(options_.seed);
        if (planner.needsEsdf())
        {
            if (!esdf_)
                esdf_ = std::make_unique<Esdf>(*map_);
            else
                esdf_->reset();
        }
        planner.resetExploration();

        TrajectoryStage stage(*checker_, si, problem_.vehicle);
        const double timeLimit = options_.time_limit_s > 0 ? options_.time_limit_s : problem_.time_limit;
        const double frameDt = 1.0 / problem_.sensor.rate_hz;

        initialObservation();
        MapUpdate pending = map_->commit();
        mirror_->apply(pending);
        if (esdf_ && planner.needsEsdf())
            esdf_->update(pending);
        frontier_->update(pending);

        Flight flight;
        flight.cur = hoverAt(problem_.start, problem_.start_yaw);
        bool haveGoal = false;
        Eigen::Vector3d goal = problem_.start;
        bool goalVisited = false;
        bool spun = false;
        double spinUntil = -1.0;
        std::vector<std::pair<Eigen::Vector3d, double>> recentGoals;  // (goal, coverage when issued)
        double lastPlan = -1e9, busyUntil = 0.0, lastCharge = 0.05;
        // Own stream for the charged latency, so that it does not shift the sensor noise draws.
        std::mt19937 latencyRng(options_.seed * 2654435761u + 12345u);
        double lastCoverage = 0.0, lastProgressT = 0.0;
        double planningS = 0.0;  // wall-clock planning time so far, for the progress samples
        int consecutiveFailures = 0;
        int loiterStreak = 0;  // guard firings in a row without loiter_gain of coverage since the first
        double loiterStreakCoverage = 0.0;
        bool inCollision = false;
        bool blocked = false;  // the map shows the rest of the flight invalid
        PlanResult lastGoal;   // the goal being flown to (status Goal once there is one)
        Eigen::Vector3d prevP = problem_.start;
        StageTimer timer;
        double t = 0.0;

        while (true)
        {
            if (ptc())
            {
                res.terminated_by = "ptc";
                break;
            }
            if (t >= timeLimit)
            {
                res.terminated_by = "time_limit";
                break;
            }
            const TrajectorySample s = flight.at(t);

            // Sense and map.
            const auto tSense = Clock::now();
            const DepthFrame frame = camera_->capture(*scene_->truth, s.p, s.yaw);
            res.perception_ms["sensing"] += msSince(tSense);
            ++res.frames;
            const auto tMap = Clock::now();
            const MapUpdate &upd = map_->integrate(frame);
            mirror_->apply(upd);
            if (esdf_ && planner.needsEsdf())
                esdf_->update(upd);
            const double mappingMs = msSince(tMap);
            const auto tFront = Clock::now();
            frontier_->update(upd);
            const double frontierMs = msSince(tFront);
            res.perception_ms["mapping"] += mappingMs;
            res.perception_ms["frontier"] += frontierMs;
            appendUpdate(pending, upd);
            // Free cells can turn occupied (a wall first seen edge-on): the rest of the flight
            // must stay valid on the new map, or the planner is asked at once and the path to
            // its goal re-planned (a "keep" answer cannot keep a blocked path).
            if (haveGoal && !blocked && !upd.changed.empty() && flight.remaining(t) > 0.0 &&
                flight.blockedAfter(t, stage.escapeDistance(),
                                    [this](const Eigen::Vector3d &p) { return checker_->isFreeInGrid(p); }))
            {
                blocked = true;
                ++res.blocked_paths;
            }
            if (haveGoal && !goalVisited && flight.remaining(t) <= 0.0 && (s.p - goal).norm() < 0.3)
            {
                // Arrived and sensed from the goal: what it could not clear, it never will.
                frontier_->markVisited(goal, s.yaw);
                goalVisited = true;
            }

            const double cov = map_->coverage();
            res.coverage.emplace_back(t, cov);
            res.progress.push_back(ProgressSample{t, cov, res.path_length_m, planningS, frontier_->frontierCells()});
            res.trajectory.push_back(FlownSample{t, s.p, s.yaw, s.v});
            planner.reportProgress(cov, t);
            if (options_.progress && std::floor(t) != std::floor(t + frameDt))
                options_.progress(t, cov);
            if (cov > lastCoverage + 0.1)
            {
                lastCoverage = cov;
                lastProgressT = t;
            }
            else if (t - lastProgressT > options_.no_progress_timeout_s)
            {
                res.terminated_by = "no_progress";
                break;
            }

            // Plan when the planner is free and a trigger fires.
            const double remaining = flight.remaining(t);
            const bool trigger = !haveGoal || blocked || remaining < planner.getReplanBeforeEnd() ||
                                 t - lastPlan >= planner.getReplanPeriod();
            if (t >= busyUntil && trigger)
            {
                const double fixedCharge =
                    options_.deterministic_charge_s *
                    (1.0 + options_.deterministic_jitter * (2.0 * ((latencyRng() >> 5) * (1.0 / 134217728.0)) - 1.0));
                const double lead = options_.deterministic ? fixedCharge : std::clamp(1.5 * lastCharge, 0.05, 0.5);
                const TrajectorySample s0 = flight.peek(t + lead);
                VehicleState start;
                start.position = s0.p;
                start.velocity = s0.v;
                start.yaw = s0.yaw;
                start.time = t + lead;
                timer.clear();
                const auto tPlan = Clock::now();
                PlanningContext ctx{problem_,
                                    *map_,
                                    *frontier_,
                                    esdf_.get(),
                                    *checker_,
                                    blacklist_,
                                    *camera_,
                                    pending,
                                    start,
                                    timer,
                                    std::max(0.0, flight.remaining(t + lead)),
                                    scene_->truth.get()};
                PlanResult pr = planner.plan(ctx);
                const bool wasBlocked = blocked;
                bool installed = false;  // a new trajectory was scheduled by this iteration
                blocked = false;
                if (wasBlocked && pr.status == PlanResult::Status::Keep && lastGoal.status == PlanResult::Status::Goal)
                    pr = lastGoal;  // same goal, new path on the current map
                {
                    // Time the planner did not attribute to a stage of its own.
                    const double unattributed = msSince(tPlan) - timer.total();
                    if (unattributed > 1e-3)
                        timer.add(timer.stages().empty() ? "planner" : "other", unattributed);
                }
                pending = MapUpdate();
                ++res.iterations;
                std::optional<StageResult> built;
                if (pr.status == PlanResult::Status::Goal)
                {
                    ScopedStage st(timer, "trajectory");
                    built = stage.build(start, pr);
                    GoalRecord g{start.time, pr.goal, pr.yaw, built.has_value()};
                    if (built)
                    {
                        g.path_m = pathLength(built->waypoints);
                        g.hint = built->fromHint;
                    }
                    res.goals.push_back(g);
                }
                const double wallMs = msSince(tPlan);
                res.planning_ms.push_back(wallMs);
                planningS += wallMs / 1000.0;
                if (pr.status != PlanResult::Status::Keep)
                    res.replan_ms.push_back(wallMs);
                res.total_ms.push_back(wallMs + mappingMs + frontierMs);
                for (const auto &kv : timer.stages())
                {
                    auto &acc = res.stage_ms[kv.first];
                    acc.first += kv.second;
                    acc.second += 1;
                }
                const double charge = options_.deterministic ? fixedCharge : wallMs / 1000.0;
                lastCharge = charge;
                lastPlan = t;
                busyUntil = t + std::max(charge, lead);
                if (pr.status == PlanResult::Status::NoTarget && t < spinUntil)
                {
                    // Still turning in place: keep looking.
                }
                else if (pr.status == PlanResult::Status::NoTarget && !spun && frontier_->frontierCells() > 0)
                {
                    // Nothing to target but frontier around: turn once in place and ask again.
                    spun = true;
                    flight.next = spinAt(flight.peek(t + lead), 0.99 * problem_.vehicle.yaw_rate_max);
                    flight.nextStart = t + lead;
                    flight.hasNext = true;
                    installed = true;
                    spinUntil = t + lead + flight.next.duration();
                    haveGoal = true;
                    ++res.spins;
                }
                else if (pr.status == PlanResult::Status::NoTarget)
                {
                    res.completed = true;
                    res.terminated_by = "no_reachable_frontier";
                    break;
                }
                if (pr.status == PlanResult::Status::Goal)
                {
                    if (!built)
                    {
                        blacklist_.add(pr.goal);
                        ++res.failed_goals;
                        if (++consecutiveFailures >= options_.max_consecutive_failures)
                        {
                            res.terminated_by = "stuck";
                            break;
                        }
                        haveGoal = flight.remaining(t) > 0.0;
                    }
                    else
                    {
                        consecutiveFailures = 0;
                        double switchAt = t + lead;
                        if (charge > lead)
                        {
                            // Planning overran the lead: re-time the new path from where the
                            // vehicle really is when the answer arrives.
                            switchAt = t + charge;
                            const TrajectorySample sj = flight.peek(switchAt);
                            auto again = stage.retime(sj, *built, pr.yaw);
                            if (again)
                                built->trajectory = std::move(*again);
                            else
                                switchAt = -1;
                        }
                        if (switchAt >= 0)
                        {
                            flight.next = std::move(built->trajectory);
                            flight.nextStart = switchAt;
                            flight.hasNext = true;
                            installed = true;
                            // Re-targeting a goal already reached counts too: a planner that
                            // insists on one spot is the tightest loop of all.
                            if ((pr.goal - goal).norm() > 0.3 || goalVisited)
                            {
                                recentGoals.emplace_back(pr.goal, map_->coverage());
                                if (loitering(recentGoals))
                                {
                                    // A livelock: goals keep circling one spot without progress.
                                    Eigen::Vector3d m = Eigen::Vector3d::Zero();
                                    for (const auto &g : recentGoals)
                                        m += g.first;
                                    blacklist_.add(m / (double)recentGoals.size(), options_.loiter_radius);
                                    ++res.loiters;
                                    recentGoals.clear();
                                    if (loiterStreak > 0 &&
                                        map_->coverage() - loiterStreakCoverage >= options_.loiter_gain)
                                        loiterStreak = 0;
                                    if (loiterStreak++ == 0)
                                        loiterStreakCoverage = map_->coverage();
                                    if (loiterStreak >= options_.max_loiters)
                                    {
                                        // Blacklisting did not break the loop: the planner ignores it.
                                        res.terminated_by = "livelock";
                                        break;
                                    }
                                }
                            }
                            goal = pr.goal;
                            lastGoal = pr;
                            goalVisited = false;
                            haveGoal = true;
                        }
                    }
                }
                if (wasBlocked && !installed)
                {
                    // No new trajectory for the blocked one: stop rather than fly on into it.
                    flight.next = brakeFrom(flight.peek(t + lead), problem_.vehicle.a_max);
                    flight.nextStart = t + lead;
                    flight.hasNext = true;
                }
            }

            // Fly to the next frame, auditing the flown path against the truth.
            const double tNext = t + frameDt;
            for (double ts = t + 0.02; ts < tNext + 1e-9; ts += 0.02)
            {
                const Eigen::Vector3d p = flight.at(std::min(ts, tNext)).p;
                res.collisions += auditSegment(prevP, p, inCollision);
                res.path_length_m += (p - prevP).norm();
                prevP = p;
            }
            t = tNext;
        }
        res.exploration_time_s = t;
        res.coverage_m3 = map_->coverage();
        res.frontier_cells_left = frontier_->frontierCells();
        res.frontier_clusters_left = frontier_->clusters().size();
        res.wall_time_s = std::chrono::duration<double>(Clock::now() - wall0).count();
        res.peak_rss_mb = peakRssMb();
        completed_ = res.completed;
        planner.reportProgress(res.coverage_m3, t);
        return res;
    }
}  // namespace ompl_scope
