/* ompl_scope: FALCON's zone decomposition and connectivity graph (its hierarchical space decomposition). */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/trajectory/PathSearch.h"

#include <optional>
#include <vector>

namespace ompl_scope
{
    /** \brief Settings of the decomposition (FALCON's hgrid defaults; see Falcon.md). */
    struct FalconZoneConfig
    {
        /** \brief Edge of a cell in x and y (m). */
        double cell_size{5.0};
        /** \brief Vertical layers; 0 = 2-D: one layer labelled on the slice at slice_z. */
        int layers{0};
        /** \brief Height of the labelled slice of a 2-D map (m). */
        double slice_z{1.0};
        /** \brief Connected-component labelling on every step-th voxel. */
        int ccl_step{2};
        /** \brief An unknown zone needs at least this fraction of its cell's samples. */
        double min_unknown_fraction{0.1};
        /** \brief A free zone needs at least this many samples. */
        int min_free_samples{4};
        /** \brief Zones kept per cell (the largest). */
        int max_zones{10};
        /** \brief Lattice step of the edge A* (m). */
        double astar_step{0.3};
        /** \brief Expansion bound of one edge A*. */
        std::size_t astar_expansions{3000};
    };

    /** \brief Kind of an edge of the connectivity graph. */
    enum class FalconEdgeType
    {
        Portal,
        Free,
        Unknown
    };

    /** \brief A free or unknown connected component of one cell. */
    struct FalconZone
    {
        /** \brief False for an unused slot. */
        bool valid{false};
        /** \brief True for an unknown zone. */
        bool unknown{false};
        /** \brief Cell index. */
        int cell{-1};
        /** \brief Component mean snapped to its nearest (for free zones: nearest safe) member. */
        Eigen::Vector3d center{0, 0, 0};
        /** \brief Samples in the component. */
        int samples{0};
        /** \brief Bumped whenever the cell is recomputed (invalidates cached costs). */
        std::uint64_t version{0};
        /** \brief Graph edges: (zone id, A* length in m, kind). */
        std::vector<std::tuple<int, double, FalconEdgeType>> edges;
    };

    /** \brief Uniform xy cells over the task box, each split by connected-component labelling
        into free and unknown zones, and the connectivity graph between zones. update() relabels
        only the cells the map change touched and recomputes only their edges; zone id =
        cell * max_zones + local index. */
    class FalconZones
    {
    public:
        /** \brief Decomposition of map; free zones and FREE edges need clearance (cellSafe). */
        FalconZones(const ExplorationMap &map, const FalconZoneConfig &config);
        /** \brief Forgets everything (the next update relabels every cell). */
        void reset();
        /** \brief Relabels the cells that box (map cells) touches, all cells on the first call,
            and drops the edges of their old zones; returns the relabelled cells. */
        std::vector<int> relabel(const CellBox &box);
        /** \brief Recomputes the edges of the zones of the relabelled cells (portals inside each,
            FREE / UNKNOWN edges to the 6-neighbour cells). */
        void reconnect(const std::vector<int> &dirty);
        /** \brief relabel() then reconnect(); returns how many cells were recomputed. */
        int update(const CellBox &box)
        {
            const auto d = relabel(box);
            reconnect(d);
            return (int)d.size();
        }
        /** \brief All zone slots (check valid). */
        const std::vector<FalconZone> &zones() const { return zones_; }
        /** \brief Number of cells. */
        int cellCount() const { return (int)cells_.size(); }
        /** \brief Cell holding p, or -1 outside the decomposition. */
        int cellOf(const Eigen::Vector3d &p) const;
        /** \brief Box of cell c (m). */
        const Box3 &cellBox(int c) const { return cells_[c].box; }
        /** \brief Zone at p: the label of the nearest labelled sample within two samples of p's
            sample in p's cell; freeOnly skips unknown zones; -1 when none. */
        int zoneAt(const Eigen::Vector3d &p, bool freeOnly) const;
        /** \brief Breadth-first tree from zone src over the graph: per zone, the edge sum along
            the BFS path (FALCON's graph distance), negative when unreachable. */
        std::vector<double> bfsDistances(int src) const;
        /** \brief Number of edges (each counted once). */
        std::size_t edgeCount() const;
        /** \brief Settings. */
        const FalconZoneConfig &config() const { return config_; }

    private:
        struct CellData
        {
            Box3 box;
            Cell v0, n;              // first sample voxel, samples per axis
            std::vector<int> label;  // per sample: zone id or -1
        };
        void labelCell(int c);
        void connect(int c, int d);
        std::optional<double> edgeLength(const Eigen::Vector3d &a, const Eigen::Vector3d &b, FalconEdgeType t,
                                         const Box3 &bounds);
        Box3 searchBounds(const Box3 &a, const Box3 &b) const;

        const ExplorationMap &map_;
        FalconZoneConfig config_;
        Eigen::Vector3i grid_{0, 0, 0};  // cells along x, y, z
        std::vector<CellData> cells_;
        std::vector<FalconZone> zones_;
        std::uint64_t version_{0};
        bool first_{true};
    };
}  // namespace ompl_scope
