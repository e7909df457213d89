/* ompl_scope: waypoints + current velocity -> a flyable, limit-respecting trajectory. */
#pragma once

#include "ompl_scope/trajectory/PathSearch.h"
#include "ompl_scope/trajectory/Trajectory.h"
#include "ompl_scope/world/Problem.h"

#include <limits>
#include <optional>

namespace ompl_scope
{
    /** \brief Parameters of TimeParameterization (defaults here only). */
    struct TimeParamParams
    {
        /** \brief Trajectory sample step (s). */
        double dt{0.01};
        /** \brief Arc-length step of the speed profile (m). */
        double ds{0.02};
        /** \brief Fraction of v_max that is planned (room for round-off). */
        double vel_margin{0.995};
        /** \brief Fraction of a_max that is planned, per axis (room for the discretisation). */
        double acc_margin{0.95};
        /** \brief Fraction of the planned acceleration that the centripetal part may use; the
            rest stays available for braking inside a blend. */
        double normal_fraction{0.8};
        /** \brief Preferred corner radius (m); 0 = radius at which a diagonal at full per-axis
            speed is flyable, 2 v_max^2 / (normal_fraction * acc_margin * a_max). */
        double blend_radius{0.0};
        /** \brief Largest tangent length of a corner blend (m): bounds the corner cut. */
        double max_blend_length{1.5};
        /** \brief Halvings of a blend that leaves the corridor before stopping at the corner. */
        int blend_shrink_steps{4};
        /** \brief Turns sharper than this (rad) are stopped at, not blended. */
        double max_blend_turn{3.1};
        /** \brief Arc checks are made with chords of at most this length (m). */
        double check_step{0.05};
    };

    /** \brief A goal inside the waypoints that the trajectory passes at speed instead of stopping:
        the path goes on past it (a tail) to rest at its last waypoint. */
    struct PassThrough
    {
        /** \brief The goal, one of the waypoints (not the last). */
        Eigen::Vector3d goal{Eigen::Vector3d::Zero()};
        /** \brief The corner blend at the goal keeps the path within this distance of it (m). */
        double tolerance{0.1};
        /** \brief Yaw to turn to after the goal (the next target's); NaN holds the goal yaw. */
        double next_yaw{std::numeric_limits<double>::quiet_NaN()};
    };

    /** \brief What the last compute() did. */
    struct TimeParamStats
    {
        /** \brief How the initial velocity was joined to the path. */
        enum class Start
        {
            at_rest,          ///< |v0| ~ 0
            aligned,          ///< v0 along the first segment
            blend,            ///< arc from v0 into the path
            brake,            ///< straight brake along v0, stop, then the path
            brake_and_return  ///< as brake, but back to w0 first (stop point -> w1 invalid)
        };
        /** \brief Start mode used. */
        Start start{Start::at_rest};
        /** \brief Corner blends shrunk because they left the corridor. */
        int blends_shrunk{0};
        /** \brief Corners flown with a stop (sharp turn, or blend impossible). */
        int corner_stops{0};
        /** \brief Duration of the position part (s); the yaw may extend the trajectory. */
        double position_duration{0.0};
        /** \brief Time the goal is passed (s): position_duration unless passing through. */
        double goal_time{0.0};
        /** \brief Passing through: the goal yaw cannot be reached by goal_time at yaw_rate_max
            (compute() returns nullopt then; the caller stops at the goal instead). */
        bool yaw_late{false};
        /** \brief Wall time (ms). */
        double ms{0.0};
    };

    /** \brief Time-parameterises a polyline: corners are blended with circular arcs (tangent
        length limited by the adjacent segments, max_blend_length and a preferred radius; each
        arc is checked with segmentValid and shrunk or dropped when it leaves the corridor), then
        a forward-backward pass over arc length gives the fastest speed profile within the
        per-axis velocity bound, the curvature (centripetal) bound and the per-axis
        acceleration bound of tangential + centripetal acceleration. A v0 not along the first
        segment is joined by a start arc whose initial tangent is v0 (with a straight braking
        lead-in when needed), else by braking along v0 to a stop. Yaw turns from the current yaw
        to the goal yaw at the constant rate that ends with the motion (the arrival); when the
        turn needs longer at yaw_rate_max, the trajectory waits at the goal until it is done.
        The trajectory starts at (w0, v0) and ends at rest at wn with the goal yaw.
        With a PassThrough, the goal is a waypoint before wn: its corner blend stays within the
        tolerance of it, the yaw reaches the goal yaw when the goal is passed (goalTime() of the
        trajectory) and then turns towards next_yaw, and the trajectory ends at rest at wn. */
    class TimeParameterization
    {
    public:
        /** \brief Parameterisation with the given corridor check and limits. */
        TimeParameterization(SegmentValidFn segmentValid, VehicleLimits limits, TimeParamParams params = {})
          : segmentValid_(std::move(segmentValid)), limits_(limits), params_(params)
        {
        }
        /** \brief Trajectory along waypoints (waypoints[0] = current position, at least one
            point) from velocity v0 and yaw yaw0 to rest at waypoints.back() with yawGoal; the
            waypoint segments must already be valid. nullopt when no start manoeuvre is valid
            (even braking along v0 leaves the corridor). */
        std::optional<Trajectory> compute(const Waypoints &waypoints, const Eigen::Vector3d &v0, double yaw0,
                                          double yawGoal, const std::optional<PassThrough> &pass = std::nullopt);
        /** \brief What the last compute() did. */
        const TimeParamStats &stats() const { return stats_; }
        /** \brief Parameters. */
        TimeParamParams &params() { return params_; }

    private:
        struct Impl;
        // Yaw of a trajectory that stops at its goal: one rate, hovering when the turn is slower.
        void stopYaw(std::vector<TrajectorySample> &out, double yaw0, double yawGoal) const;
        // Yaw of a pass-through: the goal yaw at the goal, then towards next_yaw; false when late.
        bool passYaw(std::vector<TrajectorySample> &out, const PassThrough &pass, double yaw0, double yawGoal);
        SegmentValidFn segmentValid_;
        VehicleLimits limits_;
        TimeParamParams params_;
        TimeParamStats stats_;
    };
}  // namespace ompl_scope
