#include "ompl_scope/skeleton/SkeletonGraph.h"

#include "ompl_scope/world/Raycast.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

namespace ompl_scope
{
    namespace
    {
        int floorDiv(int a, int b)
        {
            return a >= 0 ? a / b : -((-a + b - 1) / b);
        }
        constexpr double kPi = 3.14159265358979323846;
    }  // namespace

    SkeletonGraph::SkeletonGraph(const DistanceSource &source, EdgeTest free, const SkeletonConfig &config)
      : source_(source), free_(std::move(free)), config_(config)
    {
        config_.downsample = std::max(1, config_.downsample);
        const Eigen::Vector3i d = source_.geometry().dims;
        const int n = config_.downsample;
        coarseDims_ = Eigen::Vector3i((d.x() + n - 1) / n, (d.y() + n - 1) / n, (d.z() + n - 1) / n);
        bucket_ = std::max({config_.d_conn, config_.d_thr, 0.5});
        spacing_ = std::max(config_.gvd ? 0.5 * config_.d_thr : config_.d_thr, source_.geometry().res);
        const Eigen::Vector3d ext = d.cast<double>() * source_.geometry().res / spacing_;
        spacingDims_ =
            Eigen::Vector3i((int)std::ceil(ext.x()) + 1, (int)std::ceil(ext.y()) + 1, (int)std::ceil(ext.z()) + 1);
        spacingHead_.assign((std::size_t)spacingDims_.prod(), -1);
        // Coarse layers whose block centre lies within [z_min, z_max]: an interval, as the centre
        // rises with the layer.
        for (int z = 0; z < coarseDims_.z(); ++z)
        {
            const double cz = coarseCenter(Cell(0, 0, z)).z();
            if (cz >= config_.z_min && cz <= config_.z_max)
            {
                layerLo_ = std::min(layerLo_, z);
                layerHi_ = std::max(layerHi_, z);
            }
        }
    }

    long SkeletonGraph::spacingBucket(const Eigen::Vector3d &p) const
    {
        const Eigen::Vector3d q = (p - source_.geometry().origin) / spacing_;
        const Eigen::Vector3i c((int)std::floor(q.x()), (int)std::floor(q.y()), (int)std::floor(q.z()));
        if ((c.array() < 0).any() || (c.array() >= spacingDims_.array()).any())
            return -1;
        return c.x() + (long)spacingDims_.x() * (c.y() + (long)spacingDims_.y() * c.z());
    }

    bool SkeletonGraph::nearNode(const Eigen::Vector3d &p, double r) const
    {
        // r <= spacing_: the 27 buckets around p hold every node within r.
        const Eigen::Vector3d q = (p - source_.geometry().origin) / spacing_;
        const Eigen::Vector3i c((int)std::floor(q.x()), (int)std::floor(q.y()), (int)std::floor(q.z()));
        const double r2 = r * r;
        for (int z = std::max(0, c.z() - 1); z <= std::min(spacingDims_.z() - 1, c.z() + 1); ++z)
            for (int y = std::max(0, c.y() - 1); y <= std::min(spacingDims_.y() - 1, c.y() + 1); ++y)
                for (int x = std::max(0, c.x() - 1); x <= std::min(spacingDims_.x() - 1, c.x() + 1); ++x)
                    for (int id =
                             spacingHead_[x + (std::size_t)spacingDims_.x() * (y + (std::size_t)spacingDims_.y() * z)];
                         id >= 0; id = spacingNext_[id])
                        if ((nodes_[id].position - p).squaredNorm() < r2)
                            return true;
        return false;
    }

    void SkeletonGraph::clear()
    {
        ++revision_;
        ++clears_;
        nodes_.clear();
        buckets_.clear();
        for (int i = 0; i < 3; ++i)
        {
            bucketLo_[i] = 0;
            bucketHi_[i] = -1;
        }
        freeIds_.clear();
        std::fill(spacingHead_.begin(), spacingHead_.end(), -1);
        spacingNext_.clear();
        removedIds_.clear();
        addedIds_.clear();
        touched_.clear();
        alive_ = 0;
    }

    Eigen::Matrix<long, 3, 1> SkeletonGraph::bucketOf(const Eigen::Vector3d &p) const
    {
        const Eigen::Vector3d q = (p - source_.geometry().origin) / bucket_;
        return Eigen::Matrix<long, 3, 1>((long)std::floor(q.x()), (long)std::floor(q.y()), (long)std::floor(q.z()));
    }

