/* ompl_scope: goals the vehicle failed to reach, shared by every planner. */
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ompl_scope
{
    /** \brief Positions that must not be targeted again (within a radius). The simulator adds the
        goals that the trajectory stage could not reach or that made no progress; planners skip
        viewpoints that contains() reports. */
    class Blacklist
    {
    public:
        /** \brief Entries match within radius (m). */
        explicit Blacklist(double radius = 0.3) : radius_(radius) {}
        /** \brief Adds a position. */
        void add(const Eigen::Vector3d &p) { points_.push_back(p); }
        /** \brief True when p is within the radius of an entry. */
        bool contains(const Eigen::Vector3d &p) const
        {
            for (const auto &q : points_)
                if ((q - p).squaredNorm() < radius_ * radius_)
                    return true;
            return false;
        }
        /** \brief Number of entries. */
        std::size_t size() const { return points_.size(); }
        /** \brief Removes all entries. */
        void clear() { points_.clear(); }

    private:
        double radius_;
        std::vector<Eigen::Vector3d> points_;
    };
}  // namespace ompl_scope
