/* ompl_scope: the flown trajectory of the simulator (current + scheduled next) and the
   trajectories the simulator makes itself (hover, turn in place, braking). */
#pragma once

#include "ompl_scope/trajectory/Trajectory.h"

#include <algorithm>
#include <cmath>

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
        vehicle does when the map shows its trajectory blocked and no new one is ready. */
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
            const Eigen::Vector3d p0 = peek(ts).p;
            const double end = ts + untilEnd(ts);
            for (double u = ts; u <= end + 1e-9; u += 0.05)
            {
                const Eigen::Vector3d p = peek(u).p;
                if ((p - p0).norm() > escape && !valid(p))
                    return true;
            }
            return false;
        }
    };
}  // namespace ompl_scope
