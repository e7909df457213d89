/* ompl_scope: the trajectory stage as the simulator runs it for every planner. */
#pragma once

#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/planners/PlanningContext.h"
#include "ompl_scope/trajectory/TrajectoryPlanner.h"

#include <optional>

namespace ompl_scope
{
    /** \brief A built trajectory with the waypoints it follows. */
    struct StageResult
    {
        /** \brief Waypoints (first = start). */
        Waypoints waypoints;
        /** \brief Time-parameterised trajectory. */
        Trajectory trajectory;
        /** \brief 1: the planner's path hint was used; 0: none was given; -1: it was blocked (both: A* here). */
        int fromHint{0};
        /** \brief Waypoints flown past the goal to rest (empty: the trajectory stops at the goal). */
        Waypoints tail;
        /** \brief The planner's next target and its yaw, as asked (kept for retime()). */
        std::optional<Eigen::Vector3d> next;
        /** \brief Yaw at next (NaN: none). */
        double next_yaw{std::numeric_limits<double>::quiet_NaN()};
        /** \brief True when the trajectory stops at the goal because the goal's yaw needs longer
            than the flight to it (TrajectoryResult::yaw_late). */
        bool yawLate{false};
    };

    /** \brief Start state -> goal pose through the trajectory stage's TrajectoryPlanner (hint
        validation, OMPL PathSimplifier shortcut on the FCL checker, time parameterisation from
        the current velocity). When the planner gives no (valid) path hint, the A* runs here on a
        lattice anchored at the start cell's centre, so that every node test is the map's O(1)
        clearance lookup, and its path becomes the hint. With pass-through (the default) the
        trajectory passes the goal at speed and flies on along a tail (towards the planner's next
        target, else straight on) to rest in known free space, so that a planner's next goal is
        joined at speed; every planner gets the same stage. */
    class TrajectoryStage
    {
    public:
        /** \brief Stage on checker (and the SpaceInformation it is installed on). */
        TrajectoryStage(const MapValidityChecker &checker, ompl::base::SpaceInformationPtr si,
                        const VehicleLimits &limits, bool passThrough = true);
        /** \brief Trajectory from start to the result's goal, or nullopt when unreachable. */
        std::optional<StageResult> build(const VehicleState &start, const PlanResult &goal);
        /** \brief Re-times built from state s (the vehicle's real state at the switch). */
        std::optional<Trajectory> retime(const TrajectorySample &s, const StageResult &built, double goalYaw);
        /** \brief Distance from an invalid start within which the trajectory planner accepts invalid
            states (m): the checker's escapeDistance(), copied at construction. */
        double escapeDistance() const { return planner_.escapeDistance(); }

    private:
        const MapValidityChecker &checker_;
        VehicleLimits limits_;
        bool passThrough_;
        PointValidFn point_;
        SegmentValidFn segment_;
        PathSearch search_;
        TrajectoryPlanner planner_;
    };
}  // namespace ompl_scope
