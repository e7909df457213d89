/* ompl_scope: a time-sampled flyable trajectory (position, velocity, acceleration, yaw). */
#pragma once

#include "ompl_scope/util/Angle.h"

#include <Eigen/Core>
#include <vector>

namespace ompl_scope
{
    /** \brief One state of a trajectory at time t. */
    struct TrajectorySample
    {
        /** \brief Time since the trajectory start (s). */
        double t{0.0};
        /** \brief Position (m). */
        Eigen::Vector3d p{Eigen::Vector3d::Zero()};
        /** \brief Velocity (m/s). */
        Eigen::Vector3d v{Eigen::Vector3d::Zero()};
        /** \brief Acceleration (m/s^2). */
        Eigen::Vector3d a{Eigen::Vector3d::Zero()};
        /** \brief Yaw in (-pi, pi] (rad). */
        double yaw{0.0};
        /** \brief Yaw rate (rad/s). */
        double yaw_rate{0.0};
    };

    /** \brief States sampled at a fixed time step dt; sample i is at t = i * dt. The last sample
        is at rest; sample(t) beyond the end returns it. A trajectory that passes its goal at
        speed and flies on to rest further along (TrajectoryPlanner's pass-through) marks the
        time it passes the goal (goalTime()); otherwise the goal is the end. */
    class Trajectory
    {
    public:
        /** \brief Empty trajectory with step dt. */
        explicit Trajectory(double dt = 0.01) : dt_(dt) {}

        /** \brief Time step between samples (s). */
        double dt() const { return dt_; }
        /** \brief Time of the last sample (s); 0 when empty. */
        double duration() const { return samples_.empty() ? 0.0 : samples_.back().t; }
        /** \brief True when there are no samples. */
        bool empty() const { return samples_.empty(); }
        /** \brief Number of samples. */
        std::size_t size() const { return samples_.size(); }
        /** \brief Path length: sum of the distances between consecutive samples (m). */
        double length() const;
        /** \brief State at time t, linearly interpolated (yaw along the shorter arc); clamped to
            the first sample for t < 0 and to the last (at rest) for t > duration(). Must not be
            called on an empty trajectory. */
        TrajectorySample sample(double t) const;
        /** \brief Read access to the samples. */
        const std::vector<TrajectorySample> &samples() const { return samples_; }
        /** \brief Write access to the samples (the caller keeps t[i] = i * dt). */
        std::vector<TrajectorySample> &samples() { return samples_; }
        /** \brief Appends a sample (its t must be size() * dt). */
        void push_back(const TrajectorySample &s) { samples_.push_back(s); }
        /** \brief Removes all samples. */
        void clear() { samples_.clear(), goalTime_ = -1.0; }
        /** \brief Time at which the goal is passed (s): duration() unless setGoalTime() was called. */
        double goalTime() const { return goalTime_ >= 0.0 ? goalTime_ : duration(); }
        /** \brief Marks the time the goal is passed (s); < 0 means the end. */
        void setGoalTime(double t) { goalTime_ = t; }

    private:
        double dt_;
        double goalTime_{-1.0};
        std::vector<TrajectorySample> samples_;
    };
}  // namespace ompl_scope