    long SkeletonGraph::bucketKey(const Eigen::Vector3d &p) const
    {
        const Eigen::Matrix<long, 3, 1> b = bucketOf(p);
        return bucketKeyOf(b.x(), b.y(), b.z());
    }

    std::vector<int> SkeletonGraph::idsInBuckets(const Eigen::Vector3d &lo, const Eigen::Vector3d &hi) const
    {
        // Every live node inside [lo, hi] (and others of the same buckets), ascending: the loops
        // over them visit the nodes a whole-graph loop would act on, in its order.
        const Eigen::Matrix<long, 3, 1> a = bucketOf(lo), b = bucketOf(hi);
        std::vector<int> ids;
        const long x0 = std::max(bucketLo_[0], a.x()), x1 = std::min(bucketHi_[0], b.x());
        const long y0 = std::max(bucketLo_[1], a.y()), y1 = std::min(bucketHi_[1], b.y());
        const long z0 = std::max(bucketLo_[2], a.z()), z1 = std::min(bucketHi_[2], b.z());
        for (long z = z0; z <= z1; ++z)
            for (long y = y0; y <= y1; ++y)
                for (long x = x0; x <= x1; ++x)
                {
                    auto it = buckets_.find(bucketKeyOf(x, y, z));
                    if (it != buckets_.end())
                        ids.insert(ids.end(), it->second.begin(), it->second.end());
                }
        std::sort(ids.begin(), ids.end());
        return ids;
    }

    Eigen::Vector3d SkeletonGraph::coarseCenter(const Cell &cc) const
    {
        const int n = config_.downsample;
        const Cell f = (cc * n + Cell::Constant(n / 2)).cwiseMin(source_.geometry().dims - Cell::Ones());
        return source_.geometry().center(f);
    }

    double SkeletonGraph::coarseValue(const Cell &cc) const
    {
        // The block's centre cell stands for the block: N^3 fewer field reads than a block maximum.
        const int n = config_.downsample;
        const Cell f = (cc * n + Cell::Constant(n / 2)).cwiseMin(source_.geometry().dims - Cell::Ones());
        return source_.distance(f);
    }

    bool SkeletonGraph::isCandidate(const Cell &cc, const std::vector<double> &vals, const CellBox &vb) const
    {
        // vals covers vb plus a border of zeros (cells outside vb read as 0): the neighbours of
        // any cell of vb are plain offsets, with no bounds test.
        const long sx = vb.max.x() - vb.min.x() + 3, sxy = sx * (vb.max.y() - vb.min.y() + 3);
        const Cell r = cc - vb.min + Cell::Ones();
        const double *c = vals.data() + r.x() + sx * r.y() + sxy * r.z();
        const double v = *c;
        if (v < config_.min_clearance)
            return false;
        if (cc.z() < layerLo_ || cc.z() > layerHi_)
            return false;
        // Paper: a local maximum over the 26 neighbours (non-strict, so plateaus of a saturated
        // field also yield nodes; d_thr thins them). The six face neighbours first: in a smooth
        // field they are the likeliest to be higher, and most cells are not maxima.
        bool max26 = !(c[-1] > v || c[1] > v || c[-sx] > v || c[sx] > v || c[-sxy] > v || c[sxy] > v);
        for (int dz = -1; dz <= 1 && max26; ++dz)
            for (int dy = -1; dy <= 1 && max26; ++dy)
            {
                if (dz == 0 && dy == 0)
                    continue;  // the row of c: its two neighbours are face neighbours
                const double *row = c + sxy * dz + sx * dy;
                if (row[-1] > v || row[1] > v || (dy != 0 && dz != 0 && row[0] > v))
                    max26 = false;
            }
        if (max26)
            return true;
        if (!config_.ridge_nodes && !config_.gvd)
            return false;
        // Ridge: strictly above both neighbours along an axis (horizontal ones only, unless GVD).
        static const int axes[13][3] = {{1, 0, 0},  {0, 1, 0},  {1, 1, 0},  {1, -1, 0}, {0, 0, 1},
                                        {1, 0, 1},  {1, 0, -1}, {0, 1, 1},  {0, 1, -1}, {1, 1, 1},
                                        {1, 1, -1}, {1, -1, 1}, {1, -1, -1}};
        const int nAxes = config_.gvd ? 13 : 4;
        for (int a = 0; a < nAxes; ++a)
        {
            const long o = axes[a][0] + sx * axes[a][1] + sxy * axes[a][2];
            if (v > c[o] && v > c[-o])
                return true;
        }
        return false;
    }

