/* ompl_scope: time parameterisation (corner blends, start manoeuvre, speed profile, yaw). */
#include "ompl_scope/trajectory/TimeParameterization.h"

#include "ompl_scope/trajectory/BlendedPath.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ompl_scope
{
    struct TimeParameterization::Impl
    {
        TimeParameterization &self;
        ProfileLimits lim;
        BlendedPath path;
        std::vector<TrajectorySample> samples;  // position part at t = j * dt
        int stops{0};
        const PassThrough *pass{nullptr};

        // The goal a pass-through keeps close to (its blend is capped, its vertex stays put).
        bool pinned(const Waypoints &q, std::size_t i) const
        {
            return pass != nullptr && i + 1 < q.size() && (q[i] - pass->goal).norm() < 1e-9;
        }

        double turn(const Waypoints &q, std::size_t i) const
        {
            const Eigen::Vector3d d1 = (q[i] - q[i - 1]).normalized(), d2 = (q[i + 1] - q[i]).normalized();
            return std::acos(std::clamp(d1.dot(d2), -1.0, 1.0));
        }

        bool arcValid(const PathPiece &arc) const
        {
            const int m = std::max(1, (int)std::ceil(arc.length / self.params_.check_step));
            Eigen::Vector3d a, b, t, k;
            arc.eval(0.0, a, t, k);
            for (int i = 1; i <= m; ++i, a = b)
            {
                arc.eval(arc.length * i / m, b, t, k);
                if (!self.segmentValid_(a, b))
                    return false;
            }
            return true;
        }

        // Largest tangent length the segments, the cap and the preferred radius allow at q[i].
        double maxBlend(const Waypoints &q, std::size_t i) const
        {
            const TimeParamParams &pp = self.params_;
            const double V = self.limits_.v_max;
            const double R = pp.blend_radius > 0 ? pp.blend_radius : 2.0 * V * V / lim.a_normal;
            const double th = turn(q, i);
            if (th < 1e-6 || th > pp.max_blend_turn)
                return 0.0;
            // A segment touching a path end is free on that side: it may be used entirely.
            const double fin = i == 1 ? 1.0 : 0.5, fout = i + 2 == q.size() ? 1.0 : 0.5;
            double l = std::min({fin * (q[i] - q[i - 1]).norm(), fout * (q[i + 1] - q[i]).norm(), pp.max_blend_length,
                                 R * std::tan(0.5 * th)});
            if (pinned(q, i))  // the arc's middle, l tan(th/2)-scaled, stays within the tolerance
                l = std::min(l, pass->tolerance * std::tan(0.5 * th) / (1.0 / std::cos(0.5 * th) - 1.0));
            return l;
        }

        bool blendValid(const Waypoints &q, std::size_t i, double l) const
        {
            PathPiece arc;
            return !BlendedPath::cornerArc(q, i, l, arc) || arcValid(arc);
        }

        // Halves l until the arc passes the corridor check; 0 = stop at the corner.
        double fitBlend(const Waypoints &q, std::size_t i, double l) const
        {
            for (int k = 0; l > 0.0 && k <= self.params_.blend_shrink_steps; ++k, l *= 0.5)
                if (blendValid(q, i, l))
                    return l;
            return 0.0;
        }

        // Tangent lengths per vertex. A shortcut path hugs obstacles at its corners, where an
        // inside-cutting arc collides: then the corner is first moved outwards along its
        // bisector (both new segments checked) to make room, and only then shrunk. Vertex 1 is
        // not moved when moving (the first segment must stay along v0).
        std::vector<double> initialBlends(Waypoints &q, bool moving)
        {
            std::vector<double> L(q.size(), 0.0);
            for (std::size_t i = 1; i + 1 < q.size(); ++i)
            {
                const double l0 = maxBlend(q, i);
                if (l0 <= 0.0)
                    continue;
                if (blendValid(q, i, l0))
                {
                    L[i] = l0;
                    continue;
                }
                bool moved = false;
                const Eigen::Vector3d d1 = (q[i] - q[i - 1]).normalized(), d2 = (q[i + 1] - q[i]).normalized();
                const Eigen::Vector3d out = (d1 - d2).normalized();
                const double half = 0.5 * turn(q, i);
                const double dmid = l0 / std::tan(half) * (1.0 / std::cos(half) - 1.0);  // vertex -> arc middle
                for (double f : {1.0, 0.5, 0.25})
                {
                    if ((moving && i == 1) || pinned(q, i))
                        break;
                    Waypoints q2 = q;
                    q2[i] += f * dmid * out;
                    if (!self.segmentValid_(q2[i - 1], q2[i]) || !self.segmentValid_(q2[i], q2[i + 1]))
                        continue;
                    const double l2 = fitBlend(q2, i, maxBlend(q2, i));
                    const double lp =
                        i > 1 && L[i - 1] > 0 ? fitBlend(q2, i - 1, std::min(L[i - 1], maxBlend(q2, i - 1))) : 0.0;
                    if (l2 < 0.5 * l0 || (L[i - 1] > 0 && lp < 0.5 * L[i - 1]))
                        continue;
                    q = q2, L[i] = l2, L[i - 1] = lp, moved = true;
                    break;
                }
                if (!moved)
                    L[i] = fitBlend(q, i, 0.5 * l0);
            }
            return L;
        }

        // Profile + sampling of one candidate polyline; blends whose samples leave the corridor
        // are halved (then dropped) and the whole profile redone.
        bool attempt(Waypoints q, double speed, bool stopAtFirst = false)
        {
            std::vector<double> L = initialBlends(q, speed > 0.0);
            if (stopAtFirst && L.size() > 2)
                L[1] = 0.0;  // a straight brake to rest at q[1] is always enterable
            const double dt = self.params_.dt;
            for (int iter = 0; iter <= self.params_.blend_shrink_steps + 1; ++iter)
            {
                path.build(q, L);
                if (!path.profile(speed, lim))
                    return false;
                const std::size_t N = (std::size_t)std::ceil(path.duration() / dt - 1e-9);
                samples.assign(N + 1, TrajectorySample{});
                std::vector<bool> bad(q.size(), false);
                bool anyBad = false;
                int prevPiece = -1;
                for (std::size_t j = 0; j <= N; ++j)
                {
                    TrajectorySample &s = samples[j];
                    int piece;
                    s.t = j * dt;
                    path.stateAt(s.t, s.p, s.v, s.a, piece);
                    if (j > 0)
                        for (int pc : {prevPiece, piece})
                            if (pc >= 0 && path.pieces()[pc].arc && !self.segmentValid_(samples[j - 1].p, s.p))
                                bad[path.pieces()[pc].corner] = anyBad = true;
                    prevPiece = piece;
                }
                if (!anyBad)
                {
                    stops = 0;
                    for (std::size_t i = 1; i + 1 < q.size(); ++i)
                        stops += (L[i] <= 0.0 && turn(q, i) > 1e-6);
                    return true;
                }
                for (std::size_t i = 0; i < q.size(); ++i)
                    if (bad[i])
                    {
                        L[i] = (L[i] < 0.02 || iter >= self.params_.blend_shrink_steps) ? 0.0 : 0.5 * L[i];
                        ++self.stats_.blends_shrunk;
                    }
            }
            return false;
        }
    };

    void TimeParameterization::stopYaw(std::vector<TrajectorySample> &out, double yaw0, double yawGoal) const
    {
        // One constant rate that finishes with the motion, or at yaw_rate_max when slower.
        const double dt = params_.dt, dyaw = wrapYaw(yawGoal - yaw0);
        const double tYaw = std::abs(dyaw) / (0.99 * limits_.yaw_rate_max);
        const double T = std::max(stats_.position_duration, tYaw);
        const std::size_t N = (std::size_t)std::ceil(T / dt - 1e-9);
        const double rate = T > 0 ? dyaw / T : 0.0;
        out.reserve(N + 1);
        while (out.size() < N + 1)
        {
            TrajectorySample s = out.back();
            s.t = out.size() * dt, s.v.setZero(), s.a.setZero();
            out.push_back(s);
        }
        for (TrajectorySample &s : out)
        {
            const bool turning = s.t < T - 1e-12;
            s.yaw = turning ? wrapYaw(yaw0 + rate * s.t) : wrapYaw(yawGoal);
            s.yaw_rate = turning ? rate : 0.0;
        }
    }

    bool TimeParameterization::passYaw(std::vector<TrajectorySample> &out, const PassThrough &pass, double yaw0,
                                       double yawGoal)
    {
        // The goal is passed at the sample nearest to it; the view from there needs the goal yaw.
        std::size_t g = 0;
        for (std::size_t j = 1; j < out.size(); ++j)
            if ((out[j].p - pass.goal).squaredNorm() < (out[g].p - pass.goal).squaredNorm())
                g = j;
        const double tg = out[g].t, rateMax = 0.99 * limits_.yaw_rate_max;
        const double dyaw = wrapYaw(yawGoal - yaw0);
        stats_.goal_time = tg;
        stats_.yaw_late = std::abs(dyaw) > rateMax * tg + 1e-9;
        if (stats_.yaw_late)
            return false;
        const double rate = tg > 0 ? dyaw / tg : 0.0;
        // After the goal: towards the next target's yaw as far as the rest of the flight allows.
        const double rest = out.back().t - tg;
        const double dnext = std::isnan(pass.next_yaw) ? 0.0 : wrapYaw(pass.next_yaw - yawGoal);
        const double rate2 = rest > 0 ? std::clamp(dnext / rest, -rateMax, rateMax) : 0.0;
        for (TrajectorySample &s : out)
        {
            const bool before = s.t < tg - 1e-12;
            s.yaw = before ? wrapYaw(yaw0 + rate * s.t) : wrapYaw(yawGoal + rate2 * (s.t - tg));
            s.yaw_rate = before ? rate : rate2;
        }
        out.back().yaw_rate = 0.0;
        return true;
    }

    std::optional<Trajectory> TimeParameterization::compute(const Waypoints &waypoints, const Eigen::Vector3d &v0,
                                                            double yaw0, double yawGoal,
                                                            const std::optional<PassThrough> &pass)
    {
        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        stats_ = {};
        if (waypoints.empty())
            return std::nullopt;
        Impl im{*this,
                {limits_.v_max * params_.vel_margin, limits_.a_max * params_.acc_margin,
                 limits_.a_max * params_.acc_margin * params_.normal_fraction, params_.ds},
                {},
                {},
                0,
                pass ? &*pass : nullptr};
        Waypoints q{waypoints.front()};
        for (const Eigen::Vector3d &w : waypoints)
            if ((w - q.back()).norm() > 1e-6)
                q.push_back(w);

        using Start = TimeParamStats::Start;
        const double speed = v0.norm();
        bool ok = false;
        if (speed < 1e-6)
        {
            stats_.start = Start::at_rest;
            ok = im.attempt(q, 0.0);
        }
        else
        {
            const Eigen::Vector3d u0 = v0 / speed;
            const double th0 =
                q.size() > 1 ? std::acos(std::clamp(u0.dot((q[1] - q[0]).normalized()), -1.0, 1.0)) : M_PI;
            if (th0 < 1e-6)
            {
                stats_.start = Start::aligned;
                ok = im.attempt(q, speed);
            }
            else if (th0 < params_.max_blend_turn)
            {
                // Start arc: a virtual corner c ahead along v0; its blend starts at w0 tangent to
                // v0 (or after a straight braking lead-in when the blend is shorter than |c - w0|).
                const double sStop = speed * speed / (2.0 * im.lim.a_axis);
                const double Lideal = speed * speed / im.lim.a_normal * std::tan(0.5 * th0);
                std::vector<double> cand{Lideal, 1.5 * Lideal, 0.5 * sStop, sStop, 1.5 * sStop, 2 * sStop, 3 * sStop};
                for (double &c : cand)
                    c = std::clamp(c, 0.02, 4.0);
                std::sort(cand.begin(), cand.end());
                for (double Lc : cand)
                {
                    const Eigen::Vector3d c = q[0] + Lc * u0;
                    if ((q[1] - c).norm() < 1e-3 || !segmentValid_(q[0], c) || !segmentValid_(c, q[1]))
                        continue;
                    Waypoints qc{q[0], c};
                    qc.insert(qc.end(), q.begin() + 1, q.end());
                    if ((ok = im.attempt(qc, speed)))
                    {
                        stats_.start = Start::blend;
                        break;
                    }
                }
            }
            if (!ok)
            {
                // Brake straight along v0 (per-axis limited deceleration), then join the path.
                const double aAlong = im.lim.a_axis / u0.cwiseAbs().maxCoeff();
                const Eigen::Vector3d c = q[0] + (1.02 * speed * speed / (2.0 * aAlong) + 0.01) * u0;
                if (segmentValid_(q[0], c))
                {
                    Waypoints qc{q[0], c};
                    const bool direct = q.size() > 1 && segmentValid_(c, q[1]);
                    stats_.start = direct ? Start::brake : Start::brake_and_return;
                    qc.insert(qc.end(), q.begin() + (direct ? 1 : 0), q.end());
                    ok = im.attempt(qc, speed) || im.attempt(qc, speed, true);
                }
            }
        }
        if (!ok)
        {
            stats_.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            return std::nullopt;
        }
        stats_.corner_stops = im.stops;
        stats_.position_duration = im.path.duration();

        Trajectory traj(params_.dt);
        auto &out = traj.samples();
        out = std::move(im.samples);
        stats_.goal_time = stats_.position_duration;
        if (pass && !passYaw(out, *pass, yaw0, yawGoal))
        {
            stats_.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            return std::nullopt;
        }
        if (pass)
            traj.setGoalTime(stats_.goal_time);
        else
            stopYaw(out, yaw0, yawGoal);
        out.front().p = q.front();
        out.front().v = v0;  // exact (the profile starts at |v0| along v0's direction)
        out.back().p = q.back();
        stats_.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        return traj;
    }
}  // namespace ompl_scope
