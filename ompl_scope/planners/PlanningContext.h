/* ompl_scope: what one planning iteration sees, and what it answers. */
#pragma once

#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/frontier/Blacklist.h"
#include "ompl_scope/frontier/Frontier.h"
#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/sensing/DepthCamera.h"
#include "ompl_scope/util/WorkerPool.h"
#include "ompl_scope/world/Problem.h"

#include <chrono>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ompl_scope
{
    /** \brief Kinematic state of the vehicle. */
    struct VehicleState
    {
        /** \brief Position (m). */
        Eigen::Vector3d position{0, 0, 0};
        /** \brief Velocity (m/s). */
        Eigen::Vector3d velocity{0, 0, 0};
        /** \brief Heading (rad). */
        double yaw{0.0};
        /** \brief Simulated time (s). */
        double time{0.0};
    };

    /** \brief Wall-clock milliseconds per named stage of one iteration. */
    class StageTimer
    {
    public:
        /** \brief Adds ms to stage name. */
        void add(const std::string &name, double ms) { ms_[name] += ms; }
        /** \brief Stage times of this iteration. */
        const std::map<std::string, double> &stages() const { return ms_; }
        /** \brief Sum of all stages. */
        double total() const
        {
            double s = 0;
            for (const auto &kv : ms_)
                s += kv.second;
            return s;
        }
        /** \brief Clears all stages. */
        void clear() { ms_.clear(); }

    private:
        std::map<std::string, double> ms_;
    };

    /** \brief Times a scope into a StageTimer stage. */
    class ScopedStage
    {
    public:
        /** \brief Starts timing stage name. */
        ScopedStage(StageTimer &t, std::string name)
          : t_(t), name_(std::move(name)), start_(std::chrono::steady_clock::now())
        {
        }
        ~ScopedStage()
        {
            t_.add(name_, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count());
        }

    private:
        StageTimer &t_;
        std::string name_;
        std::chrono::steady_clock::time_point start_;
    };

    /** \brief Inputs of one planning iteration (all owned by the simulator). */
    struct PlanningContext
    {
        /** \brief The problem (limits, sensor, task box). */
        const Problem &problem;
        /** \brief Exploration map. */
        const ExplorationMap &map;
        /** \brief Shared frontier stage, up to date. */
        const FrontierManager &frontier;
        /** \brief ESDF when the planner asked for one (needsEsdf()), else nullptr. */
        const Esdf *esdf;
        /** \brief Validity checker on the known map (vehicle sphere). */
        const MapValidityChecker &checker;
        /** \brief Goals not to target again. */
        const Blacklist &blacklist;
        /** \brief Camera model (frustum for information gain). */
        const DepthCamera &camera;
        /** \brief Cells changed since the previous iteration, with their AABB. */
        const MapUpdate &changes;
        /** \brief State the new trajectory will start from. */
        VehicleState state;
        /** \brief The planner records its stages here. */
        StageTimer &timer;
        /** \brief Time left on the current trajectory at state.time (s); 0 when hovering. */
        double remaining_s{0.0};
        /** \brief The ground truth. Only the known-map oracle may read it; exploration planners
            must not. */
        const TruthGrid *truth{nullptr};
        /** \brief Threads a planner may split its data-parallel loops over (the simulator's, which
            are idle while the planner runs); nullptr: one. Results must not depend on them. */
        WorkerPool *workers{nullptr};
    };

    /** \brief Answer of one planning iteration. */
    struct PlanResult
    {
        /** \brief Goal: fly to goal/yaw. NoTarget: nothing left to explore (run ends). Keep: keep
            flying the current trajectory. */
        enum class Status
        {
            Goal,
            NoTarget,
            Keep
        };
        /** \brief What to do. */
        Status status{Status::NoTarget};
        /** \brief Goal position (m). */
        Eigen::Vector3d goal{0, 0, 0};
        /** \brief Goal yaw (rad). */
        double yaw{0.0};
        /** \brief Optional waypoints from the start to the goal the planner already knows (e.g. a
            skeleton path); the trajectory stage validates and shortcuts them. */
        std::vector<Eigen::Vector3d> path;
        /** \brief Planner-side label (cluster, node or region id) for logs; -1 when none. */
        int target{-1};
        /** \brief The planner's next target after goal, when it has one (e.g. the next viewpoint
            of a tour): the trajectory stage passes the goal at speed towards it. */
        std::optional<Eigen::Vector3d> next;
        /** \brief Yaw at next (NaN: none). */
        double next_yaw{std::numeric_limits<double>::quiet_NaN()};
        /** \brief Goal when PlanResult::Goal. */
        static PlanResult makeGoal(const Eigen::Vector3d &g, double yaw, int target = -1)
        {
            PlanResult r;
            r.status = Status::Goal;
            r.goal = g;
            r.yaw = yaw;
            r.target = target;
            return r;
        }
        /** \brief Keep flying the current trajectory (target: the label it flies for). */
        static PlanResult keep(int target = -1)
        {
            PlanResult r;
            r.status = Status::Keep;
            r.target = target;
            return r;
        }
    };
}  // namespace ompl_scope
