/* ompl_scope: incremental frontier cells, clusters and viewpoints, shared by every planner. */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/sensing/DepthCamera.h"
#include "ompl_scope/util/WorkerPool.h"
#include "ompl_scope/world/SparseCellArray.h"

#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace ompl_scope
{
    /** \brief A candidate sensing pose and the frontier cells it sees. */
    struct Viewpoint
    {
        /** \brief Position (m). */
        Eigen::Vector3d position{0, 0, 0};
        /** \brief Heading (rad): circular mean of the bearings to the cluster's cells. */
        double yaw{0.0};
        /** \brief Information gain: visible (downsampled) frontier cells of the cluster. */
        int gain{0};
    };

    /** \brief A connected group of frontier cells (26-connected, split by PCA when wide). */
    struct FrontierCluster
    {
        /** \brief Stable id: kept while the cluster's cells stay the same. */
        int id{-1};
        /** \brief Linear indices of the cells. */
        std::vector<std::size_t> cells;
        /** \brief Mean of the cell centres. */
        Eigen::Vector3d mean{0, 0, 0};
        /** \brief AABB of the cells. */
        CellBox box;
        /** \brief Cell centres downsampled on a coarse lattice (for gains and costs). */
        std::vector<Eigen::Vector3d> samples;
        /** \brief Update count at which the cluster's cells took their current form. */
        std::size_t born{0};
        /** \brief Id shared by the pieces a PCA split made of one connected component. */
        int group{-1};
        /** \brief Viewpoints sorted by decreasing gain; empty means dormant (never targeted). */
        std::vector<Viewpoint> viewpoints;
    };

    /** \brief Frontier settings (FUEL's defaults adapted to this sensor; see README). */
    struct FrontierConfig
    {
        /** \brief Smallest cluster kept (cells). */
        int min_cluster_size{50};
        /** \brief A cluster wider than this (xy distance of a sample from the mean, m) is split. */
        double split_xy{2.0};
        /** \brief Lattice of the cluster samples (m). */
        double downsample{0.3};
        /** \brief Viewpoint ring radii (m) from r_min to r_max in rings steps. */
        double vp_r_min{1.0};
        /** \brief Largest ring radius (m). */
        double vp_r_max{2.5};
        /** \brief Number of rings. */
        int vp_rings{4};
        /** \brief Angular step on a ring (deg). */
        double vp_dphi_deg{15.0};
        /** \brief Free margin a viewpoint keeps beyond the vehicle radius (m). */
        double vp_margin{0.1};
        /** \brief Fewest visible samples for a viewpoint to be kept. */
        int min_visible{6};
        /** \brief Maximum viewpoints kept per cluster. */
        int max_viewpoints{15};
        /** \brief When no viewpoint exists level with a cluster: levels tried above and below it. */
        int vp_extra_levels{3};
        /** \brief Height step between those levels (m). */
        double vp_level_step{0.6};
    };

    /** \brief Frontier cells are free cells inside the task box with an unknown 6-neighbour inside
        the map. update() recomputes flags and clusters only inside the changed AABB (plus a margin);
        clusters outside it, and clusters whose cells did not change, keep their id and viewpoints. */
    class FrontierManager
    {
    public:
        /** \brief Frontier of map; camera gives the frustum for gains; radius is the vehicle's. */
        FrontierManager(const ExplorationMap &map, const DepthCamera &camera, double radius,
                        const FrontierConfig &config = FrontierConfig());
        /** \brief Forgets everything. */
        void reset();
        /** \brief Incremental update after map changes. */
        void update(const MapUpdate &update);
        /** \brief Live clusters. */
        const std::vector<FrontierCluster> &clusters() const { return clusters_; }
        /** \brief Cluster with this id, or nullptr (an index lookup). */
        const FrontierCluster *find(int id) const;
        /** \brief The first live cluster (in clusters() order) with a viewpoint closer than r to p,
            or nullptr. Clusters are re-made (new id) whenever their cells change, which happens
            nearly every frame while the vehicle closes in on a frontier it sees: a planner keeps
            its goal while some cluster still offers a viewpoint there. */
        const FrontierCluster *clusterWithViewpointNear(const Eigen::Vector3d &p, double r) const;
        /** \brief Ids removed by the last update. */
        const std::vector<int> &removed() const { return removed_; }
        /** \brief Ids added by the last update. */
        const std::vector<int> &added() const { return added_; }
        /** \brief True when cell index i is a frontier cell. */
        bool isFrontier(std::size_t i) const { return flag_[i] != 0; }
        /** \brief Number of frontier cells. */
        std::size_t frontierCells() const { return nFrontier_; }
        /** \brief Samples of cells visible from (p, yaw): in the frustum with free line of sight. */
        int visibleCount(const Eigen::Vector3d &p, double yaw, const std::vector<Eigen::Vector3d> &samples) const;
        /** \brief Yaw facing the circular mean bearing of samples from p. */
        static double facingYaw(const Eigen::Vector3d &p, const std::vector<Eigen::Vector3d> &samples);
        /** \brief The vehicle reached p and sensed there facing yaw: clusters that have not changed
            for at least minAge updates, own a viewpoint within 0.5 m of p and have a sample in view
            from (p, yaw) could not be cleared from it, so they become dormant (until their cells
            change). Returns how many. */
        int markVisited(const Eigen::Vector3d &p, double yaw, std::size_t minAge = 10);
        /** \brief Updates applied since reset(). */
        std::size_t updates() const { return updates_; }
        /** \brief Settings. */
        const FrontierConfig &config() const { return config_; }
        /** \brief Map the frontier is computed on. */
        const ExplorationMap &map() const { return map_; }
        /** \brief Evaluates a cluster's viewpoint candidates on these threads (null: the caller's
            only); the viewpoints do not depend on it. The pool must outlive the frontier or be
            reset to null. */
        void setWorkers(WorkerPool *workers) { workers_ = workers; }

    private:
        // The steps of update(), in order.
        std::vector<std::size_t> reflag(const MapUpdate &upd);
        std::unordered_set<int> touchedGroups(const std::vector<std::size_t> &dirty) const;
        std::vector<std::size_t> releaseGroups(const std::unordered_set<int> &groups,
                                               const std::vector<std::size_t> &dirty,
                                               std::vector<FrontierCluster> &old);
        std::vector<FrontierCluster> scanComponents(const std::vector<std::size_t> &seeds);
        void adopt(std::vector<FrontierCluster> &old, std::vector<FrontierCluster> fresh);
        bool computeFlag(const Cell &c) const;
        void buildCluster(std::vector<std::size_t> cells, std::vector<FrontierCluster> &out) const;
        void finishCluster(FrontierCluster &c) const;
        void computeViewpoints(FrontierCluster &c) const;

        const ExplorationMap &map_;
        const DepthCamera &camera_;
        double radius_;
        FrontierConfig config_;
        WorkerPool *workers_{nullptr};
        std::vector<std::uint8_t> flag_;
        // Frontier flag per cell (bit 0); bit kSeen marks the cells already re-flagged in this update
        // (clear between updates), which saves a second per-cell array.
        static constexpr std::uint8_t kSeen = 2;
        SparseCellArray<int> label_;         // cluster id per cell, -1 when unclustered: sparse, as
                                             // only frontier cells hold one
        std::vector<std::size_t> seenList_;  // the cells marked kSeen, to clear them
        std::size_t nFrontier_{0};
        std::vector<FrontierCluster> clusters_;
        std::vector<int> indexOfId_;  // cluster id -> index in clusters_, -1 when gone (ids ascend from 0)
        std::vector<int> removed_, added_;
        std::unordered_map<int, int> groupOf_;  // cluster id -> group
        int nextId_{0};
        int nextGroup_{0};
        std::size_t updates_{0};
    };
}  // namespace ompl_scope
