#include "ompl_scope/sim/TrajectoryStage.h"

namespace ompl_scope
{
    TrajectoryStage::TrajectoryStage(const MapValidityChecker &checker, ompl::base::SpaceInformationPtr si,
                                     const VehicleLimits &limits, bool passThrough)
      : checker_(checker)
      , limits_(limits)
      , passThrough_(passThrough)
      , point_([&checker](const Eigen::Vector3d &p) { return checker.isFreeInGrid(p); })
      , segment_([&checker](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
                 { return checker.segmentFreeInGrid(a, b); })
      , search_(point_, segment_)
      , planner_(point_, segment_, std::move(si))
    {
        // Expansion-bounded (deterministic); the wall budget is only a guard.
        search_.params().max_expansions = 200000;
        planner_.params().escape_distance = checker.escapeDistance();
        search_.params().time_budget = checker.searchWallBudget(2.0);
        planner_.params().search.time_budget = checker.searchWallBudget(planner_.params().search.time_budget);
        search_.params().step = 2 * checker.resolution();
    }

    std::optional<StageResult> TrajectoryStage::build(const VehicleState &start, const PlanResult &goal)
    {
        if (!checker_.isValid(goal.goal))
            return std::nullopt;
        TrajectoryRequest req;
        req.start_p = start.position;
        req.start_v = start.velocity;
        req.start_yaw = start.yaw;
        req.goal_p = goal.goal;
        req.goal_yaw = goal.yaw;
        req.limits = limits_;
        req.pass_through = passThrough_;
        req.next = goal.next;
        req.next_yaw = goal.next_yaw;
        Waypoints hint;
        if (!goal.path.empty())
        {
            hint.push_back(start.position);
            hint.insert(hint.end(), goal.path.begin(), goal.path.end());
            hint.push_back(goal.goal);
            if (!pathValid(hint, segment_))
                hint.clear();
        }
        const int fromHint = !hint.empty() ? 1 : goal.path.empty() ? 0 : -1;
        if (hint.empty())
        {
            // No valid hint: search from a cell centre (node tests are O(1)), escaping an invalid start.
            const auto s = checker_.searchStart(start.position);
            if (!s)
                return std::nullopt;
            auto found = search_.search(*s, goal.goal);
            if (!found)
                return std::nullopt;
            hint = std::move(*found);
            hint.insert(hint.begin(), start.position);
        }
        req.hint = std::move(hint);
        TrajectoryResult r = planner_.plan(req);
        if (r.status != PlanStatus::ok)
            return std::nullopt;
        StageResult out;
        out.waypoints = std::move(r.waypoints);
        out.trajectory = std::move(r.trajectory);
        out.fromHint = fromHint;
        out.tail = std::move(r.tail);
        out.next = goal.next;
        out.next_yaw = goal.next_yaw;
        out.yawLate = r.yaw_late;
        return out;
    }

    std::optional<Trajectory> TrajectoryStage::retime(const TrajectorySample &s, const StageResult &built,
                                                      double goalYaw)
    {
        if (built.waypoints.empty())
            return std::nullopt;
        TrajectoryRequest req;
        req.start_p = s.p;
        req.start_v = s.v;
        req.start_yaw = s.yaw;
        req.goal_p = built.waypoints.back();
        req.goal_yaw = goalYaw;
        req.limits = limits_;
        req.pass_through = passThrough_;
        req.next = built.next;
        req.next_yaw = built.next_yaw;
        Waypoints hint = built.waypoints;
        hint.front() = s.p;
        req.hint = hint;
        TrajectoryResult r = planner_.plan(req);
        if (r.status != PlanStatus::ok || !r.used_hint)
            return std::nullopt;
        return std::move(r.trajectory);
    }
}  // namespace ompl_scope
