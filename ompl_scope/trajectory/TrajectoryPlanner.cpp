/* ompl_scope: TrajectoryPlanner. */
#include "ompl_scope/trajectory/TrajectoryPlanner.h"

#include <chrono>
#include <cmath>

namespace ompl_scope
{
    namespace
    {
        using Clock = std::chrono::steady_clock;
        double msSince(Clock::time_point t0)
        {
            return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        }
        double angle(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
        {
            return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
        }
    }  // namespace

    const char *toString(PlanStatus s)
    {
        switch (s)
        {
            case PlanStatus::ok:
                return "ok";
            case PlanStatus::start_invalid:
                return "start_invalid";
            case PlanStatus::goal_invalid:
                return "goal_invalid";
            case PlanStatus::no_path:
                return "no_path";
            case PlanStatus::time_param_failed:
                return "time_param_failed";
        }
        return "?";
    }

    TrajectoryResult TrajectoryPlanner::plan(const TrajectoryRequest &req) const
    {
        TrajectoryResult res;
        res.trajectory = Trajectory(params_.time.dt);
        if (!pointValid_(req.goal_p))
            return res.status = PlanStatus::goal_invalid, res;

        // Escape rule: from an invalid start, states closer than escape_distance to the start
        // count as valid; everything farther must be valid as usual.
        PointValidFn point = pointValid_;
        SegmentValidFn segment = segmentValid_;
        if (!pointValid_(req.start_p))
        {
            res.start_relaxed = true;
            const Eigen::Vector3d s0 = req.start_p;
            const double r = params_.escape_distance, step = params_.escape_check_step;
            point = [this, s0, r](const Eigen::Vector3d &p) { return (p - s0).norm() <= r || pointValid_(p); };
            segment = [this, point, step](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
            { return segmentValid_(a, b) || sampledSegmentValid(point, a, b, step); };
        }

        auto t0 = Clock::now();
        std::optional<Waypoints> path;
        if (req.hint && !req.hint->empty())
        {
            Waypoints h = *req.hint;
            if ((h.front() - req.start_p).norm() > 1e-6)
                h.insert(h.begin(), req.start_p);
            if ((h.back() - req.goal_p).norm() > 1e-6)
                h.push_back(req.goal_p);
            if (pathValid(h, segment))
                path = std::move(h), res.used_hint = true;
        }
        if (!path)
        {
            PathSearch search(point, segment, params_.search);
            path = search.search(req.start_p, req.goal_p);
        }
        res.search_ms = msSince(t0);
        if (!path)
            return res.status = res.start_relaxed ? PlanStatus::start_invalid : PlanStatus::no_path, res;

        t0 = Clock::now();
        res.waypoints = shortcut(*path, si_, segment, params_.shortcut);
        res.path_length = pathLength(res.waypoints);
        res.shortcut_ms = msSince(t0);

        t0 = Clock::now();
        TimeParameterization tp(segment, req.limits, params_.time);
        std::optional<Trajectory> traj;
        if (req.pass_through)
        {
            const std::size_t n = res.waypoints.size();
            const Eigen::Vector3d arrive =
                n >= 2 ? Eigen::Vector3d(res.waypoints[n - 1] - res.waypoints[n - 2]) : req.start_v;
            res.tail = passTail(req.goal_p, arrive, req.next, point, segment);
            if (!res.tail.empty())
            {
                Waypoints w = res.waypoints;
                w.insert(w.end(), res.tail.begin(), res.tail.end());
                PassThrough pass;
                pass.goal = req.goal_p;
                pass.tolerance = params_.pass_tolerance;
                pass.next_yaw = req.next_yaw;
                traj = tp.compute(w, req.start_v, req.start_yaw, req.goal_yaw, pass);
                if (!traj)
                {
                    res.yaw_late = tp.stats().yaw_late;
                    res.tail.clear();  // stop at the goal instead (e.g. its yaw needs the time)
                }
            }
        }
        if (!traj)
            traj = tp.compute(res.waypoints, req.start_v, req.start_yaw, req.goal_yaw);
        res.parameterize_ms = msSince(t0);
        res.time_stats = tp.stats();
        if (!traj)
            return res.status = PlanStatus::time_param_failed, res;
        res.trajectory = std::move(*traj);
        res.status = PlanStatus::ok;
        return res;
    }

    Waypoints TrajectoryPlanner::passTail(const Eigen::Vector3d &goal, const Eigen::Vector3d &arrive,
                                          const std::optional<Eigen::Vector3d> &next, const PointValidFn &point,
                                          const SegmentValidFn &segment) const
    {
        std::vector<Eigen::Vector3d> dirs;
        if (next && (*next - goal).norm() >= 0.3)
            dirs.push_back((*next - goal).normalized());
        if (arrive.norm() > 1e-6)
            dirs.push_back(arrive.normalized());
        for (const Eigen::Vector3d &u : dirs)
            for (double len : params_.tail_lengths)
            {
                const Eigen::Vector3d end = goal + len * u;
                if (point(end) && segment(goal, end))
                    return {end};
            }
        return {};
    }

    double estimateTime(const Waypoints &w, const Eigen::Vector3d &v0, const VehicleLimits &limits)
    {
        if (w.size() < 2)
            return v0.norm() / limits.a_max;
        const double turnCost = limits.v_max / limits.a_max;
        double t = pathLength(w) / limits.v_max + 0.5 * turnCost;
        for (std::size_t i = 1; i + 1 < w.size(); ++i)
            t += turnCost * angle(w[i] - w[i - 1], w[i + 1] - w[i]) / M_PI;
        if (v0.norm() > 1e-6)
            t += v0.norm() / limits.a_max * angle(v0, w[1] - w[0]) / M_PI;
        return t;
    }
}  // namespace ompl_scope
