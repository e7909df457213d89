#include "ompl_scope/sim/Simulator.h"

#include "ompl_scope/planners/GoalHistory.h"
#include "ompl_scope/sim/Flight.h"
#include "ompl_scope/sim/TrajectoryStage.h"
#include "ompl_scope/util/PeakMemory.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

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
        frontier_->setWorkers(workers_.get());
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

    std::size_t Simulator::loiterWindow() const
    {
        return (std::size_t)std::max(2, options_.loiter_goals);
    }

    std::optional<Eigen::Vector3d> Simulator::loitering(const std::vector<std::pair<Eigen::Vector3d, double>> &goals,
                                                        const Eigen::Vector3d &vehicleAtFirst,
                                                        const Eigen::Vector3d &vehicle) const
    {
        if (goals.size() < loiterWindow())
            return std::nullopt;
        return goalsLoiter(goals, vehicleAtFirst, vehicle, map_->coverage(), options_.loiter_radius,
                           options_.loiter_gain);
    }

    std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> Simulator::alternating(
        const std::vector<std::pair<Eigen::Vector3d, double>> &goals) const
    {
        if (goals.size() < loiterWindow())
            return std::nullopt;
        return goalsAlternate(goals, map_->coverage(), options_.loiter_radius, options_.loiter_gain);
    }

    /** The loop's state across control cycles: the flight, the goal being flown to, the planner's
        clock, and the guards' counters. */
    struct Simulator::RunState
    {
        RunState(const MapValidityChecker &checker, const ob::SpaceInformationPtr &si, const Problem &problem,
                 std::uint32_t seed)
          : stage(checker, si, problem.vehicle)
          , goal(problem.start)
          , latencyRng(seed * 2654435761u + 12345u)
          , prevP(problem.start)
        {
        }
        ExplorationResult res;
        TrajectoryStage stage;
        double timeLimit{0.0}, frameDt{0.0};
        MapUpdate pending;  // every change since the planner last ran
        Flight flight;
        bool haveGoal{false};
        Eigen::Vector3d goal;
        bool goalVisited{false};
        bool spun{false};
        double spinUntil{-1.0};
        std::vector<std::pair<Eigen::Vector3d, double>> recentGoals;  // (goal, coverage when issued)
        std::vector<Eigen::Vector3d> recentFrom;                      // the vehicle when each came
        // The guards' window: the last `window` goals, each with where the vehicle was.
        void remember(const Eigen::Vector3d &goal, double coverage, const Eigen::Vector3d &vehicle, std::size_t window)
        {
            recentGoals.emplace_back(goal, coverage);
            recentFrom.push_back(vehicle);
            if (recentGoals.size() > window)
            {
                recentGoals.erase(recentGoals.begin(), recentGoals.end() - window);
                recentFrom.erase(recentFrom.begin(), recentFrom.end() - window);
            }
        }
        void forgetGoals()
        {
            recentGoals.clear();
            recentFrom.clear();
        }
        double lastPlan{-1e9}, busyUntil{0.0}, lastCharge{0.05};
        // Own stream for the charged latency, so that it does not shift the sensor noise draws.
        std::mt19937 latencyRng;
        double lastCoverage{0.0}, lastProgressT{0.0};
        double planningS{0.0};  // wall-clock planning time so far, for the progress samples
        int consecutiveFailures{0};
        int loiterStreak{0};  // guard firings in a row without loiter_gain of coverage since the first
        double loiterStreakCoverage{0.0};
        bool inCollision{false};
        bool blocked{false};  // the map shows the rest of the flight invalid
        PlanResult lastGoal;  // the goal being flown to (status Goal once there is one)
        Eigen::Vector3d prevP;
        StageTimer timer;
        double mappingMs{0.0}, frontierMs{0.0};  // this frame's
        double t{0.0};
    };

    /** One planning iteration's answer as the loop applies it. */
    struct Simulator::Answer
    {
        PlanResult pr;
        double lead{0.0};    // how far ahead of t the plan starts
        double charge{0.0};  // planning time charged to the clock
        bool wasBlocked{false};
        std::optional<StageResult> built;
    };

    void Simulator::resetRun(ExplorationPlanner &planner)
    {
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
    }

    void Simulator::sense(RunState &st, ExplorationPlanner &planner)
    {
        const TrajectorySample s = st.flight.at(st.t);
        ExplorationResult &res = st.res;
        const auto tSense = Clock::now();
        const DepthFrame frame = camera_->capture(*scene_->truth, s.p, s.yaw);
        res.perception_ms["sensing"] += msSince(tSense);
        ++res.frames;
        const auto tMap = Clock::now();
        const MapUpdate &upd = map_->integrate(frame);
        const double integrateMs = msSince(tMap);
        const auto t0 = Clock::now();
        mirror_->apply(upd);
        const double mirrorMs = msSince(t0);
        const auto t1 = Clock::now();
        frontier_->update(upd);
        st.frontierMs = msSince(t1);
        st.mappingMs = integrateMs + mirrorMs;
        res.perception_ms["mapping"] += st.mappingMs;
        res.perception_ms["frontier"] += st.frontierMs;
        st.pending.append(upd);
        // Free cells can turn occupied (a wall first seen edge-on): the rest of the flight must
        // stay valid on the new map, or the planner is asked at once and the path to its goal
        // re-planned (a "keep" answer cannot keep a blocked path).
        if (st.haveGoal && !st.blocked && !upd.changed.empty() && st.flight.untilEnd(st.t) > 0.0 &&
            st.flight.blockedAfter(st.t, st.stage.escapeDistance(),
                                   [this](const Eigen::Vector3d &p) { return checker_->isFreeInGrid(p); }))
        {
            st.blocked = true;
            ++res.blocked_paths;
        }
        if (st.haveGoal && !st.goalVisited && st.flight.remaining(st.t) <= 0.0 &&
            (s.p - st.goal).norm() < 0.3 + s.v.norm() * st.frameDt)
        {
            // Arrived (or passed at speed, within a frame's flight) and sensed from the goal: what
            // it could not clear, it never will.
            frontier_->markVisited(st.goal, s.yaw);
            st.goalVisited = true;
        }
        const double cov = map_->coverage();
        res.coverage.emplace_back(st.t, cov);
        res.progress.push_back(ProgressSample{st.t, cov, res.path_length_m, st.planningS, frontier_->frontierCells()});
        res.trajectory.push_back(FlownSample{st.t, s.p, s.yaw, s.v});
        if (options_.frame_observer)
            options_.frame_observer(st.t, res.iterations, upd);
        planner.reportProgress(cov, st.t);
        if (options_.progress && std::floor(st.t) != std::floor(st.t + st.frameDt))
            options_.progress(st.t, cov);
    }

    bool Simulator::progressing(RunState &st) const
    {
        const double cov = map_->coverage();
        if (cov > st.lastCoverage + 0.1)
        {
            st.lastCoverage = cov;
            st.lastProgressT = st.t;
        }
        else if (st.t - st.lastProgressT > options_.no_progress_timeout_s)
        {
            st.res.terminated_by = "no_progress";
            return false;
        }
        return true;
    }

    Simulator::Answer Simulator::ask(RunState &st, ExplorationPlanner &planner)
    {
        ExplorationResult &res = st.res;
        if (esdf_ && planner.needsEsdf() && !st.pending.changed.empty())
        {
            // Only the planner reads the field, so it takes the frames since the last call in one
            // update: DynamicEDT3D's waves then cross the overlap of consecutive frames' changes
            // once instead of once per frame. It is mapping time, which planning time excludes.
            const auto t0 = Clock::now();
            const Eigen::Vector3d p = st.flight.at(st.t).p, r = Eigen::Vector3d::Constant(problem_.sensor.range);
            esdf_->setFocus(CellBox{map_->geometry().cellOf(p - r), map_->geometry().cellOf(p + r)});
            esdf_->update(st.pending);
            const double ms = msSince(t0);
            st.mappingMs += ms;
            res.perception_ms["mapping"] += ms;
        }
        Answer a;
        const double fixedCharge =
            options_.deterministic_charge_s *
            (1.0 + options_.deterministic_jitter * (2.0 * ((st.latencyRng() >> 5) * (1.0 / 134217728.0)) - 1.0));
        a.lead = options_.deterministic ? fixedCharge : std::clamp(1.5 * st.lastCharge, 0.05, 0.5);
        const double t = st.t;
        const TrajectorySample s0 = st.flight.peek(t + a.lead);
        VehicleState start;
        start.position = s0.p;
        start.velocity = s0.v;
        start.yaw = s0.yaw;
        start.time = t + a.lead;
        st.timer.clear();
        const auto tPlan = Clock::now();
        blacklist_.expire(t);
        PlanningContext ctx{problem_,
                            *map_,
                            *frontier_,
                            esdf_.get(),
                            *checker_,
                            blacklist_,
                            *camera_,
                            st.pending,
                            start,
                            st.timer,
                            std::max(0.0, st.flight.remainingFor(t + a.lead, planner.getReplanBeforeEnd())),
                            scene_->truth.get(),
                            workers_.get()};
        a.pr = planner.plan(ctx);
        a.wasBlocked = st.blocked;
        st.blocked = false;
        if (a.wasBlocked && a.pr.status == PlanResult::Status::Keep && st.lastGoal.status == PlanResult::Status::Goal)
            a.pr = st.lastGoal;  // same goal, new path on the current map
        {
            // Time the planner did not attribute to a stage of its own.
            const double unattributed = msSince(tPlan) - st.timer.total();
            if (unattributed > 1e-3)
                st.timer.add(st.timer.stages().empty() ? "planner" : "other", unattributed);
        }
        st.pending = MapUpdate();
        ++res.iterations;
        if (a.pr.status == PlanResult::Status::Goal)
        {
            ScopedStage stg(st.timer, "trajectory");
            a.built = st.stage.build(start, a.pr);
            GoalRecord g{start.time, a.pr.goal, a.pr.yaw, a.built.has_value()};
            if (a.built)
            {
                g.path_m = pathLength(a.built->waypoints);
                g.hint = a.built->fromHint;
                g.passes = !a.built->tail.empty();
                g.yaw_late = a.built->yawLate;
            }
            res.goals.push_back(g);
        }
        const double wallMs = msSince(tPlan);
        res.planning_ms.push_back(wallMs);
        st.planningS += wallMs / 1000.0;
        if (a.pr.status != PlanResult::Status::Keep)
            res.replan_ms.push_back(wallMs);
        res.total_ms.push_back(wallMs + st.mappingMs + st.frontierMs);
        for (const auto &kv : st.timer.stages())
        {
            auto &acc = res.stage_ms[kv.first];
            acc.first += kv.second;
            acc.second += 1;
        }
        a.charge = options_.deterministic ? fixedCharge : wallMs / 1000.0;
        st.lastCharge = a.charge;
        st.lastPlan = t;
        st.busyUntil = t + std::max(a.charge, a.lead);
        return a;
    }

    bool Simulator::noTarget(RunState &st, double lead, bool &installed)
    {
        const double t = st.t;
        if (t < st.spinUntil)
            return true;  // still turning in place: keep looking
        if (!st.spun && frontier_->frontierCells() > 0)
        {
            // Nothing to target but frontier around: turn once in place and ask again.
            st.spun = true;
            st.flight.next = spinAt(st.flight.peek(t + lead), 0.99 * problem_.vehicle.yaw_rate_max);
            st.flight.nextStart = t + lead;
            st.flight.hasNext = true;
            installed = true;
            st.spinUntil = t + lead + st.flight.next.duration();
            st.haveGoal = true;
            ++st.res.spins;
            return true;
        }
        st.res.completed = true;
        st.res.terminated_by = "no_reachable_frontier";
        return false;
    }

    bool Simulator::guardLoiter(RunState &st, const Eigen::Vector3d &newGoal)
    {
        // Re-targeting a goal already reached counts too: a planner that insists on one spot is
        // the tightest loop of all.
        if ((newGoal - st.goal).norm() <= 0.3 && !st.goalVisited)
            return true;
        // Both tests read the same window: the last loiter_goals goals.
        const Eigen::Vector3d vehicle = st.flight.peek(st.t).p;
        st.remember(newGoal, map_->coverage(), vehicle, loiterWindow());
        if (const auto spot = loitering(st.recentGoals, st.recentFrom.front(), vehicle))
        {
            // A livelock: goals keep circling the spot the vehicle is at, without progress.
            blacklist_.add(*spot, options_.loiter_radius);
            ++st.res.loiters;
        }
        else if (const auto spots = alternating(st.recentGoals))
        {
            // Goals flip between two spots and the vehicle, turned back each time, reaches neither:
            // the spot it is leaving waits, so that it flies to the one it has.
            blacklist_.add(spots->second, options_.loiter_radius, st.t + options_.alternation_hold_s);
            ++st.res.alternations;
        }
        else
            return true;
        st.forgetGoals();
        if (st.loiterStreak > 0 && map_->coverage() - st.loiterStreakCoverage >= options_.loiter_gain)
            st.loiterStreak = 0;
        if (st.loiterStreak++ == 0)
            st.loiterStreakCoverage = map_->coverage();
        if (st.loiterStreak >= options_.max_loiters)
        {
            // Blacklisting did not break the loop: the planner ignores it.
            st.res.terminated_by = "livelock";
            return false;
        }
        return true;
    }

    bool Simulator::applyGoal(RunState &st, Answer &a, bool &installed)
    {
        const double t = st.t;
        if (!a.built)
        {
            blacklist_.add(a.pr.goal);
            ++st.res.failed_goals;
            if (++st.consecutiveFailures >= options_.max_consecutive_failures)
            {
                st.res.terminated_by = "stuck";
                return false;
            }
            st.haveGoal = st.flight.remaining(t) > 0.0;
            return true;
        }
        st.consecutiveFailures = 0;
        double switchAt = t + a.lead;
        if (a.charge > a.lead)
        {
            // Planning overran the lead: re-time the new path from where the vehicle really is
            // when the answer arrives.
            switchAt = t + a.charge;
            const TrajectorySample sj = st.flight.peek(switchAt);
            auto again = st.stage.retime(sj, *a.built, a.pr.yaw);
            if (!again)
                return true;
            a.built->trajectory = std::move(*again);
        }
        st.flight.next = std::move(a.built->trajectory);
        st.flight.nextStart = switchAt;
        st.flight.hasNext = true;
        installed = true;
        if (!guardLoiter(st, a.pr.goal))
            return false;
        st.goal = a.pr.goal;
        st.lastGoal = a.pr;
        st.goalVisited = false;
        st.haveGoal = true;
        return true;
    }

    bool Simulator::planStep(RunState &st, ExplorationPlanner &planner)
    {
        const bool trigger =
            !st.haveGoal || st.blocked ||
            st.flight.remainingFor(st.t, planner.getReplanBeforeEnd()) < planner.getReplanBeforeEnd() ||
            st.t - st.lastPlan >= planner.getReplanPeriod();
        if (st.t < st.busyUntil || !trigger)
            return true;
        Answer a = ask(st, planner);
        bool installed = false;  // a new trajectory was scheduled by this iteration
        if (a.pr.status == PlanResult::Status::NoTarget && !noTarget(st, a.lead, installed))
            return false;
        if (a.pr.status == PlanResult::Status::Goal && !applyGoal(st, a, installed))
            return false;
        if (a.wasBlocked && !installed)
        {
            // No new trajectory for the blocked one: stop rather than fly on into it, on a straight
            // line when the map shows it free, else along the path it was flying (checked free up
            // to the blocking cells).
            const double ts = st.t + a.lead;
            ++st.res.brakes;
            Trajectory stop = brakeFrom(st.flight.peek(ts), problem_.vehicle.a_max);
            if (!trajectoryFree(stop, st.stage.escapeDistance(),
                                [this](const Eigen::Vector3d &p) { return checker_->isFreeInGrid(p); }))
            {
                stop = brakeAlong(st.flight, ts, problem_.vehicle.a_max);
                ++st.res.path_brakes;
            }
            st.flight.next = std::move(stop);
            st.flight.nextStart = ts;
            st.flight.hasNext = true;
        }
        return true;
    }

    void Simulator::fly(RunState &st)
    {
        // Fly to the next frame, auditing the flown path against the truth.
        const double tNext = st.t + st.frameDt;
        for (double ts = st.t + 0.02; ts < tNext + 1e-9; ts += 0.02)
        {
            const Eigen::Vector3d p = st.flight.at(std::min(ts, tNext)).p;
            st.res.collisions += auditSegment(st.prevP, p, st.inCollision);
            st.res.path_length_m += (p - st.prevP).norm();
            st.prevP = p;
        }
        st.t = tNext;
    }

    ExplorationResult Simulator::run(ExplorationPlanner &planner, const ob::PlannerTerminationCondition &ptc)
    {
        const ob::SpaceInformationPtr si = si_.lock();
        if (!checker_ || !si)
            throw std::runtime_error("Simulator::run: attach() a SpaceInformation first");
        const auto wall0 = Clock::now();
        resetRun(planner);
        RunState st(*checker_, si, problem_, options_.seed);
        st.res.task_box_volume_m3 = problem_.task_box.volume();
        st.timeLimit = options_.time_limit_s > 0 ? options_.time_limit_s : problem_.time_limit;
        st.frameDt = 1.0 / problem_.sensor.rate_hz;

        initialObservation();
        st.pending = map_->commit();
        mirror_->apply(st.pending);
        frontier_->update(st.pending);
        st.flight.cur = hoverAt(problem_.start, problem_.start_yaw);

        while (true)
        {
            if (ptc())
            {
                st.res.terminated_by = "ptc";
                break;
            }
            if (st.t >= st.timeLimit)
            {
                st.res.terminated_by = "time_limit";
                break;
            }
            sense(st, planner);
            if (!progressing(st) || !planStep(st, planner))
                break;
            fly(st);
        }
        ExplorationResult &res = st.res;
        res.exploration_time_s = st.t;
        res.coverage_m3 = map_->coverage();
        res.frontier_cells_left = frontier_->frontierCells();
        res.frontier_clusters_left = frontier_->clusters().size();
        res.wall_time_s = std::chrono::duration<double>(Clock::now() - wall0).count();
        res.peak_rss_mb = peakRssMb();
        completed_ = res.completed;
        planner.reportProgress(res.coverage_m3, st.t);
        return std::move(st.res);
    }
}  // namespace ompl_scope
