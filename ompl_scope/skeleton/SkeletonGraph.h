/* ompl_scope: SCOPE's incrementally maintained skeleton graph of free space (paper III-A). */
#pragma once

#include "ompl_scope/skeleton/DistanceSource.h"

#include <functional>
#include <limits>
#include <ostream>
#include <unordered_map>
#include <vector>

namespace ompl_scope
{
    /** \brief Settings of the skeleton graph (the paper's N, d_thr, d_conn, theta_thr). */
    struct SkeletonConfig
    {
        /** \brief Downsampling factor N of the distance field (coarse cell = N fine cells). */
        int downsample{3};
        /** \brief Minimum distance between two nodes (m). */
        double d_thr{1.0};
        /** \brief Longest edge (m). */
        double d_conn{3.0};
        /** \brief Smallest angle between a new edge and the node's existing edges (deg). */
        double theta_thr_deg{30.0};
        /** \brief Nodes need at least this clearance (m): the vehicle must fit there. */
        double min_clearance{0.3};
        /** \brief Nodes only at heights in [z_min, z_max] (m). */
        double z_min{-1e9};
        /** \brief See z_min. */
        double z_max{1e9};
        /** \brief Also take strict maxima across at least one horizontal axis (ridges: doorways,
            corridor centres), which the 26-neighbour rule misses at saddles; keeps the graph
            connected through narrow passages. */
        bool ridge_nodes{true};
        /** \brief Generalised-Voronoi mode (the paper's "w/o SG" ablation): every ridge cell of the
            field in any of the 13 axes is a candidate, spaced only by d_thr / 2. */
        bool gvd{false};
    };

    /** \brief One node. */
    struct SkeletonNode
    {
        /** \brief Position (a fine cell centre). */
        Eigen::Vector3d position{0, 0, 0};
        /** \brief Coarse (downsampled) cell of the node. */
        Cell cell{0, 0, 0};
        /** \brief Clearance (m) at the node. */
        double clearance{0.0};
        /** \brief False once removed; a removed id is reused by a later node. */
        bool alive{true};
        /** \brief Unique over the graph's life: tells a reused id from the node a cache saw. */
        std::size_t stamp{0};
        /** \brief Neighbour ids. */
        std::vector<int> adj;
    };

    /** \brief Result of a (multi-source) shortest-path search on the graph. */
    struct GraphSearch
    {
        /** \brief d_skel per node id (infinity when unreachable). */
        std::vector<double> dist;
        /** \brief Hops on the distance-shortest path (-1 unreachable). */
        std::vector<int> hops;
        /** \brief Predecessor per node (-1 for sources and unreachable nodes). */
        std::vector<int> pred;
        /** \brief Node ids from the source to n (empty when unreachable). */
        std::vector<int> pathTo(int n) const;
    };

    /** \brief Reusable state of SkeletonGraph::boundedSearch(): node marks stamped per search, so
        that a search costs what it visits, not the graph's size. */
    struct SearchScratch
    {
        /** \brief Tentative d_skel per node id, valid where stamp equals epoch. */
        std::vector<double> dist;
        /** \brief Search that last wrote each node's entry. */
        std::vector<unsigned> stamp;
        /** \brief Current search. */
        unsigned epoch{0};
    };

    /** \brief Nodes are ESDF local maxima over their 26 neighbours on the N-times downsampled grid,
        at least d_thr apart; edges join nodes within d_conn whose segment passes the collision test
        and whose direction makes more than theta_thr with the node's other edges. update(box)
        removes and re-detects nodes only inside the box (plus a d_thr margin for suppression), so
        everything outside is kept. Standalone: it needs only a DistanceSource and an edge test. */
    class SkeletonGraph
    {
    public:
        /** \brief Edge test: true when the straight segment between two nodes is traversable. */
        using EdgeTest = std::function<bool(const Eigen::Vector3d &, const Eigen::Vector3d &)>;
        /** \brief Infinity for unreachable nodes. */
        static constexpr double kInf = std::numeric_limits<double>::infinity();

        /** \brief Graph over source (must outlive it) with edge test free. */
        SkeletonGraph(const DistanceSource &source, EdgeTest free, const SkeletonConfig &config = SkeletonConfig());

        /** \brief Drops everything. */
        void clear();
        /** \brief Incremental update after the field changed inside box (fine cells, inclusive). */
        void update(const CellBox &box) { update(box, box); }
        /** \brief As update(box), but kept edges are re-tested only where they cross edgeBox (the
            cells whose occupancy changed, inflated by the edge test's reach): the field changes far
            beyond the changed cells, a straight-line test does not. */
        void update(const CellBox &box, const CellBox &edgeBox);
        /** \brief Full rebuild over the whole grid. */
        void rebuild();

