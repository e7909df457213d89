/* ompl_scope: blended polyline and its forward-backward speed profile. */
#include "ompl_scope/trajectory/BlendedPath.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ompl_scope
{
    namespace
    {
        struct Geo
        {
            Eigen::Vector3d t, k;
        };

        double vlimAt(const Geo &g, const ProfileLimits &lim)
        {
            double v = lim.v_axis / g.t.cwiseAbs().maxCoeff();
            const double km = g.k.cwiseAbs().maxCoeff();
            if (km > 1e-12)
                v = std::min(v, std::sqrt(lim.a_normal / km));
            return v;
        }

        // Tangential accelerations a with |a t_i + v^2 k_i| <= a_axis on every axis: [lo, hi].
        void accBounds(double v, const Geo &g, double amax, double &lo, double &hi)
        {
            lo = -std::numeric_limits<double>::infinity();
            hi = std::numeric_limits<double>::infinity();
            for (int i = 0; i < 3; ++i)
            {
                const double c = v * v * g.k[i], ti = g.t[i];
                if (std::abs(ti) < 1e-9)
                {
                    if (std::abs(c) > amax)
                        lo = hi = 0.0, i = 3;  // centripetal part alone is too large
                    continue;
                }
                double l = (-amax - c) / ti, h = (amax - c) / ti;
                if (ti < 0)
                    std::swap(l, h);
                lo = std::max(lo, l);
                hi = std::min(hi, h);
            }
        }
    }  // namespace

    void PathPiece::eval(double s, Eigen::Vector3d &p, Eigen::Vector3d &t, Eigen::Vector3d &k) const
    {
        if (!arc)
        {
            p = a + s * d;
            t = d;
            k.setZero();
            return;
        }
        const double phi = s / radius, c = std::cos(phi), sn = std::sin(phi);
        p = a - radius * c * n + radius * sn * d;
        t = sn * n + c * d;
        k = (c * n - sn * d) / radius;
    }

    bool BlendedPath::cornerArc(const Waypoints &q, std::size_t i, double L, PathPiece &arc)
    {
        const Eigen::Vector3d d1 = (q[i] - q[i - 1]).normalized(), d2 = (q[i + 1] - q[i]).normalized();
        const double cth = std::clamp(d1.dot(d2), -1.0, 1.0), th = std::acos(cth);
        const Eigen::Vector3d perp = d2 - cth * d1;
        if (th < 1e-6 || perp.norm() < 1e-9 || L <= 0.0)
            return false;
        arc.arc = true;
        arc.n = perp.normalized();
        arc.d = d1;
        arc.radius = L / std::tan(0.5 * th);
        arc.a = q[i] - L * d1 + arc.radius * arc.n;
        arc.length = arc.radius * th;
        arc.corner = (int)i;
        arc.stop_at_end = false;
        return true;
    }

    void BlendedPath::build(const Waypoints &q, const std::vector<double> &L)
    {
        pieces_.clear();
        end_ = q.back();
        for (std::size_t j = 0; j + 1 < q.size(); ++j)
        {
            const Eigen::Vector3d d = (q[j + 1] - q[j]).normalized();
            PathPiece line;
            line.a = q[j] + L[j] * d;
            line.d = d;
            line.length = (q[j + 1] - q[j]).norm() - L[j] - L[j + 1];
            if (line.length > 1e-9)
                pieces_.push_back(line);
            if (j + 2 >= q.size())
                break;
            PathPiece arc;
            if (cornerArc(q, j + 1, L[j + 1], arc))
                pieces_.push_back(arc);
            else if (!pieces_.empty() && d.dot((q[j + 2] - q[j + 1]).normalized()) < 1.0 - 1e-12)
                pieces_.back().stop_at_end = true;  // unblended turn: stop at the corner
        }
    }

    bool BlendedPath::profile(double v0, const ProfileLimits &lim)
    {
        s_.clear(), v_.clear(), time_.clear(), piece_.clear(), pieceStart_.clear();
        std::vector<Geo> g0, g1;  // geometry at the two ends of each interval, in its piece
        double S = 0.0;
        for (std::size_t p = 0; p < pieces_.size(); ++p)
        {
            const PathPiece &pc = pieces_[p];
            pieceStart_.push_back(S);
            const int n = std::max(2, (int)std::ceil(pc.length / lim.ds));
            Eigen::Vector3d pos;
            Geo prev;
            pc.eval(0.0, pos, prev.t, prev.k);
            for (int i = 0; i < n; ++i)
            {
                Geo next;
                pc.eval(pc.length * (i + 1) / n, pos, next.t, next.k);
                s_.push_back(S + pc.length * i / n);
                piece_.push_back((int)p);
                g0.push_back(prev), g1.push_back(next);
                prev = next;
            }
            S += pc.length;
        }
        s_.push_back(S);
        const std::size_t N = s_.size() - 1;  // intervals
        if (N == 0)
        {
            v_ = {0.0}, time_ = {0.0};
            return v0 < 1e-9;
        }
        // Speed limits at the samples (both adjacent pieces; 0 where the tangent jumps).
        // Each sample's limit holds at both ends of both adjacent intervals (on a tight arc the
        // normal turns noticeably within one interval).
        std::vector<double> w(N + 1), vi(N);
        for (std::size_t k = 0; k < N; ++k)
            vi[k] = std::min(vlimAt(g0[k], lim), vlimAt(g1[k], lim));
        for (std::size_t k = 1; k < N; ++k)
        {
            const double vl = std::min(vi[k - 1], vi[k]);
            const bool stop = piece_[k] != piece_[k - 1] && pieces_[piece_[k - 1]].stop_at_end;
            w[k] = stop ? 0.0 : vl * vl;
        }
        w[0] = v0 * v0, w[N] = 0.0;
        double lo, hi, lo2, hi2;
        for (std::size_t k = 0; k < N; ++k)  // forward: accelerate as hard as allowed
        {
            const double ds = s_[k + 1] - s_[k];
            for (int it = 0; it < 2; ++it)  // bounds at the interval's start, then end speed
            {
                const double v = std::sqrt(it == 0 ? w[k] : std::max(w[k], w[k + 1]));
                accBounds(v, g0[k], lim.a_axis, lo, hi);
                accBounds(v, g1[k], lim.a_axis, lo2, hi2);
                hi = std::min(hi, hi2), lo = std::max(lo, lo2);
                if (hi < lo)
                    return false;  // entered too fast for the curvature
                w[k + 1] = std::max(0.0, std::min(w[k + 1], w[k] + 2.0 * hi * ds));
            }
        }
        for (std::size_t k = N; k-- > 0;)  // backward: brake as hard as allowed
        {
            const double ds = s_[k + 1] - s_[k];
            for (int it = 0; it < 2; ++it)
            {
                const double v = std::sqrt(it == 0 ? w[k + 1] : std::max(w[k], w[k + 1]));
                accBounds(v, g0[k], lim.a_axis, lo, hi);
                accBounds(v, g1[k], lim.a_axis, lo2, hi2);
                lo = std::max(lo, lo2);
                w[k] = std::min(w[k], w[k + 1] + 2.0 * std::max(0.0, -lo) * ds);
            }
        }
        if (w[0] < v0 * v0 * (1.0 - 1e-9) - 1e-12)
            return false;  // cannot brake in time from v0
        v_.resize(N + 1), time_.resize(N + 1);
        v_[0] = v0, time_[0] = 0.0;
        for (std::size_t k = 0; k < N; ++k)
        {
            v_[k + 1] = std::sqrt(w[k + 1]);
            const double vs = v_[k] + v_[k + 1];
            time_[k + 1] = time_[k] + (vs > 1e-12 ? 2.0 * (s_[k + 1] - s_[k]) / vs : 0.0);
        }
        return true;
    }

    void BlendedPath::stateAt(double t, Eigen::Vector3d &p, Eigen::Vector3d &v, Eigen::Vector3d &acc, int &piece) const
    {
        if (pieces_.empty() || t >= time_.back())
        {
            p = end_, v.setZero(), acc.setZero();
            piece = (int)pieces_.size() - 1;
            return;
        }
        std::size_t k = std::upper_bound(time_.begin(), time_.end(), t) - time_.begin();
        k = std::min(std::max<std::size_t>(k, 1), time_.size() - 1) - 1;
        const double ds = s_[k + 1] - s_[k], tau = t - time_[k];
        const double a = (v_[k + 1] * v_[k + 1] - v_[k] * v_[k]) / (2.0 * ds);
        const double s = std::clamp(s_[k] + v_[k] * tau + 0.5 * a * tau * tau, s_[k], s_[k + 1]);
        const double sd = std::max(0.0, v_[k] + a * tau);
        piece = piece_[k];
        Eigen::Vector3d tan, kv;
        pieces_[piece].eval(s - pieceStart_[piece], p, tan, kv);
        v = sd * tan;
        acc = a * tan + sd * sd * kv;
    }

    double BlendedPath::minArcSpeed() const
    {
        double m = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k + 1 < v_.size(); ++k)
            if (pieces_[piece_[k]].arc)
                m = std::min({m, v_[k], v_[k + 1]});
        return m;
    }
}  // namespace ompl_scope
