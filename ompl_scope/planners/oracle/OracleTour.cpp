/* ompl_scope: the oracle's tour on the true map (clearance, lattice, views, set cover, order). */
#include "ompl_scope/planners/oracle/OraclePlanner.h"

#include "ompl_scope/sensing/DepthCamera.h"
#include "ompl_scope/tsp/Solver.h"
#include "ompl_scope/util/Angle.h"
#include "ompl_scope/world/Raycast.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace ompl_scope
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;
        // Block indices the candidate views may keep between casting and the cover (4 bytes each):
        // the cover then casts only the views beyond this budget again.
        constexpr std::size_t kCacheEntries = std::size_t(4) << 20;

        /** The task box's blocks (edge^3 cells) a camera frame's rays cross, each once: stamp holds
            the last call's mark per block, so no call allocates beyond its result. */
        class BlockCaster
        {
        public:
            BlockCaster(const PlanningContext &ctx, int edge)
              : g_(ctx.truth->geometry()), tc_(ctx.map.taskCells()), e_(edge)
            {
                bdim_ = (tc_.max - tc_.min) / e_ + Eigen::Vector3i::Ones();
                stamp_.assign((std::size_t)bdim_.prod(), 0);
            }
            std::size_t blockCount() const { return stamp_.size(); }
            void blocks(const DepthFrame &f, std::vector<std::uint32_t> &out)
            {
                out.clear();
                ++mark_;
                for (std::size_t r = 0; r < f.ends.size(); ++r)
                    traverseCells(
                        g_, f.origin, f.ends[r].cast<double>(),
                        [&](const Cell &cell)
                        {
                            if ((cell.array() < tc_.min.array()).any() || (cell.array() > tc_.max.array()).any())
                                return true;
                            const Eigen::Vector3i b = (cell - tc_.min) / e_;
                            const auto i = (std::uint32_t)((b.z() * bdim_.y() + b.y()) * bdim_.x() + b.x());
                            if (stamp_[i] != mark_)
                            {
                                stamp_[i] = mark_;
                                out.push_back(i);
                            }
                            return true;
                        });
            }

        private:
            const GridGeometry &g_;
            const CellBox &tc_;
            int e_;
            Eigen::Vector3i bdim_;
            std::vector<std::uint32_t> stamp_;
            std::uint32_t mark_{0};
        };

        /** The coarse, noise-free probe camera the tour is planned with. */
        DepthCamera probeCamera(const SensorConfig &sensor)
        {
            SensorConfig probe = sensor;
            probe.width = std::min(probe.width, 48);
            probe.height = std::min(probe.height, 36);
            probe.noise_sigma = probe.noise_sigma_per_m = probe.dropout = probe.pose_jitter = 0.0;
            return DepthCamera(probe, 1);
        }

        double yawDiff(double a, double b)
        {
            return std::abs(std::remainder(a - b, 2.0 * kPi));
        }
    }  // namespace

    int OraclePlanner::blockEdge(const PlanningContext &ctx) const
    {
        // Blocks of 2^3 voxels; 4^3 in task boxes of more than 4e6 voxels, so that the cover's
        // bookkeeping stays a few megabytes as scenes grow.
        const CellBox &tc = ctx.map.taskCells();
        const Eigen::Vector3i n = tc.max - tc.min + Eigen::Vector3i::Ones();
        return (double)n.x() * n.y() * n.z() > 4e6 ? 4 : 2;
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
        safe_.assign(truth.data().size(), true);
        for (std::size_t i = 0; i < safe_.size(); ++i)
        {
            const Cell c = g.cellOfIndex(i);
            if ((c.array() < k).any() || (c.array() >= (g.dims.array() - k)).any())
                safe_[i] = false;
            if (!truth.data()[i])
                continue;
            for (const Cell &o : offs)
            {
                const Cell n = c + o;
                if (g.inside(n))
                    safe_[g.index(n)] = false;
            }
        }
    }

    OraclePlanner::Lattice OraclePlanner::buildLattice(const PlanningContext &ctx)
    {
        // Anchored at the start, over the task box: nodes whose sphere is truth-free, joined to
        // their 26 neighbours by truth-free segments.
        const TruthGrid &truth = *ctx.truth;
        const Box3 &tb = ctx.problem.task_box;
        const Eigen::Vector3d s = ctx.problem.start;
        const double h = 0.5 * spacing_;
        Lattice lat;
        Eigen::Vector3i hi;
        for (int a = 0; a < 3; ++a)
        {
            lat.lo[a] = (int)std::ceil((tb.min[a] - s[a]) / h);
            hi[a] = (int)std::floor((tb.max[a] - s[a]) / h);
        }
        lat.dim = hi - lat.lo + Eigen::Vector3i::Ones();
        auto lin = [&](const Eigen::Vector3i &i)
        {
            return ((std::size_t)(i.z() - lat.lo.z()) * lat.dim.y() + (i.y() - lat.lo.y())) * lat.dim.x() +
                   (i.x() - lat.lo.x());
        };
        lat.id.assign((std::size_t)lat.dim.prod(), -1);
        for (int z = lat.lo.z(); z <= hi.z(); ++z)
            for (int y = lat.lo.y(); y <= hi.y(); ++y)
                for (int x = lat.lo.x(); x <= hi.x(); ++x)
                {
                    const Eigen::Vector3d p = s + h * Eigen::Vector3d(x, y, z);
                    if (!truthFree(truth, p))
                        continue;
                    lat.id[lin({x, y, z})] = (int)nodes_.size();
                    nodes_.push_back(p);
                    lat.ijk.emplace_back(x, y, z);
                }
        adj_.assign(nodes_.size(), {});
        for (std::size_t n = 0; n < nodes_.size(); ++n)
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                    {
                        const Eigen::Vector3i m = lat.ijk[n] + Eigen::Vector3i(dx, dy, dz);
                        if ((dx == 0 && dy == 0 && dz == 0) || (m.array() < lat.lo.array()).any() ||
                            (m.array() > hi.array()).any())
                            continue;
                        const int j = lat.id[lin(m)];
                        if (j > (int)n && truthSegment(truth, nodes_[n], nodes_[j]))
                        {
                            const auto d = (float)(nodes_[j] - nodes_[n]).norm();
                            adj_[n].emplace_back(j, d);
                            adj_[j].emplace_back((int)n, d);
                        }
                    }
        for (auto &a : adj_)
            a.shrink_to_fit();
        return lat;
    }

    void OraclePlanner::shortestPaths(int src, std::vector<double> &dist, std::vector<int> *pred) const
    {
        // Dijkstra over the lattice; pred (when asked) is the tree towards src (-1 at src, -2 where
        // src cannot be reached).
        dist.assign(nodes_.size(), 1e18);
        if (pred)
            pred->assign(nodes_.size(), -2);
        using QE = std::pair<double, int>;
        std::priority_queue<QE, std::vector<QE>, std::greater<QE>> q;
        dist[src] = 0;
        if (pred)
            (*pred)[src] = -1;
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
                    if (pred)
                        (*pred)[e.first] = u;
                    q.emplace(dist[e.first], e.first);
                }
        }
    }

    std::vector<OraclePlanner::Candidate> OraclePlanner::candidateViews(const PlanningContext &ctx, const Lattice &lat,
                                                                        const std::vector<double> &distStart,
                                                                        std::size_t &observable) const
    {
        // Reachable nodes of the coarse (spacing) sub-lattice, yaw_count yaws each. A view keeps
        // its blocks while the cache's budget lasts (the cover casts the others again when it
        // needs them); observable = the union of every view's blocks.
        DepthCamera cam = probeCamera(ctx.problem.sensor);
        BlockCaster caster(ctx, blockEdge(ctx));
        std::vector<char> seen(caster.blockCount(), 0);
        observable = 0;
        std::size_t budget = kCacheEntries;
        std::vector<std::uint32_t> blocks;
        std::vector<Candidate> cands;
        for (std::size_t n = 0; n < nodes_.size(); ++n)
        {
            if (distStart[n] > 1e17 || lat.ijk[n].x() % 2 || lat.ijk[n].y() % 2 || lat.ijk[n].z() % 2)
                continue;
            for (int k = 0; k < yaws_; ++k)
            {
                const double yaw = wrapYaw(ctx.problem.start_yaw + 2.0 * kPi * k / yaws_);
                caster.blocks(cam.capture(*ctx.truth, nodes_[n], yaw), blocks);
                if (blocks.empty())
                    continue;
                for (auto b : blocks)
                    if (!seen[b])
                        seen[b] = 1, ++observable;
                const bool keep = blocks.size() <= budget;
                cands.push_back(Candidate{(int)n, yaw, blocks.size(), keep, {}});
                if (keep)
                {
                    budget -= blocks.size();
                    cands.back().blocks = blocks;
                }
            }
        }
        return cands;
    }

    std::vector<OraclePlanner::Viewpoint> OraclePlanner::coverBlocks(const PlanningContext &ctx,
                                                                     std::vector<Candidate> &cands,
                                                                     std::size_t observable) const
    {
        // Greedy set cover, lazy: a stale gain is an upper bound of the true one, so a view whose
        // fresh gain still tops the queue is the greedy choice. A cached view's list shrinks to
        // its fresh blocks; the others are cast again.
        DepthCamera cam = probeCamera(ctx.problem.sensor);
        BlockCaster caster(ctx, blockEdge(ctx));
        std::vector<char> covered(caster.blockCount(), 0);
        std::size_t got = 0;
        std::priority_queue<std::pair<std::size_t, int>> q;  // (gain, -index): ties -> lowest index
        for (std::size_t i = 0; i < cands.size(); ++i)
            q.emplace(cands[i].gain, -(int)i);
        std::vector<Viewpoint> chosen;
        std::vector<std::uint32_t> blocks;
        while (!q.empty() && (double)got < coverFraction_ * (double)observable)
        {
            const auto [stale, negI] = q.top();
            q.pop();
            Candidate &c = cands[-negI];
            if (!c.cached)
                caster.blocks(cam.capture(*ctx.truth, nodes_[c.node], c.yaw), blocks);
            const std::vector<std::uint32_t> &seen = c.cached ? c.blocks : blocks;
            std::vector<std::uint32_t> fresh;
            for (auto b : seen)
                if (!covered[b])
                    fresh.push_back(b);
            if (!q.empty() && fresh.size() < q.top().first)
            {
                q.emplace(fresh.size(), negI);
                if (c.cached)
                    c.blocks = std::move(fresh);
                continue;
            }
            if ((int)fresh.size() < std::max(1, minGain_))
                break;
            for (auto b : fresh)
                covered[b] = 1;
            got += fresh.size();
            std::sort(fresh.begin(), fresh.end());
            chosen.push_back(Viewpoint{nodes_[c.node], c.yaw, c.node, std::move(fresh)});
            c.blocks = {};
        }
        return chosen;
    }

    void OraclePlanner::orderTour(const PlanningContext &ctx, std::vector<Viewpoint> vps,
                                  const std::vector<double> &distStart)
    {
        // Open TSP path from the start through the chosen views; one Dijkstra per view fills its
        // row, so memory stays one distance field.
        const int n = (int)vps.size() + 1;
        const VehicleLimits &lim = ctx.problem.vehicle;
        tsp::CostMatrix costs(n, 0.0);
        std::vector<double> dist;
        for (int i = 0; i < n; ++i)
        {
            if (i > 0)
                shortestPaths(vps[i - 1].node, dist, nullptr);
            const std::vector<double> &row = i == 0 ? distStart : dist;
            const double yi = i == 0 ? ctx.problem.start_yaw : vps[i - 1].yaw;
            for (int j = 1; j < n; ++j)
                if (j != i)
                    costs(i, j) =
                        std::max(row[vps[j - 1].node] / lim.v_max, yawDiff(yi, vps[j - 1].yaw) / lim.yaw_rate_max);
        }
        tsp::SolverOptions opt;
        opt.timeLimit = 0.0;  // bounded by counts: deterministic
        const tsp::Tour tour = tsp::solveOpenPath(costs, 0, opt);
        for (int k : tour.order)
            if (k != 0)
                tour_.push_back(std::move(vps[k - 1]));
    }

    void OraclePlanner::build(const PlanningContext &ctx)
    {
        radius_ = ctx.problem.vehicle.radius + margin_;
        buildSafe(*ctx.truth);                  // (1) clearance on the truth
        const Lattice lat = buildLattice(ctx);  // (2) path lattice
        const Eigen::Vector3i zero = -lat.lo;
        const std::size_t at0 = ((std::size_t)zero.z() * lat.dim.y() + zero.y()) * lat.dim.x() + zero.x();
        const bool startOnLattice = (zero.array() >= 0).all() && (zero.array() < lat.dim.array()).all();
        const int startNode = startOnLattice && lat.id[at0] >= 0 ? lat.id[at0] : nearestNode(ctx, ctx.problem.start);
        if (startNode < 0)
            return;
        std::vector<double> distStart;
        shortestPaths(startNode, distStart, nullptr);
        std::size_t observable = 0;
        std::vector<Candidate> cands = candidateViews(ctx, lat, distStart, observable);  // (3) views
        std::vector<Viewpoint> vps = coverBlocks(ctx, cands, observable);                // (4) set cover
        if (!vps.empty())
            orderTour(ctx, std::move(vps), distStart);  // (5) order
    }
}  // namespace ompl_scope