        /** \brief Settings. */
        const SkeletonConfig &config() const { return config_; }
        /** \brief All node slots (check alive). */
        const std::vector<SkeletonNode> &nodes() const { return nodes_; }
        /** \brief Live nodes. */
        std::size_t numNodes() const { return alive_; }
        /** \brief Undirected edges. */
        std::size_t numEdges() const;
        /** \brief Node ids removed / added by the last update. */
        const std::vector<int> &removed() const { return removedIds_; }
        /** \brief Counts the calls of update() (each replaces removed() and added()) and of clear()
            (which removes every node without listing them): a reader that saw revision r and finds
            r + 1 with the same clears() has removed() as every node removed since. */
        std::size_t revision() const { return revision_; }
        /** \brief Counts the calls of clear(). */
        std::size_t clears() const { return clears_; }
        /** \brief See removed(). */
        const std::vector<int> &added() const { return addedIds_; }
        /** \brief Where the last update() changed the graph: the positions of the nodes added
            or removed and of both ends of every edge added or removed. A path that avoids all of
            them is unchanged. */
        const std::vector<Eigen::Vector3d> &touched() const { return touched_; }
        /** \brief Live node ids within radius r of p, nearest first. */
        std::vector<int> within(const Eigen::Vector3d &p, double r) const;
        /** \brief Component label per node id (-1 for dead nodes). */
        std::vector<int> components() const;

        /** \brief Dijkstra from sources with initial offsets; stops beyond maxDist. */
        GraphSearch search(const std::vector<std::pair<int, double>> &sources, double maxDist = kInf) const;
        /** \brief search() that stops once every node of targets is settled: the targets' distances
            (and their paths) are search()'s, other nodes' may be larger or infinite. */
        GraphSearch searchUntilSettled(const std::vector<std::pair<int, double>> &sources,
                                       const std::vector<int> &targets) const;
        /** \brief Least d_skel between the node groups: out[i][j] (j > i) is the least search()
            distance from the nodes of group i to a node of group j (kInf when none is reachable).
            One search per group over a compact copy of the graph (edge lengths computed once), each
            stopped once every later group has a settled node: nodes are settled in non-decreasing
            distance, so that first one holds the group's least distance. Entries j <= i are kInf
            and the last row is empty. The groups must be disjoint (a node counts for the last
            group that holds it). */
        std::vector<std::vector<double>> groupDistances(const std::vector<std::vector<int>> &groups) const;
        /** \brief The nodes within maxDist of source along the graph, as (id, d_skel) sorted by id:
            the distances search({{source, 0}}, maxDist) gives them, at the cost of the nodes it
            visits (scratch carries the marks between calls). */
        std::vector<std::pair<int, double>> boundedSearch(int source, double maxDist, SearchScratch &scratch) const;
        /** \brief h_skel: fewest edges from any source, BFS up to maxHops (-1 beyond or unreachable). */
        std::vector<int> hopsFrom(const std::vector<int> &sources, int maxHops = 1 << 30) const;

        /** \brief Undirected GraphML with node positions and two per-node integer attributes. */
        void writeGraphML(std::ostream &out, const std::vector<int> &activated, const std::vector<int> &region) const;

    private:
        GraphSearch searchUntil(const std::vector<std::pair<int, double>> &sources, double maxDist,
                                const std::vector<int> *targets) const;
        long bucketKey(const Eigen::Vector3d &p) const;
        // Integer coordinates of the d_conn bucket holding p.
        Eigen::Matrix<long, 3, 1> bucketOf(const Eigen::Vector3d &p) const;
        // Key of the d_conn bucket with integer coordinates (x, y, z), each within +-512.
        static long bucketKeyOf(long x, long y, long z) { return ((z + 512) * 1024 + (y + 512)) * 1024 + (x + 512); }
        std::vector<int> idsInBuckets(const Eigen::Vector3d &lo, const Eigen::Vector3d &hi) const;
        double coarseValue(const Cell &cc) const;
        Eigen::Vector3d coarseCenter(const Cell &cc) const;
        bool isCandidate(const Cell &cc, const std::vector<double> &vals, const CellBox &vb) const;
        int addNode(const Cell &cc, const Eigen::Vector3d &p, double clearance);
        void removeNode(int id);
        void removeEdge(int a, int b);
        void connect(int id, bool ignoreAngle);
        bool angleOk(int id, const Eigen::Vector3d &dir) const;
        long spacingBucket(const Eigen::Vector3d &p) const;
        bool nearNode(const Eigen::Vector3d &p, double r) const;

        const DistanceSource &source_;
        EdgeTest free_;
        SkeletonConfig config_;
        Eigen::Vector3i coarseDims_;
        int layerLo_{1 << 30}, layerHi_{-(1 << 30)};  // coarse layers that may hold nodes
        std::vector<double> vals_;                    // update()'s coarse values, with a zero border
        double bucket_;
        std::vector<SkeletonNode> nodes_;
        std::unordered_map<long, std::vector<int>> buckets_;
        // Bucket coordinates that ever held a node (lo > hi: none): a query's loops stay within them
        // (a tall query box over a low storey hashes a few layers, not all it spans).
        long bucketLo_[3]{0, 0, 0}, bucketHi_[3]{-1, -1, -1};
        // Dense d_thr grid (head per bucket, next per node id): the suppression test of every
        // candidate reads 27 array slots instead of hashing 27 d_conn buckets.
        double spacing_;
        Eigen::Vector3i spacingDims_;
        std::vector<int> spacingHead_, spacingNext_;
        std::vector<int> removedIds_, addedIds_, freeIds_;
        std::vector<Eigen::Vector3d> touched_;
        std::size_t nextStamp_{1};
        std::size_t revision_{0}, clears_{0};
        std::size_t alive_{0};
    };
}  // namespace ompl_scope