    int SkeletonGraph::addNode(const Cell &cc, const Eigen::Vector3d &p, double clearance)
    {
        SkeletonNode n;
        n.cell = cc;
        n.position = p;
        n.clearance = clearance;
        n.stamp = nextStamp_++;
        int id;
        // Reuse dead slots so that per-node arrays stay as small as the live graph.
        if (!freeIds_.empty())
        {
            id = freeIds_.back();
            freeIds_.pop_back();
            nodes_[id] = n;
        }
        else
        {
            nodes_.push_back(n);
            id = (int)nodes_.size() - 1;
        }
        {
            const Eigen::Matrix<long, 3, 1> b = bucketOf(p);
            buckets_[bucketKeyOf(b.x(), b.y(), b.z())].push_back(id);
            const bool first = bucketLo_[0] > bucketHi_[0];
            for (int i = 0; i < 3; ++i)
            {
                bucketLo_[i] = first ? b[i] : std::min(bucketLo_[i], b[i]);
                bucketHi_[i] = first ? b[i] : std::max(bucketHi_[i], b[i]);
            }
        }
        if (spacingNext_.size() < nodes_.size())
            spacingNext_.resize(nodes_.size(), -1);
        const long sb = spacingBucket(p);
        spacingNext_[id] = sb >= 0 ? spacingHead_[sb] : -1;
        if (sb >= 0)
            spacingHead_[sb] = id;
        ++alive_;
        addedIds_.push_back(id);
        touched_.push_back(p);
        return id;
    }

    void SkeletonGraph::removeEdge(int a, int b)
    {
        touched_.push_back(nodes_[a].position);
        touched_.push_back(nodes_[b].position);
        auto &A = nodes_[a].adj, &B = nodes_[b].adj;
        A.erase(std::remove(A.begin(), A.end(), b), A.end());
        B.erase(std::remove(B.begin(), B.end(), a), B.end());
    }

    void SkeletonGraph::removeNode(int id)
    {
        SkeletonNode &n = nodes_[id];
        for (int j : std::vector<int>(n.adj))
            removeEdge(id, j);
        auto &b = buckets_[bucketKey(n.position)];
        b.erase(std::remove(b.begin(), b.end(), id), b.end());
        const long sb = spacingBucket(n.position);
        if (sb >= 0)
        {
            int *link = &spacingHead_[sb];
            while (*link >= 0 && *link != id)
                link = &spacingNext_[*link];
            if (*link == id)
                *link = spacingNext_[id];
        }
        spacingNext_[id] = -1;
        n.alive = false;
        --alive_;
        touched_.push_back(n.position);
        removedIds_.push_back(id);
        freeIds_.push_back(id);
    }

    std::vector<int> SkeletonGraph::within(const Eigen::Vector3d &p, double r) const
    {
        std::vector<std::pair<double, int>> found;
        const int reach = (int)std::ceil(r / bucket_);
        const Eigen::Matrix<long, 3, 1> c = bucketOf(p);
        const long bx = c.x(), by = c.y(), bz = c.z();
        for (long z = std::max(bucketLo_[2], bz - reach); z <= std::min(bucketHi_[2], bz + reach); ++z)
            for (long y = std::max(bucketLo_[1], by - reach); y <= std::min(bucketHi_[1], by + reach); ++y)
                for (long x = std::max(bucketLo_[0], bx - reach); x <= std::min(bucketHi_[0], bx + reach); ++x)
                {
                    auto it = buckets_.find(bucketKeyOf(x, y, z));
                    if (it == buckets_.end())
                        continue;
                    for (int id : it->second)
                    {
                        const double d = (nodes_[id].position - p).norm();
                        if (d <= r)
                            found.emplace_back(d, id);
                    }
                }
        std::sort(found.begin(), found.end());
        std::vector<int> out;
        out.reserve(found.size());
        for (const auto &f : found)
            out.push_back(f.second);
        return out;
    }

    bool SkeletonGraph::angleOk(int id, const Eigen::Vector3d &dir) const
    {
        const double cosThr = std::cos(config_.theta_thr_deg * kPi / 180.0);
        for (int j : nodes_[id].adj)
        {
            const Eigen::Vector3d e = (nodes_[j].position - nodes_[id].position).normalized();
            if (e.dot(dir) >= cosThr)
                return false;
        }
        return true;
    }

