/* ompl_scope: current state -> goal pose as a flyable trajectory (search, shortcut, timing). */
#pragma once

#include "ompl_scope/trajectory/PathSearch.h"
#include "ompl_scope/trajectory/Shortcut.h"
#include "ompl_scope/trajectory/TimeParameterization.h"

#include <optional>

namespace ompl_scope
{
    /** \brief What to plan: from the current state to a goal pose. */
    struct TrajectoryRequest
    {
        /** \brief Current position (m). */
        Eigen::Vector3d start_p{Eigen::Vector3d::Zero()};
        /** \brief Current velocity (m/s), any direction, |v_i| <= v_max. */
        Eigen::Vector3d start_v{Eigen::Vector3d::Zero()};
        /** \brief Current yaw (rad). */
        double start_yaw{0.0};
        /** \brief Goal position (m). */
        Eigen::Vector3d goal_p{Eigen::Vector3d::Zero()};
        /** \brief Goal yaw (rad). */
        double goal_yaw{0.0};
        /** \brief Optional path a planner already has (e.g. on a skeleton graph); used after
            validation instead of the search. Start and goal are added when missing. */
        std::optional<Waypoints> hint;
        /** \brief Vehicle limits. */
        VehicleLimits limits;
        /** \brief Pass the goal at speed: the path goes on past it (a tail towards next, else
            straight on) to rest in known free space, instead of ending at rest at the goal. */
        bool pass_through{false};
        /** \brief Where the planner goes after the goal (its next target), if it knows. */
        std::optional<Eigen::Vector3d> next;
        /** \brief Yaw at next (NaN: hold the goal yaw after the goal). */
        double next_yaw{std::numeric_limits<double>::quiet_NaN()};
    };

    /** \brief Outcome of TrajectoryPlanner::plan. */
    enum class PlanStatus
    {
        ok,
        start_invalid,     ///< start invalid and no valid point reachable within escape_distance
        goal_invalid,      ///< goal position invalid
        no_path,           ///< search failed (budget or enclosed goal)
        time_param_failed  ///< no valid start manoeuvre (even braking along v0 is blocked)
    };

    /** \brief Name of a status (for logs). */
    const char *toString(PlanStatus s);

    /** \brief Result of TrajectoryPlanner::plan. */
    struct TrajectoryResult
    {
        /** \brief Outcome. */
        PlanStatus status{PlanStatus::no_path};
        /** \brief Shortcut waypoints (start ... goal). */
        Waypoints waypoints;
        /** \brief The trajectory (empty unless ok). */
        Trajectory trajectory;
        /** \brief Length of waypoints (m). */
        double path_length{0.0};
        /** \brief Wall time of the search or hint validation (ms). */
        double search_ms{0.0};
        /** \brief Wall time of the shortcut (ms). */
        double shortcut_ms{0.0};
        /** \brief Wall time of the time parameterisation (ms). */
        double parameterize_ms{0.0};
        /** \brief True when the hint was valid and used. */
        bool used_hint{false};
        /** \brief True when the start was invalid and the escape rule applied. */
        bool start_relaxed{false};
        /** \brief What the time parameterisation did. */
        TimeParamStats time_stats;
        /** \brief Waypoints flown on past the goal to rest (empty: the trajectory stops at the goal). */
        Waypoints tail;
        /** \brief True when a tail was free but the goal's yaw needs longer than the flight to the
            goal, so that the trajectory stops at the goal to turn there. */
        bool yaw_late{false};
    };

    /** \brief Parameters of TrajectoryPlanner (defaults of the stages in their own structs). */
    struct TrajectoryPlannerParams
    {
        /** \brief Lattice search. */
        PathSearchParams search;
        /** \brief Shortcut. */
        ShortcutParams shortcut;
        /** \brief Time parameterisation (dt, margins, blends). */
        TimeParamParams time;
        /** \brief Escape rule for an invalid start: invalid states are accepted while the
            centre stays within this distance of the start (m): 1.5 vehicle radii, i.e. roughly
            space the vehicle body already occupies. */
        double escape_distance{0.3};
        /** \brief Point spacing of the relaxed segment check near an invalid start (m). */
        double escape_check_step{0.05};
        /** \brief Tail lengths tried past a goal passed at speed, longest first (m): 2 m leaves
            room to brake from a diagonal at full per-axis speed (2.83 m/s at 2.85 m/s^2 is 1.4 m). */
        std::vector<double> tail_lengths{2.0, 1.5, 1.0, 0.6};
        /** \brief The path passes a goal within this distance (m). */
        double pass_tolerance{0.1};
    };

    /** \brief Plans current state -> goal pose: hint validation or lattice A*, shortcut
        (greedy + OMPL PathSimplifier), then TimeParameterization. */
    class TrajectoryPlanner
    {
    public:
        /** \brief Planner on the checks; si (validity checker and motion validator implementing
            the same checks, e.g. makeFunctionSpaceInformation) is used by PathSimplifier and
            may be null (greedy shortcut only). */
        TrajectoryPlanner(PointValidFn pointValid, SegmentValidFn segmentValid, ompl::base::SpaceInformationPtr si,
                          TrajectoryPlannerParams params = {})
          : pointValid_(std::move(pointValid))
          , segmentValid_(std::move(segmentValid))
          , si_(std::move(si))
          , params_(std::move(params))
        {
        }
        /** \brief Plans the request. */
        TrajectoryResult plan(const TrajectoryRequest &request) const;
        /** \brief Parameters. */
        TrajectoryPlannerParams &params() { return params_; }
        /** \brief params().escape_distance, for const callers. */
        double escapeDistance() const { return params_.escape_distance; }

        /** \brief The tail past goal: one straight leg towards next (when given and at least
            0.3 m off the goal), else straight on along arrive, of the longest tail_lengths whose
            end point and segment are valid; empty when none is. */
        Waypoints passTail(const Eigen::Vector3d &goal, const Eigen::Vector3d &arrive,
                           const std::optional<Eigen::Vector3d> &next, const PointValidFn &point,
                           const SegmentValidFn &segment) const;

    private:
        PointValidFn pointValid_;
        SegmentValidFn segmentValid_;
        ompl::base::SpaceInformationPtr si_;
        TrajectoryPlannerParams params_;
    };

    /** \brief Cheap flight-time estimate for planners: length / v_max, plus v_max / a_max per
        corner scaled by turn angle / pi, plus the same for the turn from v0 into the first
        segment and a final braking term v_max / (2 a_max). */
    double estimateTime(const Waypoints &waypoints, const Eigen::Vector3d &v0, const VehicleLimits &limits);
}  // namespace ompl_scope
