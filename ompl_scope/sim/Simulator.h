/* ompl_scope: the closed loop (sense, map, plan, fly), its clock, termination and metrics. */
#pragma once

#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/frontier/Blacklist.h"
#include "ompl_scope/frontier/Frontier.h"
#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/mapping/OctomapMirror.h"
#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/sensing/DepthCamera.h"
#include "ompl_scope/trajectory/Trajectory.h"
#include "ompl_scope/world/Problem.h"

#include <functional>
#include <memory>
#include <optional>

namespace ompl_scope
{
    /** \brief Settings of the simulation protocol, the same for every planner. */
    struct SimOptions
    {
        /** \brief Charge a fixed planning time instead of the measured wall time (runs repeat exactly). */
        bool deterministic{false};
        /** \brief Planning time charged per iteration in deterministic mode (s). */
        double deterministic_charge_s{0.02};
        /** \brief Seeded spread of that charge: each iteration charges deterministic_charge_s x
            (1 + j u), u uniform in [-1, 1) from the run's seed, so that seeds give different
            (but repeatable) runs as the varying latency of a real system does. 0 = fixed charge. */
        double deterministic_jitter{0.5};
        /** \brief Simulated-time limit (s); <= 0 takes the problem's. */
        double time_limit_s{0.0};
        /** \brief Seed of the sensor noise, the charged-latency jitter and OMPL's simplifier. */
        std::uint32_t seed{1};
        /** \brief Radius around the start taken as observed at t = 0 (the vehicle sits in it). */
        double start_clear_radius{0.5};
        /** \brief End the run when coverage grows less than 0.1 m^3 for this long (s). */
        double no_progress_timeout_s{60.0};
        /** \brief Livelock guard: when this many consecutive goals lie within loiter_radius of
            their mean and coverage grew less than loiter_gain over them, the area is blacklisted.
            A goal counts when it differs from the current one by more than 0.3 m, or when it
            repeats a goal the vehicle has already reached and sensed from. The vehicle must be
            within twice loiter_radius of the spot now and when the first of those goals came:
            goals that shift about a spot still far ahead (a viewpoint re-picked on each replan of
            a long flight through known space) are a flight towards it, not a loop. */
        int loiter_goals{6};
        /** \brief Radius of a loitering area (m). */
        double loiter_radius{1.5};
        /** \brief Coverage gain (m^3) that counts as progress over loiter_goals goals. */
        double loiter_gain{2.0};
        /** \brief Alternation guard: when the last loiter_goals goals alternate between two spots
            (each goal within loiter_radius of its spot, the spots more than twice that apart) and
            coverage grew less than loiter_gain over them, the spot the vehicle is leaving is
            blacklisted for this long (s), so that it flies the goal it has (the spot is a frontier
            still, targeted again once the hold is over). */
        double alternation_hold_s{30.0};
        /** \brief End the run as a livelock when the guard fires this many times in a row with less
            than loiter_gain of coverage gained since the first of them (the planner ignores the
            blacklisted area and keeps coming back). */
        int max_loiters{3};
        /** \brief End the run after this many consecutive failed goals. */
        int max_consecutive_failures{40};
        /** \brief Threads the depth camera and the map integration split their rays over (0: all
            cores). Results do not depend on it; wall-clock figures do. Benchmarks running several
            explorations at a time give each cores / jobs. */
        unsigned threads{1};
        /** \brief Shared frontier settings. */
        FrontierConfig frontier;
        /** \brief Called about once per simulated second with (time, coverage m^3); may be empty. */
        std::function<void(double, double)> progress;
        /** \brief Called once per simulated frame, after the frame's depth image is integrated,
            with (time, planning iterations so far, the frame's map update); may be empty. For
            read-only observers (the replay recorder): it must not change the run. */
        std::function<void(double, int, const MapUpdate &)> frame_observer;
    };

    /** \brief Owns the simulated world and the perception core, and runs planners in it. The map,
        mirror and checker persist across runs (they are reset), so a SpaceInformation built on
        checker() stays valid for every run of a benchmark. */
    class Simulator : public ExplorationLoop
    {
    public:
        /** \brief Simulator of problem in scene. */
        Simulator(const Problem &problem, std::shared_ptr<const Scene> scene, const SimOptions &options = SimOptions());
        ~Simulator() override;

        /** \brief Installs the validity checker and motion validator on si. */
        void attach(const ompl::base::SpaceInformationPtr &si);
        /** \brief One exploration run. */
        ExplorationResult run(ExplorationPlanner &planner, const ompl::base::PlannerTerminationCondition &ptc) override;

        /** \brief The exploration map (after a run: the final map). */
        const ExplorationMap &map() const { return *map_; }
        /** \brief OctoMap mirror (writeBinary gives map.bt). */
        const OctomapMirror &mirror() const { return *mirror_; }
        /** \brief Validity checker (after attach()). */
        const std::shared_ptr<MapValidityChecker> &checker() const { return checker_; }
        /** \brief The problem. */
        const Problem &problem() const { return problem_; }
        /** \brief The scene. */
        const Scene &scene() const { return *scene_; }
        /** \brief Options. */
        SimOptions &options() { return options_; }
        /** \brief True once the last run completed (read by ExplorationGoal). */
        bool completed() const { return completed_; }

    private:
        struct RunState;
        struct Answer;
        // The steps of run(): each step that can end the run returns false when it does.
        void resetRun(ExplorationPlanner &planner);
        void sense(RunState &st, ExplorationPlanner &planner);
        bool progressing(RunState &st) const;
        bool planStep(RunState &st, ExplorationPlanner &planner);
        Answer ask(RunState &st, ExplorationPlanner &planner);
        bool noTarget(RunState &st, double lead, bool &installed);
        bool applyGoal(RunState &st, Answer &a, bool &installed);
        bool guardLoiter(RunState &st, const Eigen::Vector3d &newGoal);
        void fly(RunState &st);
        void initialObservation();
        std::size_t loiterWindow() const;  // goals the loiter and alternation tests read
        std::optional<Eigen::Vector3d> loitering(const std::vector<std::pair<Eigen::Vector3d, double>> &goals,
                                                 const Eigen::Vector3d &vehicleAtFirst,
                                                 const Eigen::Vector3d &vehicle) const;
        std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> alternating(
            const std::vector<std::pair<Eigen::Vector3d, double>> &goals) const;
        std::size_t auditSegment(const Eigen::Vector3d &a, const Eigen::Vector3d &b, bool &inCollision) const;

        Problem problem_;
        std::shared_ptr<const Scene> scene_;
        SimOptions options_;
        std::unique_ptr<WorkerPool> workers_;  // declared first: the map and camera use it until destroyed
        std::unique_ptr<ExplorationMap> map_;
        std::unique_ptr<OctomapMirror> mirror_;
        std::unique_ptr<DepthCamera> camera_;
        std::unique_ptr<FrontierManager> frontier_;
        std::unique_ptr<Esdf> esdf_;
        Blacklist blacklist_;
        // Weak: the space information owns this simulator (ExplorationSpaceInformation::setLoop);
        // a shared pointer back would make a cycle that leaks both (found by ompl_scope_soak).
        std::weak_ptr<ompl::base::SpaceInformation> si_;
        std::shared_ptr<MapValidityChecker> checker_;
        bool completed_{false};
    };
}  // namespace ompl_scope
