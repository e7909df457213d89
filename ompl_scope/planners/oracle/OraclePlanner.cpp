#include "ompl_scope/planners/oracle/OraclePlanner.h"

#include "ompl_scope/sensing/DepthCamera.h"
#include "ompl_scope/tsp/Solver.h"
#include "ompl_scope/world/Raycast.h"

#include <algorithm>
#include <cmath>
#include <queue>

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
        next_ = 0;
        stall_ = 0;
        stallTarget_ = (std::size_t)-1;
    }

    bool OraclePlanner::truthFree(const TruthGrid &truth, const Eigen::Vector3d &p) const
    {
        const GridGeometry &g = truth.geometry();
        const Cell c = g.cellOf(p);
        return g.inside(c) && safe_[g.index(c)] != 0;
    }

    void OraclePlanner::buildSafe(const TruthGrid &truth)
    {
        // safe = no occupied cell (and no map edge) within radius_ of the cell centre; the margin
        // over the vehicle radius covers the distance from a point to its cell centre.
        const GridGeometry &g = truth.geometry();
        const int k = (int)std::ceil(radius_ / g.res);
        std::vector<Cell> offs;
        for (int dz = -k; dz <= k; ++dz)
            for (int dy = -k; dy <= k; ++dy)
                for (int dx = -k; dx <= k; ++dx)
                    if (g.res * std::sqrt((double)(dx * dx + dy * dy + dz * dz)) <= radius_)
                        offs.emplace_back(dx, dy, dz);
        safe_.assign(truth.data().size(), 1);
        for (std::size_t i = 0; i < safe_.size(); ++i)
        {
            const Cell c = g.cellOfIndex(i);
            if ((c.array() < k).any() || (c.array() >= (g.dims.array() - k)).any())
                safe_[i] = 0;
            if (!truth.data()[i])
                continue;
            for (const Cell &o : offs)
            {
                const Cell n = c + o;
                if (g.inside(n))
                    safe_[g.index(n)] = 0;
            }
        }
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

    void OraclePlanner::build(const PlanningContext &ctx)
    {
        const TruthGrid &truth = *ctx.truth;
        const Problem &pb = ctx.problem;
        radius_ = pb.vehicle.radius + margin_;
        buildSafe(truth);
        const double h = 0.5 * spacing_;
        const Box3 &tb = pb.task_box;
        const Eigen::Vector3d s = pb.start;
        // Lattice anchored at the start, over the task box: nodes whose sphere is truth-free.
        Eigen::Vector3i lo, hi;
        for (int a = 0; a < 3; ++a)
        {
            lo[a] = (int)std::ceil((tb.min[a] - s[a]) / h);
            hi[a] = (int)std::floor((tb.max[a] - s[a]) / h);
        }
        const Eigen::Vector3i dim = hi - lo + Eigen::Vector3i::Ones();
        auto lin = [&](const Eigen::Vector3i &i)
        { return ((i.z() - lo.z()) * dim.y() + (i.y() - lo.y())) * dim.x() + (i.x() - lo.x()); };
        std::vector<int> id((std::size_t)dim.prod(), -1);
        std::vector<Eigen::Vector3i> ijk;
        for (int z = lo.z(); z <= hi.z(); ++z)
            for (int y = lo.y(); y <= hi.y(); ++y)
                for (int x = lo.x(); x <= hi.x(); ++x)
                {
                    const Eigen::Vector3d p = s + h * Eigen::Vector3d(x, y, z);
                    if (!truthFree(truth, p))
                        continue;
                    id[lin({x, y, z})] = (int)nodes_.size();
                    nodes_.push_back(p);
                    ijk.emplace_back(x, y, z);
                }
        adj_.assign(nodes_.size(), {});
        for (std::size_t n = 0; n < nodes_.size(); ++n)
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                    {
                        const Eigen::Vector3i m = ijk[n] + Eigen::Vector3i(dx, dy, dz);
                        if ((dx == 0 && dy == 0 && dz == 0) || (m.array() < lo.array()).any() ||
                            (m.array() > hi.array()).any())
                            continue;
                        const int j = id[lin(m)];
                        if (j > (int)n && truthSegment(truth, nodes_[n], nodes_[j]))
                        {
                            const double d = (nodes_[j] - nodes_[n]).norm();
                            adj_[n].emplace_back(j, d);
                            adj_[j].emplace_back((int)n, d);
                        }
                    }
        const int startNode = id[lin({0, 0, 0})] >= 0 ? id[lin({0, 0, 0})] : nearestNode(ctx, s);
        if (startNode < 0)
            return;
        auto dijkstra = [&](int src, std::vector<double> &dist, std::vector<int> &pred)
        {
            dist.assign(nodes_.size(), 1e18);
            pred.assign(nodes_.size(), -2);
            using QE = std::pair<double, int>;
            std::priority_queue<QE, std::vector<QE>, std::greater<QE>> q;
            dist[src] = 0;
            pred[src] = -1;
            q.emplace(0.0, src);
            while (!q.empty())
            {
                const auto [d, u] = q.top();
                q.pop();
                if (d > dist[u])
                    continue;
                for (const auto &e : adj_[u])
                    if (d + e.second < dist[e.first])
                    {
                        dist[e.first] = d + e.second;
                        pred[e.first] = u;
                        q.emplace(dist[e.first], e.first);
                    }
            }
        };
        std::vector<double> distStart;
        std::vector<int> predStart;
        dijkstra(startNode, distStart, predStart);

        // Candidate views: reachable nodes on the coarse (spacing) sub-lattice, yaw_count yaws each.
        SensorConfig probe = pb.sensor;
        probe.width = std::min(probe.width, 48);
        probe.height = std::min(probe.height, 36);
        probe.noise_sigma = probe.noise_sigma_per_m = probe.dropout = probe.pose_jitter = 0.0;
        DepthCamera cam(probe, 1);
        const GridGeometry &g = truth.geometry();
        const CellBox &tc = ctx.map.taskCells();
        const Eigen::Vector3i bdim = (tc.max - tc.min) / 2 + Eigen::Vector3i::Ones();
        struct Cand
        {
            int node;
            double yaw;
            std::vector<std::uint32_t> blocks;
        };
        std::vector<Cand> cands;
        for (std::size_t n = 0; n < nodes_.size(); ++n)
        {
            if (distStart[n] > 1e17 || ijk[n].x() % 2 || ijk[n].y() % 2 || ijk[n].z() % 2)
                continue;
            for (int k = 0; k < yaws_; ++k)
            {
                Cand c{(int)n, std::remainder(pb.start_yaw + 2.0 * kPi * k / yaws_, 2.0 * kPi), {}};
                const DepthFrame f = cam.capture(truth, nodes_[n], c.yaw);
                for (std::size_t r = 0; r < f.ends.size(); ++r)
                    traverseCells(
                        g, f.origin, f.ends[r].cast<double>(),
                        [&](const Cell &cell)
                        {
                            if ((cell.array() >= tc.min.array()).all() && (cell.array() <= tc.max.array()).all())
                            {
                                const Eigen::Vector3i b = (cell - tc.min) / 2;
                                c.blocks.push_back((std::uint32_t)((b.z() * bdim.y() + b.y()) * bdim.x() + b.x()));
                            }
                            return true;
                        });
                std::sort(c.blocks.begin(), c.blocks.end());
                c.blocks.erase(std::unique(c.blocks.begin(), c.blocks.end()), c.blocks.end());
                if (!c.blocks.empty())
                    cands.push_back(std::move(c));
            }
        }
        // Greedy set cover (lazy: a stale gain is an upper bound of the true one).
        std::vector<char> covered((std::size_t)bdim.prod(), 0), seen((std::size_t)bdim.prod(), 0);
        std::size_t observable = 0, got = 0;
        for (const auto &c : cands)
            for (auto b : c.blocks)
                if (!seen[b])
                    seen[b] = 1, ++observable;
        std::priority_queue<std::pair<std::size_t, int>> q;  // (gain, -index): ties -> lowest index
        for (std::size_t i = 0; i < cands.size(); ++i)
            q.emplace(cands[i].blocks.size(), -(int)i);
        std::vector<int> chosen;
        std::vector<std::vector<std::uint32_t>> gains;
        while (!q.empty() && (double)got < coverFraction_ * (double)observable)
        {
            const auto [stale, negI] = q.top();
            q.pop();
            std::vector<std::uint32_t> fresh;
            for (auto b : cands[-negI].blocks)
                if (!covered[b])
                    fresh.push_back(b);
            if (!q.empty() && fresh.size() < q.top().first)
            {
                q.emplace(fresh.size(), negI);
                continue;
            }
            if ((int)fresh.size() < std::max(1, minGain_))
                break;
            for (auto b : fresh)
                covered[b] = 1;
            got += fresh.size();
            chosen.push_back(-negI);
            gains.push_back(std::move(fresh));
        }
        if (chosen.empty())
            return;
        // Open TSP path from the start through the chosen views.
        const int n = (int)chosen.size() + 1;
        std::vector<std::vector<double>> dist(chosen.size());
        std::vector<Viewpoint> vps;
        for (std::size_t i = 0; i < chosen.size(); ++i)
        {
            const Cand &c = cands[chosen[i]];
            Viewpoint v{nodes_[c.node], c.yaw, c.node, gains[i], {}};
            dijkstra(c.node, dist[i], v.pred);
            vps.push_back(std::move(v));
        }
        const VehicleLimits &lim = pb.vehicle;
        tsp::CostMatrix costs(n, 0.0);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
            {
                if (i == j || j == 0)
                    continue;
                const double d = i == 0 ? distStart[vps[j - 1].node] : dist[i - 1][vps[j - 1].node];
                const double yi = i == 0 ? pb.start_yaw : vps[i - 1].yaw;
                costs(i, j) = std::max(d / lim.v_max, yawDiff(yi, vps[j - 1].yaw) / lim.yaw_rate_max);
            }
        tsp::SolverOptions opt;
        opt.timeLimit = 0.0;  // bounded by counts: deterministic
        const tsp::Tour tour = tsp::solveOpenPath(costs, 0, opt);
        for (int k : tour.order)
            if (k != 0)
                tour_.push_back(std::move(vps[k - 1]));
    }

    int OraclePlanner::nearestNode(const PlanningContext &ctx, const Eigen::Vector3d &p) const
    {
        int best = -1;
        double bd = 1e18;
        for (std::size_t i = 0; i < nodes_.size(); ++i)
        {
            const double d = (nodes_[i] - p).squaredNorm();
            if (d < bd && d < 4.0 * spacing_ * spacing_ && truthSegment(*ctx.truth, p, nodes_[i]))
            {
                bd = d;
                best = (int)i;
            }
        }
        return best;
    }

    bool OraclePlanner::done(const PlanningContext &ctx, const Viewpoint &v) const
    {
        if ((ctx.state.position - v.p).norm() < 0.3 && yawDiff(ctx.state.yaw, v.yaw) < 0.5)
            return true;
        // Its blocks are (mostly) known already: nothing left to see from there.
        const CellBox &tc = ctx.map.taskCells();
        const Eigen::Vector3i bdim = (tc.max - tc.min) / 2 + Eigen::Vector3i::Ones();
        std::size_t known = 0;
        for (auto b : v.blocks)
        {
            const Cell c0 = tc.min + 2 * Eigen::Vector3i((int)(b % bdim.x()), (int)((b / bdim.x()) % bdim.y()),
                                                         (int)(b / ((std::size_t)bdim.x() * bdim.y())));
            int k = 0, in = 0;
            for (int dz = 0; dz < 2; ++dz)
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx)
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

    PlanResult OraclePlanner::plan(const PlanningContext &ctx)
    {
        if (ctx.truth == nullptr)
            throw ompl::Exception(getName(), "needs PlanningContext::truth");
        if (!built_)
        {
            ScopedStage st(ctx.timer, "oracle_tour");
            build(ctx);
            built_ = true;
        }
        ScopedStage st(ctx.timer, "oracle_flight");
        const Eigen::Vector3d pos = ctx.state.position;
        while (next_ < tour_.size())
        {
            const Viewpoint &v = tour_[next_];
            // A target the vehicle hovers at without finishing it (a yaw or pose the trajectory
            // stage cannot reach, blocks no view can clear) is left after a few iterations.
            if ((pos - stallAt_).norm() > 0.1 || stallTarget_ != next_)
            {
                stallAt_ = pos;
                stallTarget_ = next_;
                stall_ = 0;
            }
            if (done(ctx, v) || ++stall_ > 12)
            {
                ++next_;
                continue;
            }
            const int n0 = nearestNode(ctx, pos);
            if (n0 < 0 || v.pred[n0] == -2)
            {
                if (ctx.remaining_s > 0.0)
                    return PlanResult::keep();
                ++next_;  // unreachable from here: leave it
                continue;
            }
            std::vector<Eigen::Vector3d> path = {pos};
            for (int k = n0; k >= 0; k = v.pred[k])
                path.push_back(nodes_[k]);
            // Longest prefix valid in the known map: the trajectory stage accepts nothing else.
            std::vector<Eigen::Vector3d> prefix = {pos};
            bool whole = true;
            for (std::size_t i = 1; i < path.size() && whole; ++i)
            {
                if (ctx.checker.segmentValid(prefix.back(), path[i]))
                {
                    prefix.push_back(path[i]);
                    continue;
                }
                whole = false;
                const Eigen::Vector3d a = prefix.back(), d = path[i] - a;
                const int steps = std::max(1, (int)std::ceil(d.norm() / 0.1));
                Eigen::Vector3d last = a;
                for (int k = 1; k <= steps; ++k)
                {
                    const Eigen::Vector3d q = a + d * ((double)k / steps);
                    if (!ctx.checker.segmentValid(a, q))
                        break;
                    last = q;
                }
                if ((last - a).norm() > 1e-6)
                    prefix.push_back(last);
            }
            if (whole)
            {
                PlanResult r = PlanResult::makeGoal(v.p, v.yaw, (int)next_);
                r.path = prefix;
                return r;
            }
            // Face along the path so that the camera clears the way ahead.
            const Eigen::Vector3d dir = path[std::min(prefix.size(), path.size() - 1)] - prefix.back();
            const double yaw = dir.head<2>().norm() > 1e-6 ? std::atan2(dir.y(), dir.x()) : v.yaw;
            if ((prefix.back() - pos).norm() < 0.3 && ctx.remaining_s > 0.0)
                return PlanResult::keep();
            PlanResult r = PlanResult::makeGoal(prefix.back(), yaw, (int)next_);
            r.path = prefix;
            return r;
        }
        return PlanResult{};  // NoTarget: the tour is flown
    }
}  // namespace ompl_scope
