/* ompl_scope: FUEL's frontier information structure (FIS) and its edge cost. */
#pragma once

#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/frontier/Blacklist.h"
#include "ompl_scope/frontier/Frontier.h"
#include "ompl_scope/trajectory/PathSearch.h"
#include "ompl_scope/util/WorkerPool.h"
#include "ompl_scope/world/Problem.h"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace ompl_scope
{
    /** \brief Settings of FUEL's edge cost and of its bounded A* (defaults in FuelPlanner). */
    struct FuelCostParams
    {
        /** \brief Speed used for the time cost L / v (m/s). */
        double v_max{2.0};
        /** \brief Yaw rate used for |dyaw| / yd (rad/s). */
        double yaw_rate{1.57};
        /** \brief Weight of the first-leg heading change (s/rad). */
        double w_dir{1.5};
        /** \brief A* lattice step (m). */
        double astar_step{0.4};
        /** \brief A* expansion bound (FUEL bounds by 1 ms of wall time; counts keep runs repeatable). */
        std::size_t astar_expansions{1000};
        /** \brief A* heuristic weight (FUEL: 1e4, nearly greedy best-first). */
        double astar_weight{1e4};
        /** \brief Length assigned when no path is found (FUEL: 1000 m, "unreachable"). */
        double unreachable{1000.0};
        /** \brief Takes v_max from the vehicle, and yaw_rate too unless costYawRate > 0. */
        void setVehicle(const VehicleLimits &vehicle, double costYawRate)
        {
            v_max = vehicle.v_max;
            yaw_rate = costYawRate > 0 ? costYawRate : vehicle.yaw_rate_max;
        }
    };

    /** \brief FUEL's path length and edge cost: L is the straight segment when it is known-free,
        else the length of a bounded A* on the known map, else params.unreachable; the cost is
        max(L / v + w_dir * angle(v0, p1 - p0), |yaw1 - yaw0| / yd), the heading term only when
        |v0| > 0 (graph_node.cpp). */
    class FuelPathCost
    {
    public:
        /** \brief Costs on checker's known map. */
        FuelPathCost(const MapValidityChecker &checker, const FuelCostParams &params);
        /** \brief Path length a -> b (params.unreachable when none); path gets the polyline. */
        double length(const Eigen::Vector3d &a, const Eigen::Vector3d &b, Waypoints *path = nullptr);
        /** \brief length() of every (a, b) pair, in order; split over workers' threads when given
            (each searching with its own copy of this cost, interleaved since a query is a straight
            segment or a bounded A*): the lengths do not depend on the thread count. */
        std::vector<double> lengths(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> &pairs,
                                    WorkerPool *workers);
        /** \brief The cost for a known length L. */
        static double cost(double L, const Eigen::Vector3d &p0, const Eigen::Vector3d &v0, double yaw0,
                           const Eigen::Vector3d &p1, double yaw1, const FuelCostParams &params);
        /** \brief length() then cost(). */
        double full(const Eigen::Vector3d &p0, const Eigen::Vector3d &v0, double yaw0, const Eigen::Vector3d &p1,
                    double yaw1, Waypoints *path = nullptr)
        {
            return cost(length(p0, p1, path), p0, v0, yaw0, p1, yaw1, params_);
        }
        /** \brief Settings. */
        const FuelCostParams &params() const { return params_; }
        /** \brief A* searches run since construction (straight segments excluded). */
        std::size_t searches() const { return searches_; }

    private:
        const MapValidityChecker &checker_;
        FuelCostParams params_;
        PathSearch search_;
        std::size_t searches_{0};
    };

    /** \brief The FIS: one entry per live, non-dormant cluster with its viewpoints (blacklisted
        ones dropped), its cells (for FUEL's "covered" trigger) and the cost of the path between
        its top viewpoint and every other entry's (symmetric, as FUEL stores it). sync() erases the
        entries of clusters that are gone, dormant or whose top viewpoint got blacklisted, and
        computes only the old-new and new-new pairs. Entries are keyed by cluster id; a cluster
        keeps its id while its cells are unchanged, so an entry stays valid exactly as long. The
        diff is by ids rather than FrontierManager::added()/removed(), which only describe the
        last frame while sync() runs once per planning iteration. */
    class FuelFrontierInfo
    {
    public:
        /** \brief One cluster. */
        struct Entry
        {
            /** \brief Cluster id. */
            int id{-1};
            /** \brief Cluster mean. */
            Eigen::Vector3d mean{0, 0, 0};
            /** \brief Cell AABB. */
            CellBox box;
            /** \brief Cells (linear indices) when the entry was made. */
            std::vector<std::size_t> cells;
            /** \brief Viewpoints by decreasing gain, none blacklisted (never empty). */
            std::vector<Viewpoint> views;
        };
        /** \brief Counters of the last sync(). */
        struct SyncStats
        {
            /** \brief Entries erased. */
            std::size_t removed{0};
            /** \brief Entries added. */
            std::size_t added{0};
            /** \brief Pair costs computed. */
            std::size_t pairs{0};
        };

        /** \brief Forgets everything. */
        void reset()
        {
            entries_.clear();
            slot_.clear();
            pair_.clear();
        }
        /** \brief Brings the entry set up to date with frontier (no costs). */
        SyncStats syncEntries(const FrontierManager &frontier, const Blacklist &blacklist);
        /** \brief Computes the missing pair costs (old-new and new-new) with cost. */
        std::size_t updateCosts(FuelPathCost &cost, WorkerPool *workers = nullptr);
        /** \brief Entries in the order of the frontier's cluster list. */
        const std::vector<Entry> &entries() const { return entries_; }
        /** \brief Cost between the top viewpoints of entries i and j (slots). */
        double cost(std::size_t i, std::size_t j) const;
        /** \brief True when a cluster overlapping box lost at least fraction of its cells from the
            frontier (FUEL's isFrontierCovered). */
        bool anyCovered(const FrontierManager &frontier, const CellBox &box, double fraction) const;

    private:
        static std::uint64_t key(int a, int b)
        {
            if (a > b)
                std::swap(a, b);
            return ((std::uint64_t)(std::uint32_t)a << 32) | (std::uint32_t)b;
        }
        std::vector<Entry> entries_;
        std::unordered_map<int, std::size_t> slot_;
        std::unordered_map<std::uint64_t, double> pair_;
    };
}  // namespace ompl_scope
