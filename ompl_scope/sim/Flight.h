/* ompl_scope: the flown trajectory of the simulator (current + scheduled next) and the
   trajectories the simulator makes itself (hover, turn in place, braking). */
#pragma once

#include "ompl_scope/trajectory/Trajectory.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ompl_scope
{
    /** \brief A single state: hovering at p with the given yaw. */
    inline Trajectory hoverAt(const Eigen::Vector3d &p, double yaw)
    {
        Trajectory t;
        TrajectorySample s;
        s.p = p;
        s.yaw = yaw;
        t.push_back(s);
        return t;
    }

    /** \brief A full turn in place at the yaw-rate limit: how any planner gets to look around when it
        sees no target yet (e.g. it starts facing a wall). */
    inline Trajectory spinAt(const TrajectorySample &s, double yawRate)
    {
        Trajectory t;
        const double T = 2.0 * M_PI / yawRate;
        for (int i = 0; i * t.dt() <= T + 1e-9; ++i)
        {
            TrajectorySample x;
            x.t = i * t.dt();
            x.p = s.p;
            x.yaw = wrapYaw(s.yaw + yawRate * x.t);
            x.yaw_rate = yawRate;
            t.push_back(x);
        }
        return t;
    }

    /** \brief Straight-line braking from s to rest at the acceleration limit (yaw held): what the
        vehicle does when the map shows its trajectory blocked and no new one is ready, as long as
        the line stays free on the map (else brakeAlong()). */
    inline Trajectory brakeFrom(const TrajectorySample &s, double aMax)
    {
        Trajectory t;
        const double v = s.v.norm();
        const Eigen::Vector3d dir = v > 1e-9 ? Eigen::Vector3d(s.v / v) : Eigen::Vector3d::Zero();
        const double T = v / aMax;
        for (int i = 0;; ++i)
        {
            const double ti = std::min(i * t.dt(), T);
            TrajectorySample x;
            x.t = i * t.dt();
            x.p = s.p + dir * (v * ti - 0.5 * aMax * ti * ti);
            x.v = dir * (v - aMax * ti);
            x.yaw = s.yaw;
            t.push_back(x);
            if (ti >= T)
                break;
        }
        return t;
    }

    /** \brief True when a position at(u), u from t0 to t1 every 0.05 s, fails valid(p), ignoring
        positions within `escape` of at(t0) (the trajectory stage's escape rule lets a path start
        there). */
    template <typename At, typename Valid>
    bool invalidBetween(At &&at, double t0, double t1, double escape, Valid &&valid)
    {
        const Eigen::Vector3d p0 = at(t0);
        for (double u = t0; u <= t1 + 1e-9; u += 0.05)
        {
            const Eigen::Vector3d p = at(u);
            if ((p - p0).norm() > escape && !valid(p))
                return true;
        }
        return false;
    }

    /** \brief The vehicle flies `cur` and switches to `next` at its start time (perfect tracking). */
    struct Flight
    {
        /** \brief Trajectory being flown, and the one scheduled to replace it. */
        Trajectory cur, next;
        /** \brief Simulated start times of cur and next (s). */
        double curStart{0}, nextStart{0};
        /** \brief True while next is scheduled. */
        bool hasNext{false};
        /** \brief State at ts; switches to next once ts reaches its start. */
        TrajectorySample at(double ts)
        {
            if (hasNext && ts >= nextStart - 1e-9)
            {
                cur = std::move(next);
                curStart = nextStart;
                hasNext = false;
            }
            return cur.sample(ts - curStart);
        }
        /** \brief State at ts without switching (ts may lie past a pending switch). */
        TrajectorySample peek(double ts) const
        {
            return hasNext && ts >= nextStart ? next.sample(ts - nextStart) : cur.sample(ts - curStart);
        }
        /** \brief Time left from ts until the last scheduled trajectory passes its goal (s): its
            end, unless it passes the goal at speed and flies on to rest (Trajectory::goalTime()). */
        double remaining(double ts) const
        {
            return hasNext ? next.goalTime() + nextStart - ts : cur.goalTime() + curStart - ts;
        }
        /** \brief remaining(ts) as a planner sees it: a trajectory that passes its goal at speed flies on
            along its tail while the planner plans, so its replan-before-end time (s) counts from the
            goal passage (at most to the end of the tail). */
        double remainingFor(double ts, double replanBeforeEnd) const
        {
            const Trajectory &last = hasNext ? next : cur;
            const double r = remaining(ts);
            return last.goalTime() < last.duration() ? std::min(r + replanBeforeEnd, untilEnd(ts)) : r;
        }
        /** \brief Time left from ts to the end of the last scheduled trajectory (s). */
        double untilEnd(double ts) const
        {
            return hasNext ? next.duration() + nextStart - ts : cur.duration() + curStart - ts;
        }
        /** \brief True when a state flown after ts fails valid(p), ignoring states within `escape` of
            the position at ts (the trajectory stage's escape rule lets a path start there). */
        template <typename Valid>
        bool blockedAfter(double ts, double escape, Valid &&valid) const
        {
            return invalidBetween([this](double u) { return peek(u).p; }, ts, ts + untilEnd(ts), escape, valid);
        }
    };
    /** \brief Braking to rest at the acceleration limit along the path flight f flies from ts (yaw
        held): the stop for a blocked trajectory whose straight-line stop would leave the checked
        path, e.g. a curve along a wall. The path up to the blocking point was valid on the map, and
        the braking distance along it is the straight line's. Deceleration along the path is the
        limit; a curve's sideways acceleration comes on top, at most the flown trajectory's own
        there (its speed at each point of the path is lower). */
    inline Trajectory brakeAlong(const Flight &f, double ts, double aMax)
    {
        const TrajectorySample s0 = f.peek(ts);
        const double v0 = s0.v.norm();
        const double stop = v0 * v0 / (2.0 * aMax);
        // The path ahead as a polyline with its arc length, up to the braking distance.
        std::vector<Eigen::Vector3d> pts{s0.p};
        std::vector<double> arc{0.0};
        const double end = ts + f.untilEnd(ts);
        for (double u = ts + 0.01; u <= end + 1e-9 && arc.back() < stop; u += 0.01)
        {
            const Eigen::Vector3d p = f.peek(u).p;
            const double d = (p - pts.back()).norm();
            if (d < 1e-9)
                continue;
            pts.push_back(p);
            arc.push_back(arc.back() + d);
        }
        Trajectory t;
        const double T = v0 / aMax;
        std::size_t k = 0;  // segment [k, k + 1] holding the current arc length
        for (int i = 0;; ++i)
        {
            const double ti = std::min(i * t.dt(), T);
            const double s = std::min(v0 * ti - 0.5 * aMax * ti * ti, arc.back());
            while (k + 2 < pts.size() && arc[k + 1] < s)
                ++k;
            TrajectorySample x;
            x.t = i * t.dt();
            x.yaw = s0.yaw;
            if (pts.size() < 2)
                x.p = s0.p;
            else
            {
                const double len = arc[k + 1] - arc[k];
                const double w = std::clamp((s - arc[k]) / len, 0.0, 1.0);
                x.p = pts[k] + w * (pts[k + 1] - pts[k]);
                x.v = (pts[k + 1] - pts[k]) / len * (v0 - aMax * ti);
            }
            const bool atEnd = ti >= T || s >= arc.back();
            if (atEnd)
                x.v.setZero();
            t.push_back(x);
            if (atEnd)
                break;
        }
        return t;
    }

    /** \brief True when every state of trajectory tr (every 0.05 s) passes valid(p), ignoring states
        within `escape` of its start (the trajectory stage's escape rule). */
    template <typename Valid>
    bool trajectoryFree(const Trajectory &tr, double escape, Valid &&valid)
    {
        if (tr.empty())
            return true;
        const Eigen::Vector3d p0 = tr.samples().front().p;
        if (invalidBetween([&tr](double u) { return tr.sample(u).p; }, 0.0, tr.duration(), escape, valid))
            return false;
        return valid(tr.samples().back().p) || (tr.samples().back().p - p0).norm() <= escape;
    }
}  // namespace ompl_scope
