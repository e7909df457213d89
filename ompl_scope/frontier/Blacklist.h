/* ompl_scope: goals the vehicle failed to reach, shared by every planner. */
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace ompl_scope
{
    /** \brief Positions that must not be targeted again (within a radius). The simulator adds the
        goals that the trajectory stage could not reach or that made no progress (and, for a while,
        one of two spots the goals alternate between); planners skip
        viewpoints that contains() reports. */
    class Blacklist
    {
    public:
        /** \brief Entries match within radius (m). */
        explicit Blacklist(double radius = 0.3) : radius_(radius) {}
        /** \brief Adds a position (matched within the default radius). */
        void add(const Eigen::Vector3d &p) { add(p, radius_); }
        /** \brief Adds a position matched within radius r, for good or until expire() passes
            time until. */
        void add(const Eigen::Vector3d &p, double r, double until = std::numeric_limits<double>::infinity())
        {
            points_.push_back(p);
            radii_.push_back(r);
            until_.push_back(until);
        }
        /** \brief Drops the entries added until a time no later than t. */
        void expire(double t)
        {
            std::size_t k = 0;
            for (std::size_t i = 0; i < points_.size(); ++i)
                if (until_[i] > t)
                {
                    points_[k] = points_[i], radii_[k] = radii_[i], until_[k] = until_[i];
                    ++k;
                }
            points_.resize(k), radii_.resize(k), until_.resize(k);
        }
        /** \brief True when p is within the radius of an entry. */
        bool contains(const Eigen::Vector3d &p) const
        {
            for (std::size_t i = 0; i < points_.size(); ++i)
                if ((points_[i] - p).squaredNorm() < radii_[i] * radii_[i])
                    return true;
            return false;
        }
        /** \brief Number of entries. */
        std::size_t size() const { return points_.size(); }
        /** \brief Removes all entries. */
        void clear()
        {
            points_.clear();
            radii_.clear();
            until_.clear();
        }

    private:
        double radius_;
        std::vector<Eigen::Vector3d> points_;
        std::vector<double> radii_;
        std::vector<double> until_;
    };
}  // namespace ompl_scope
