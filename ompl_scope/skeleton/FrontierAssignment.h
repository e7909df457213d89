/* ompl_scope: frontier cells to skeleton nodes by ray-cast visibility; node activation (III-A). */
#pragma once

#include "ompl_scope/frontier/Frontier.h"
#include "ompl_scope/skeleton/SkeletonGraph.h"

#include <unordered_map>
#include <vector>

namespace ompl_scope
{
    /** \brief The frontier a node owns: its samples' count, centroid and clusters. */
    struct NodeFrontier
    {
        /** \brief Frontier samples assigned to the node (activated when > 0). */
        int count{0};
        /** \brief Sum of the samples' positions. */
        Eigen::Vector3d sum{0, 0, 0};
        /** \brief (cluster id, samples of it assigned here). */
        std::vector<std::pair<int, int>> clusters;
        /** \brief Centroid of the samples (probe origin of the region analysis). */
        Eigen::Vector3d centroid() const { return count > 0 ? Eigen::Vector3d(sum / count) : sum; }
    };

    /** \brief Assigns every frontier sample (the shared frontier stage's 0.3 m cluster samples) to
        the nearest node within range that sees it (line of sight through free cells); a sample no
        node sees goes to the nearest node within twice the range, so no frontier is ever lost to
        the planner. Kept per cluster and recomputed only for clusters that are new, or whose nodes
        were removed, or that a new node came near; so are the node aggregates, for the nodes of
        those clusters only. Dormant clusters (no viewpoint) are ignored. */
    class FrontierAssignment
    {
    public:
        /** \brief Assignment on map within range (m). */
        FrontierAssignment(const ExplorationMap &map, double range) : map_(map), range_(range) {}
        /** \brief Forgets everything. */
        void reset()
        {
            byCluster_.clear();
            nodes_.clear();
            seen_ = nullptr;
        }
        /** \brief Brings the assignment up to date after graph.update(). Returns clusters recomputed. */
        int update(const SkeletonGraph &graph, const FrontierManager &frontier);
        /** \brief Per node id (index into graph.nodes()). */
        const std::vector<NodeFrontier> &nodes() const { return nodes_; }
        /** \brief The per-node aggregates summed again over every kept cluster (ascending id, each
            one's samples in order): what update() keeps, by recomputing only the nodes of the
            clusters it made, remade or dropped. */
        std::vector<NodeFrontier> recount(const FrontierManager &frontier) const;
        /** \brief True when every kept cluster's samples sit on live nodes with the stamps they
            were assigned with, or on none: what update() restores each time. */
        bool consistent(const SkeletonGraph &graph) const;
        /** \brief True when node id owns frontier. */
        bool activated(int id) const { return id >= 0 && id < (int)nodes_.size() && nodes_[id].count > 0; }
        /** \brief Ids of the activated nodes, ascending. */
        std::vector<int> activatedIds() const;
        /** \brief True when the segment from a to b sees b: every cell before b's is free. */
        bool sees(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const;

    private:
        struct Entry
        {
            Eigen::Vector3d mean{0, 0, 0};
            std::vector<int> node;           // per sample, -1 when none
            std::vector<std::size_t> stamp;  // the node's stamp when assigned (ids are reused)
            bool orphan{false};              // a sample no node took: remade every update
            std::size_t mark{0};             // the last update that found the cluster live
        };
        void assign(const SkeletonGraph &graph, const FrontierCluster &c, Entry &e) const;
        // Adds cluster cid's samples to their nodes' aggregates (only those marked in only, if given).
        void addSamples(int cid, const FrontierCluster &c, const std::vector<char> *only,
                        std::vector<NodeFrontier> &nodes) const;

        const ExplorationMap &map_;
        double range_;
        std::unordered_map<int, Entry> byCluster_;
        std::vector<NodeFrontier> nodes_;
        std::size_t updates_{0};  // update() calls, the marks of the live entries
        // The graph and its revision at the last update: after one graph update, the entries with a
        // removed node are those of the removed nodes' clusters, so the entries need no scan.
        const SkeletonGraph *seen_{nullptr};
        std::size_t seenRevision_{0}, seenClears_{0};
    };
}  // namespace ompl_scope
