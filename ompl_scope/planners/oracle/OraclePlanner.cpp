/* ompl_scope: the known-map oracle's flight along its tour, with every planner's guards. */
#include "ompl_scope/planners/oracle/OraclePlanner.h"

#include "ompl_scope/util/Angle.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace ompl_scope
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;
        double yawDiff(double a, double b)
        {
            return std::abs(std::remainder(a - b, 2.0 * kPi));
        }
    }  // namespace

    OraclePlanner::OraclePlanner(const ompl::base::SpaceInformationPtr &si) : ExplorationPlanner(si, "oracle")
    {
        declareParam<double>("viewpoint_spacing", this, &OraclePlanner::setViewpointSpacing,
                             &OraclePlanner::getViewpointSpacing, "0.4:0.1:4.0");
        declareParam<int>("yaw_count", this, &OraclePlanner::setYawCount, &OraclePlanner::getYawCount, "1:1:16");
        declareParam<double>("cover_fraction", this, &OraclePlanner::setCoverFraction, &OraclePlanner::getCoverFraction,
                             "0.5:0.01:1.0");
        declareParam<int>("min_gain", this, &OraclePlanner::setMinGain, &OraclePlanner::getMinGain, "0:1:1000");
        declareParam<double>("margin", this, &OraclePlanner::setMargin, &OraclePlanner::getMargin, "0.0:0.05:1.0");
    }

    void OraclePlanner::resetExploration()
    {
        built_ = false;
        nodes_.clear();
        adj_.clear();
        safe_.clear();
        tour_.clear();
        retry_.clear();
        retrying_ = false;
        pred_.clear();
        predFor_ = (std::size_t)-1;
        abandoned_ = 0;
        planned_ = 0;
        next_ = 0;
        stall_ = 0;
        stallTarget_ = (std::size_t)-1;
        turns_ = 0;
        turnAt_ = Eigen::Vector3d::Constant(1e300);
    }

    bool OraclePlanner::truthFree(const TruthGrid &truth, const Eigen::Vector3d &p) const
    {
        const GridGeometry &g = truth.geometry();
        const Cell c = g.cellOf(p);
        return g.inside(c) && safe_[g.index(c)];
    }

    bool OraclePlanner::truthSegment(const TruthGrid &truth, const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
    {
        const double len = (b - a).norm();
        const int n = std::max(1, (int)std::ceil(len / (0.5 * truth.geometry().res)));
        for (int i = 1; i < n; ++i)
            if (!truthFree(truth, a + (b - a) * ((double)i / n)))
                return false;
        return truthFree(truth, b);
    }

    int OraclePlanner::nearestNode(const PlanningContext &ctx, const Eigen::Vector3d &p) const
    {
        // The nearest node joined to p by a truth-free segment; the vehicle may fly closer to a
        // wall than the lattice's clearance allows, so failing that, the nearest one the known map
        // lets it reach, failing that the nearest one.
        std::vector<std::pair<double, int>> near;
        for (std::size_t i = 0; i < nodes_.size(); ++i)
        {
            const double d = (nodes_[i] - p).squaredNorm();
            if (d < 4.0 * spacing_ * spacing_)
                near.emplace_back(d, (int)i);
        }
        std::sort(near.begin(), near.end());
        for (const auto &n : near)
            if (truthSegment(*ctx.truth, p, nodes_[n.second]))
                return n.second;
        for (const auto &n : near)
            if (ctx.checker.segmentValid(p, nodes_[n.second]))
                return n.second;
        return near.empty() ? -1 : near.front().second;
    }

    bool OraclePlanner::done(const PlanningContext &ctx, const Viewpoint &v) const
    {
        if ((ctx.state.position - v.p).norm() < 0.3 && yawDiff(ctx.state.yaw, v.yaw) < 0.5)
            return true;
        // Its blocks are (mostly) known already: nothing left to see from there.
        const CellBox &tc = ctx.map.taskCells();
        const int e = blockEdge(ctx);
        const Eigen::Vector3i bdim = (tc.max - tc.min) / e + Eigen::Vector3i::Ones();
        std::size_t known = 0;
        for (auto b : v.blocks)
        {
            const Cell c0 = tc.min + e * Eigen::Vector3i((int)(b % bdim.x()), (int)((b / bdim.x()) % bdim.y()),
                                                         (int)(b / ((std::size_t)bdim.x() * bdim.y())));
            int k = 0, in = 0;
            for (int dz = 0; dz < e; ++dz)
                for (int dy = 0; dy < e; ++dy)
                    for (int dx = 0; dx < e; ++dx)
                    {
                        const Cell c = c0 + Cell(dx, dy, dz);
                        if ((c.array() > tc.max.array()).any())
                            continue;
                        ++in;
                        k += ctx.map.state(c) != Voxel::Unknown;
                    }
            known += 2 * k >= in;
        }
        return (double)known >= 0.95 * (double)v.blocks.size();
    }

    std::vector<Eigen::Vector3d> OraclePlanner::knownPrefix(const PlanningContext &ctx,
                                                            const std::vector<Eigen::Vector3d> &path, bool &whole) const
    {
        // Longest prefix valid in the known map: the trajectory stage accepts nothing else. The
        // vehicle may sit a little inside the map's clearance (a wall seen late); the stage lets a
        // path escape from there within its escape distance (0.3 m), so the check starts beyond.
        std::vector<Eigen::Vector3d> prefix = {path.front()};
        Eigen::Vector3d from = path.front();
        if (path.size() > 1 && !ctx.checker.isValid(from))
        {
            const Eigen::Vector3d d = path[1] - from;
            const double len = d.norm();
            for (double u = 0.05; len > 1e-9 && u <= std::min(0.3, len) + 1e-9; u += 0.05)
                if (ctx.checker.isValid(from + d * (u / len)))
                {
                    from += d * (u / len);
                    break;
                }
        }
        whole = true;
        for (std::size_t i = 1; i < path.size() && whole; ++i)
        {
            if (ctx.checker.segmentValid(from, path[i]))
            {
                prefix.push_back(path[i]);
                from = path[i];
                continue;
            }
            whole = false;
            const Eigen::Vector3d a = from, d = path[i] - a;
            const int steps = std::max(1, (int)std::ceil(d.norm() / 0.1));
            Eigen::Vector3d last = a;
            for (int k = 1; k <= steps; ++k)
            {
                const Eigen::Vector3d q = a + d * ((double)k / steps);
                if (!ctx.checker.segmentValid(a, q))
                    break;
                last = q;
            }
            if ((last - prefix.back()).norm() > 1e-6)
                prefix.push_back(last);
        }
        return prefix;
    }

    int OraclePlanner::detourNode(const PlanningContext &ctx, const std::vector<Eigen::Vector3d> &path, int n0) const
    {
        // path[0] is the vehicle, path[1..] the lattice nodes from n0 towards the target.
        constexpr double kHorizon = 4.0;  // path length searched ahead (m)
        const Eigen::Vector3d pos = path.front();
        std::vector<int> ahead;
        double along = 0.0;
        for (int k = n0; k >= 0 && along <= kHorizon; k = pred_[k])
        {
            along += (nodes_[k] - (ahead.empty() ? pos : nodes_[ahead.back()])).norm();
            ahead.push_back(k);
        }
        for (std::size_t i = ahead.size(); i-- > 0;)
        {
            const Eigen::Vector3d &q = nodes_[ahead[i]];
            if ((q - pos).norm() >= 0.5 && ctx.checker.isValid(q) && !ctx.blacklist.contains(q))
                return ahead[i];
        }
        return -1;
    }

    int OraclePlanner::lookoutNode(const PlanningContext &ctx, const Eigen::Vector3d &b) const
    {
        // The nearest known-valid node within 4 m of the vehicle from which b lies at least 1 m
        // away horizontally and 10 degrees inside the vertical field of view.
        const Eigen::Vector3d pos = ctx.state.position;
        const double slope = std::tan((0.5 * ctx.problem.sensor.vfov_deg - 10.0) * M_PI / 180.0);
        int best = -1;
        double bd = 16.0;
        for (std::size_t i = 0; i < nodes_.size(); ++i)
        {
            const Eigen::Vector3d &q = nodes_[i];
            const double d = (q - pos).squaredNorm(), hz = (b - q).head<2>().norm();
            if (d >= bd || d < 0.25 || hz < 1.0 || std::abs(b.z() - q.z()) > slope * hz)
                continue;
            if (ctx.checker.isValid(q) && !ctx.blacklist.contains(q))
            {
                bd = d;
                best = (int)i;
            }
        }
        return best;
    }

    std::optional<PlanResult> OraclePlanner::unstick(const PlanningContext &ctx)
    {
        // The trajectory stage searches from a cell centre joined to the vehicle by a free segment
        // (or, from an invalid position, within its escape distance). A hovering vehicle whose
        // sphere just touches an occupied cell (lattice nodes lie on cell corners, a wall face can
        // lie exactly one radius away) has none: every goal would fail from here, whatever its
        // target. A 2 cm step away from the wall frees it; failing that, turning in place lets the
        // camera see the cells around again before any viewpoint is given up.
        constexpr int kTurns = 4;  // escape steps or turns in place at one spot
        const Eigen::Vector3d pos = ctx.state.position;
        if (ctx.remaining_s > 0.0 || ctx.checker.searchStart(pos))
            return std::nullopt;
        if ((pos - turnAt_).norm() > 0.1)
        {
            turnAt_ = pos;
            turns_ = 0;
        }
        if (turns_ >= kTurns)
            return std::nullopt;
        ++turns_;
        const Eigen::Vector3d q = escapeStep(ctx, pos);
        PlanResult r =
            PlanResult::makeGoal(q, q == pos ? wrapYaw(ctx.state.yaw + 0.5 * kPi) : ctx.state.yaw, (int)next_);
        r.path = {q};
        return r;
    }

    Eigen::Vector3d OraclePlanner::escapeStep(const PlanningContext &ctx, const Eigen::Vector3d &pos) const
    {
        // The segment test inflates the radius by s^2 / (8 r) for a step s and samples 1 mm inside
        // its ends: a 2 cm step straight away from the touched cell passes it.
        constexpr double kStep = 0.02;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                {
                    if (dx == 0 && dy == 0 && dz == 0)
                        continue;
                    const Eigen::Vector3d q = pos + kStep * Eigen::Vector3d(dx, dy, dz).normalized();
                    if (ctx.checker.segmentValid(pos, q) && ctx.checker.searchStart(q))
                        return q;
                }
        return pos;
    }

    void OraclePlanner::leave(bool retry)
    {
        if (retry && !retrying_)
            retry_.push_back(tour_[next_]);
        else
            ++abandoned_;
        ++next_;
    }

    PlanResult OraclePlanner::plan(const PlanningContext &ctx)
    {
        if (ctx.truth == nullptr)
            throw ompl::Exception(getName(), "needs PlanningContext::truth");
        if (!built_)
        {
            ScopedStage st(ctx.timer, "oracle_tour");
            build(ctx);
            built_ = true;
            planned_ = tour_.size();
        }
        ScopedStage st(ctx.timer, "oracle_flight");
        const Eigen::Vector3d pos = ctx.state.position;
        // Iterations hovering at one spot for one target before it is left: fewer than the
        // simulator's livelock guard counts, so that the oracle moves on before it has to.
        constexpr int kStall = 4;
        if (auto r = unstick(ctx))
            return *r;
        for (;;)
        {
            if (next_ >= tour_.size())
            {
                if (retrying_ || retry_.empty())
                    return PlanResult{};  // NoTarget: the tour is flown
                tour_ = std::move(retry_);
                retry_.clear();
                next_ = 0;
                retrying_ = true;
                predFor_ = (std::size_t)-1;
                continue;
            }
            const Viewpoint &v = tour_[next_];
            if (done(ctx, v))
            {
                ++next_;
                continue;
            }
            if (ctx.blacklist.contains(v.p))
            {
                leave(false);  // the simulator's guards gave up on it
                continue;
            }
            // A target the vehicle hovers at without finishing it (a yaw or pose the trajectory
            // stage cannot reach, a way the known map does not open) is left after a few tries.
            if ((pos - stallAt_).norm() > 0.1 || stallTarget_ != next_)
            {
                stallAt_ = pos;
                stallTarget_ = next_;
                stall_ = 0;
            }
            if (++stall_ > kStall)
            {
                leave(true);
                continue;
            }
            if (predFor_ != next_)
            {
                std::vector<double> dist;
                shortestPaths(v.node, dist, &pred_);
                predFor_ = next_;
            }
            const int n0 = nearestNode(ctx, pos);
            if (n0 < 0 || pred_[n0] == -2)
            {
                if (ctx.remaining_s > 0.0)
                    return PlanResult::keep();
                leave(true);  // unreachable from here
                continue;
            }
            std::vector<Eigen::Vector3d> path = {pos};
            for (int k = n0; k >= 0; k = pred_[k])
                path.push_back(nodes_[k]);
            bool whole = false;
            std::vector<Eigen::Vector3d> prefix = knownPrefix(ctx, path, whole);
            if (whole)
            {
                PlanResult r = PlanResult::makeGoal(v.p, v.yaw, (int)next_);
                r.path = std::move(prefix);
                return r;
            }
            // Face along the path so that the camera clears the way ahead.
            const Eigen::Vector3d dir = path[std::min(prefix.size(), path.size() - 1)] - prefix.back();
            const double yaw = dir.head<2>().norm() > 1e-6 ? wrapYaw(std::atan2(dir.y(), dir.x())) : v.yaw;
            // The prefix's end failed in the trajectory stage before (noise can make a known-free
            // way one the stage cannot fly): as good as no way on.
            const bool failed = ctx.blacklist.contains(prefix.back());
            if ((prefix.back() - pos).norm() < 0.3 || failed)
            {
                if (ctx.remaining_s > 0.0)
                    return PlanResult::keep();
                // No straight way on along the truth path (the vehicle sits in the clearance of a
                // wall seen late, or the path turns through space the map does not know yet): let
                // the trajectory stage search the known map to the farthest node ahead it accepts.
                const int k = detourNode(ctx, path, n0);
                if (k >= 0)
                    return PlanResult::makeGoal(nodes_[k], yaw, (int)next_);
                // Nothing ahead is known (the path climbs, through a stairwell or a void, into space
                // above the camera's field of view): back off to where the camera sees it.
                const Eigen::Vector3d &b = path[std::min(prefix.size(), path.size() - 1)];
                const int l = lookoutNode(ctx, b);
                if (l >= 0)
                {
                    const Eigen::Vector3d d = b - nodes_[l];
                    return PlanResult::makeGoal(nodes_[l], wrapYaw(std::atan2(d.y(), d.x())), (int)next_);
                }
                if (failed)
                {
                    leave(true);
                    continue;
                }
            }
            PlanResult r = PlanResult::makeGoal(prefix.back(), yaw, (int)next_);
            r.path = std::move(prefix);
            return r;
        }
    }
}  // namespace ompl_scope
