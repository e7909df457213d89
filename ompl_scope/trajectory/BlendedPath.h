/* ompl_scope: a polyline with circular corner blends, and its time-optimal speed profile.
   Building block of TimeParameterization. */
#pragma once

#include "ompl_scope/trajectory/PathSearch.h"

#include <vector>

namespace ompl_scope
{
    /** \brief A straight segment or a circular arc, parameterised by arc length. */
    struct PathPiece
    {
        /** \brief True for an arc. */
        bool arc{false};
        /** \brief Line: start point. Arc: centre. */
        Eigen::Vector3d a{Eigen::Vector3d::Zero()};
        /** \brief Line: unit direction. Arc: unit tangent at the arc start. */
        Eigen::Vector3d d{Eigen::Vector3d::Zero()};
        /** \brief Arc: unit vector from the start point towards the centre. */
        Eigen::Vector3d n{Eigen::Vector3d::Zero()};
        /** \brief Arc radius (m). */
        double radius{0.0};
        /** \brief Length (m). */
        double length{0.0};
        /** \brief Index of the blended corner (arcs), -1 for lines. */
        int corner{-1};
        /** \brief True when the tangent jumps at the end: the speed must be 0 there. */
        bool stop_at_end{false};
        /** \brief Position p, unit tangent t and curvature vector k (= kappa * normal) at s. */
        void eval(double s, Eigen::Vector3d &p, Eigen::Vector3d &t, Eigen::Vector3d &k) const;
    };

    /** \brief Acceleration and velocity bounds used by the speed profile (already with margins). */
    struct ProfileLimits
    {
        /** \brief Per-axis speed bound (m/s). */
        double v_axis;
        /** \brief Per-axis acceleration bound (m/s^2). */
        double a_axis;
        /** \brief Per-axis bound of the centripetal part alone (m/s^2). */
        double a_normal;
        /** \brief Arc-length step (m). */
        double ds;
    };

    /** \brief Polyline q with an arc at each vertex i whose tangent length L[i] > 0. */
    class BlendedPath
    {
    public:
        /** \brief Builds the pieces (L[i] must fit in the adjacent segments). */
        void build(const Waypoints &q, const std::vector<double> &L);
        /** \brief Arc at corner i of q with tangent length L (nullopt when straight). */
        static bool cornerArc(const Waypoints &q, std::size_t i, double L, PathPiece &arc);
        /** \brief Fastest speed profile starting at speed v0 and ending at rest; false when the
            path cannot be entered at v0 (it would need harder braking than allowed). */
        bool profile(double v0, const ProfileLimits &lim);
        /** \brief Time at the end of the profile (s). */
        double duration() const { return time_.empty() ? 0.0 : time_.back(); }
        /** \brief State at time t of the profile: position, velocity, acceleration and the index
            of the piece (clamped to the end at rest). */
        void stateAt(double t, Eigen::Vector3d &p, Eigen::Vector3d &v, Eigen::Vector3d &acc, int &piece) const;
        /** \brief The pieces. */
        const std::vector<PathPiece> &pieces() const { return pieces_; }
        /** \brief Smallest profile speed on arc pieces (m/s); +inf when there are none. */
        double minArcSpeed() const;

    private:
        std::vector<PathPiece> pieces_;
        // Profile samples: arc length, speed, time, piece of the interval starting there.
        std::vector<double> s_, v_, time_;
        std::vector<int> piece_;
        std::vector<double> pieceStart_;
        Eigen::Vector3d end_{Eigen::Vector3d::Zero()};
    };
}  // namespace ompl_scope