    void SkeletonGraph::connect(int id, bool ignoreAngle)
    {
        const Eigen::Vector3d p = nodes_[id].position;
        for (int j : within(p, config_.d_conn))
        {
            if (j == id || std::find(nodes_[id].adj.begin(), nodes_[id].adj.end(), j) != nodes_[id].adj.end())
                continue;
            const Eigen::Vector3d dir = (nodes_[j].position - p).normalized();
            if (!ignoreAngle && (!angleOk(id, dir) || !angleOk(j, -dir)))
                continue;
            if (!free_(p, nodes_[j].position))
                continue;
            nodes_[id].adj.push_back(j);
            touched_.push_back(p);
            touched_.push_back(nodes_[j].position);
            nodes_[j].adj.push_back(id);
            if (ignoreAngle)
                return;
        }
    }

    void SkeletonGraph::rebuild()
    {
        clear();
        CellBox all{Cell::Zero(), source_.geometry().dims - Cell::Ones()};
        update(all);
    }

    void SkeletonGraph::update(const CellBox &box, const CellBox &edgeBox)
    {
        ++revision_;
        removedIds_.clear();
        addedIds_.clear();
        touched_.clear();
        if (box.empty())
            return;
        const int n = config_.downsample;
        CellBox cgrid{Cell::Zero(), coarseDims_ - Cell::Ones()};
        {
            // Only layers that can hold nodes (z_min..z_max), plus one for their neighbours.
            const double h = n * source_.geometry().res, oz = source_.geometry().origin.z();
            const double big = 1e6;
            const int zlo = (int)std::max(-big, std::floor((config_.z_min - oz) / h) - 1);
            const int zhi = (int)std::min(big, std::ceil((config_.z_max - oz) / h) + 1);
            cgrid.min.z() = std::max(cgrid.min.z(), std::min(zlo, cgrid.max.z()));
            cgrid.max.z() = std::min(cgrid.max.z(), std::max(zhi, cgrid.min.z()));
        }
        auto clip = [&](const CellBox &b) { return CellBox{b.min.cwiseMax(cgrid.min), b.max.cwiseMin(cgrid.max)}; };
        // Candidacy depends on the 26 neighbours: a changed block changes its neighbours' status.
        const CellBox B =
            clip(CellBox{Cell(floorDiv(box.min.x(), n), floorDiv(box.min.y(), n), floorDiv(box.min.z(), n)),
                         Cell(box.max.x() / n, box.max.y() / n, box.max.z() / n)}
                     .inflated(Cell::Ones()));
        if (B.empty())
            return;
        // Suppression reaches d_thr: candidates that a removed node suppressed may now be nodes.
        const int m = (int)std::ceil(config_.d_thr / (n * source_.geometry().res));
        const CellBox M = clip(B.inflated(Cell::Constant(m)));
        const CellBox V = clip(M.inflated(Cell::Ones()));
        // Values of V with a border of zeros (what isCandidate reads outside V).
        const Eigen::Vector3i ext = V.max - V.min + Cell::Constant(3);
        // Kept between updates: no fresh pages each time.
        std::vector<double> &vals = vals_;
        vals.assign((std::size_t)ext.x() * ext.y() * ext.z(), 0.0);
        // Read a column at a time: coarseValue(c) is the field at the block's centre cell, clamped
        // to the grid, and the centres of a coarse column are n cells apart in one fine column.
        {
            const Cell dims = source_.geometry().dims;
            const std::ptrdiff_t sz = (std::ptrdiff_t)ext.x() * ext.y();
            // Coarse layers whose centre cell is inside the grid; above them the clamped top cell.
            const int zIn = std::min(V.max.z(), (int)floorDiv(dims.z() - 1 - n / 2, n));
            const int count = std::max(0, zIn - V.min.z() + 1);
            for (int y = V.min.y(); y <= V.max.y(); ++y)
                for (int x = V.min.x(); x <= V.max.x(); ++x)
                {
                    double *out = vals.data() + (std::size_t)(x - V.min.x() + 1) +
                                  (std::size_t)ext.x() * (std::size_t)(y - V.min.y() + 1) + (std::size_t)sz;
                    const Cell f = (Cell(x, y, V.min.z()) * n + Cell::Constant(n / 2)).cwiseMin(dims - Cell::Ones());
                    if (count > 0)
                        source_.distances(f, n, count, out, sz);
                    for (int z = V.min.z() + count; z <= V.max.z(); ++z)
                        out[(z - V.min.z()) * sz] = coarseValue(Cell(x, y, z));
                }
        }

        std::set<int> dirty;
        // Nodes in the box that are still candidates stay (a stable graph keeps goals stable);
        // the others go.
        for (int id : idsInBuckets(coarseCenter(B.min), coarseCenter(B.max)))
            if (nodes_[id].alive && B.contains(nodes_[id].cell) && !isCandidate(nodes_[id].cell, vals, V))
            {
                for (int j : nodes_[id].adj)
                    dirty.insert(j);
                removeNode(id);
            }
        // Candidates, strongest first (ties by cell order, so results repeat exactly).
        std::vector<std::tuple<double, int, int, int>> cand;
        for (int z = M.min.z(); z <= M.max.z(); ++z)
            for (int y = M.min.y(); y <= M.max.y(); ++y)
                for (int x = M.min.x(); x <= M.max.x(); ++x)
                    if (isCandidate(Cell(x, y, z), vals, V))
                    {
                        const Cell r = Cell(x, y, z) - V.min + Cell::Ones();
                        cand.emplace_back(
                            -vals[(std::size_t)r.x() +
                                  (std::size_t)ext.x() * ((std::size_t)r.y() + (std::size_t)ext.y() * r.z())],
                            z, y, x);
                    }
        std::sort(cand.begin(), cand.end());
        const double spacing = config_.gvd ? 0.5 * config_.d_thr : config_.d_thr;
        for (const auto &c : cand)
        {
            const Cell cc(std::get<3>(c), std::get<2>(c), std::get<1>(c));
            const Eigen::Vector3d p = coarseCenter(cc);
            if (!nearNode(p, spacing))
                addNode(cc, p, -std::get<0>(c));
        }
        // Kept edges near the change may have lost their free line (a free cell turned occupied).
        const GridGeometry &g = source_.geometry();
        const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * g.res);
        const Eigen::Vector3d lo = g.center(edgeBox.min) - half, hi = g.center(edgeBox.max) + half;
        // Slab test: does segment a-b pass through [lo, hi]? (most edges whose AABB overlaps miss it)
        const double boxLo[3] = {lo[0], lo[1], lo[2]}, boxHi[3] = {hi[0], hi[1], hi[2]};
        auto crosses = [&](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
        {
            const double pa[3] = {a[0], a[1], a[2]}, pd[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            double t0 = 0.0, t1 = 1.0;
            return detail::clipSlabs(boxLo, boxHi, pa, pd, t0, t1);
        };
        // An edge is at most d_conn long (connect()): both ends of one through the box lie within
        // d_conn of it.
        const Eigen::Vector3d reach = Eigen::Vector3d::Constant(config_.d_conn);
        for (int id : edgeBox.empty() ? std::vector<int>() : idsInBuckets(lo - reach, hi + reach))
            if (nodes_[id].alive)
                for (int j : std::vector<int>(nodes_[id].adj))
                {
                    if (j < id)
                        continue;
                    const Eigen::Vector3d a = nodes_[id].position, b = nodes_[j].position;
                    if (!crosses(a, b))
                        continue;
                    if (!free_(a, b))
                    {
                        removeEdge(id, j);
                        dirty.insert(id);
                        dirty.insert(j);
                    }
                }
        std::vector<int> work(addedIds_.begin(), addedIds_.end());
        for (int d : dirty)
            if (nodes_[d].alive)
                work.push_back(d);
        for (int id : work)
            connect(id, false);
        // A node the angle rule left alone still gets its nearest free link.
        for (int id : work)
            if (nodes_[id].adj.empty())
                connect(id, true);
    }

    std::size_t SkeletonGraph::numEdges() const
    {
        std::size_t e = 0;
        for (const auto &n : nodes_)
            if (n.alive)
                e += n.adj.size();
        return e / 2;
    }

    std::vector<int> SkeletonGraph::components() const
    {
        std::vector<int> comp(nodes_.size(), -1);
        int label = 0;
        for (int s = 0; s < (int)nodes_.size(); ++s)
        {
            if (!nodes_[s].alive || comp[s] >= 0)
                continue;
            std::vector<int> stack{s};
            comp[s] = label;
            while (!stack.empty())
            {
                const int u = stack.back();
                stack.pop_back();
                for (int v : nodes_[u].adj)
                    if (comp[v] < 0)
                    {
                        comp[v] = label;
                        stack.push_back(v);
                    }
            }
            ++label;
        }
        return comp;
    }
}  // namespace ompl_scope
