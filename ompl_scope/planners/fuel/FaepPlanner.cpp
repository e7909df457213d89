#include "ompl_scope/planners/fuel/FaepPlanner.h"

#include "ompl_scope/trajectory/Trajectory.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    FaepPlanner::FaepPlanner(const ompl::base::SpaceInformationPtr &si) : FuelPlanner(si, "faep")
    {
        declareParam<double>("edge_weight", this, &FaepPlanner::setEdgeWeight, &FaepPlanner::getEdgeWeight,
                             "0.0:0.05:5.0");
        declareParam<bool>("two_stage_yaw", this, &FaepPlanner::setTwoStageYaw, &FaepPlanner::getTwoStageYaw);
        declareParam<bool>("start_spin", this, &FaepPlanner::setStartSpin, &FaepPlanner::getStartSpin);
    }

    void FaepPlanner::resetExploration()
    {
        FuelPlanner::resetExploration();
        spin_ = 0;
        smallArea_.clear();
        pending_ = false;
    }

    PlanResult FaepPlanner::plan(const PlanningContext &ctx)
    {
        const VehicleState &s = ctx.state;
        if (startSpin_ && spin_ < 3)
        {
            // FAEP's yawingBeforeFlight: a full turn on the spot before the first tour.
            if (spin_ > 0 && ctx.remaining_s >= getReplanBeforeEnd())
            {
                return PlanResult::keep();
            }
            ++spin_;
            PlanResult r = PlanResult::makeGoal(s.position, wrapYaw(s.yaw + 2.0 * M_PI / 3.0));
            r.path = {s.position};
            return r;
        }
        if (pending_)
        {
            // The second yaw leg follows the first without a replan, unless its cluster is gone.
            bool ok;
            {
                ScopedStage st(ctx.timer, "trigger");
                ok = ctx.frontier.find(second_.target) != nullptr && !ctx.blacklist.contains(second_.goal);
            }
            if (!ok)
                pending_ = false;
            else if (ctx.remaining_s < getReplanBeforeEnd())
            {
                pending_ = false;
                ScopedStage st(ctx.timer, "refine");
                PlanResult r = second_;
                FuelPathCost cost(ctx.checker, cost_);
                Waypoints path;
                r.path.clear();
                if (cost.length(s.position, r.goal, &path) < cost_.unreachable)
                    r.path = std::move(path);
                lastGoal_ = r.goal;
                return r;
            }
        }
        return FuelPlanner::plan(ctx);
    }

    bool FaepPlanner::inflatedOccupied(const PlanningContext &ctx, const Eigen::Vector3d &p) const
    {
        const GridGeometry &g = ctx.map.geometry();
        const double r = ctx.problem.vehicle.radius;
        const int k = (int)std::ceil(r / g.res);
        const Cell c = g.cellOf(p);
        for (int dz = -k; dz <= k; ++dz)
            for (int dy = -k; dy <= k; ++dy)
                for (int dx = -k; dx <= k; ++dx)
                {
                    const Cell n(c.x() + dx, c.y() + dy, c.z() + dz);
                    if (g.inside(n) && (g.center(n) - p).norm() <= r + 0.5 * g.res &&
                        ctx.map.state(n) == Voxel::Occupied)
                        return true;
                }
        return false;
    }

    double FaepPlanner::firstLegExtra(const PlanningContext &ctx, const FuelFrontierInfo::Entry &e, const Viewpoint &vp,
                                      double /*L*/)
    {
        const VehicleState &s = ctx.state;
        const Box3 &box = ctx.problem.task_box;
        const double minX = std::min(box.max.x() - e.mean.x(), e.mean.x() - box.min.x());
        const double minY = std::min(box.max.y() - e.mean.y(), e.mean.y() - box.min.y());
        double edge = std::min(minX, minY);
        const double dist = (s.position - vp.position).norm();
        // Clusters near a side (or a corner) of the box and near the vehicle come first.
        if ((minX < 4 || minY < 4) && dist < 3)
            edge -=
                (edge == minX ? 0.5 * (box.max.y() - box.min.y()) - minY : 0.5 * (box.max.x() - box.min.x()) - minX) *
                3.0;
        if (minX < 4 && minY < 4 && dist < 3)
            edge -= 20;
        if (dist > 3 && dist < 8 && edge > 5)
            edge *= 1.3;
        if (dist > 8)
            edge *= 1.5;
        if (vp.position.z() > 2.5 && vp.position.z() <= 4)
            edge += 10;
        if (vp.position.z() > 4)
            edge += 20;
        // FAEP measures this angle from the viewpoint back to the vehicle (as its code does).
        double angle = 0;
        if (s.velocity.norm() > 1e-3 && dist > 1e-6)
            angle =
                std::acos(std::clamp((s.position - vp.position).normalized().dot(s.velocity.normalized()), -1.0, 1.0));
        // Small enclosed area: march from the cluster mean away from the viewpoint.
        double preInfo = 5, prePara = 5;
        bool small = false;
        if (dist < 3 && e.mean.z() < 2)
        {
            const Eigen::Vector3d dir = (e.mean - vp.position).normalized();
            for (int i = 1; i < 30; ++i)
            {
                const Eigen::Vector3d p = e.mean + dir * 0.1 * i;
                if (!box.contains(p) || !ctx.map.geometry().inside(ctx.map.geometry().cellOf(p)) ||
                    inflatedOccupied(ctx, p))
                {
                    small = true;
                    if (i > 5)
                    {
                        preInfo = 0.1 * i;
                        if (i < 15)
                            prePara = 15;
                    }
                    break;
                }
                if (i > 5 && ctx.map.stateAt(p) == Voxel::Free)
                {
                    small = true;
                    if (i > 15)
                        preInfo = 3.5;
                    break;
                }
            }
        }
        smallArea_[e.id] = small;
        return edgeWeight_ * edge + 0.05 * angle - (5 - preInfo) * prePara;
    }

    void FaepPlanner::finishGoal(const PlanningContext &ctx, const Refined &refined, PlanResult &r)
    {
        pending_ = false;
        if (!twoStage_ || refined.views.size() < 2 || r.path.size() < 2)
            return;
        const VehicleState &s = ctx.state;
        const auto &E = fis_.entries();
        const Eigen::Vector3d first = refined.views[0].position;
        const Eigen::Vector3d realDir = (first - s.position).normalized();
        double maxDiff = 0, middle = 0;
        bool any = false;
        for (std::size_t i = 1; i < refined.views.size(); ++i)
        {
            const Viewpoint &v = refined.views[i];
            auto sa = smallArea_.find(E[refined.slots[i]].id);
            if ((v.position - s.position).norm() >= 3.0 || sa == smallArea_.end() || !sa->second ||
                !ctx.checker.segmentFreeInGrid(first, v.position))
                continue;
            const double ang = std::acos(std::clamp((v.position - s.position).normalized().dot(realDir), -1.0, 1.0));
            if (ang * 180.0 / M_PI >= 120.0)
                continue;
            const double d = std::abs(wrapYaw(v.yaw - s.yaw));
            if (!any || d > maxDiff)
            {
                maxDiff = d;
                middle = v.yaw;
                any = true;
            }
        }
        if (!any)
            return;
        const double d2 = std::abs(wrapYaw(r.yaw - middle));
        const double ratio = maxDiff / (maxDiff + d2 + 1e-12);
        const double timeLb = (maxDiff + d2) * 1.3 / cost_.yaw_rate;
        const double len = pathLength(r.path);
        const double speed = s.velocity.norm();
        // FAEP keeps the two-stage yaw only when it fits in the flight (time_lb < 2 len / |v|).
        if (ratio <= 1e-3 || ratio >= 1 - 1e-3 || (speed > 1e-3 && timeLb >= 2.0 * len / speed))
            return;
        // The first leg ends at the fraction of the path that FAEP gives the first turn.
        const double at = ratio * len;
        Waypoints head{r.path.front()};
        double acc = 0;
        for (std::size_t k = 1; k < r.path.size(); ++k)
        {
            const double seg = (r.path[k] - r.path[k - 1]).norm();
            if (acc + seg >= at)
            {
                head.push_back(r.path[k - 1] + (r.path[k] - r.path[k - 1]) * ((at - acc) / std::max(seg, 1e-9)));
                break;
            }
            acc += seg;
            head.push_back(r.path[k]);
        }
        if ((head.back() - s.position).norm() < 0.3 || !ctx.checker.isValid(head.back()))
            return;
        second_ = r;
        pending_ = true;
        r.goal = head.back();
        r.yaw = middle;
        r.path = std::move(head);
        r.next = second_.goal;  // the first stage is passed at speed towards the second
        r.next_yaw = second_.yaw;
    }
}  // namespace ompl_scope
