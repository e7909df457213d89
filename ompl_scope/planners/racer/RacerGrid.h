/* ompl_scope: RACER's hierarchical grid (hgrid) over the task box, kept up to date from the
   map's change sets. */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace ompl_scope
{
    /** \brief Settings of the hgrid (RACER's partitioning/ parameters). */
    struct RacerGridConfig
    {
        /** \brief Target edge of the level-1 cells in x and y (m); the box is cut into equal cells. */
        double cell_size{5.0};
        /** \brief A level-1 cell splits into four level-2 cells once it holds more free voxels. */
        int min_free{3000};
        /** \brief A cell is relevant while it holds at least this many unknown voxels (or a frontier). */
        int min_unknown{4000};
    };

    /** \brief RACER's hgrid (Zhou et al., T-RO 2023): level-1 cells of about cell_size in x and
        y spanning the task box's height; a level-1 cell whose free-voxel count exceeds min_free
        is replaced, for good, by its four level-2 quarters; a cell is relevant while its
        unknown count is at least min_unknown or a frontier cluster's mean lies in it. The counts
        are kept per quarter from the map's change sets (each changed voxel moves from the state
        the grid last saw to its current one), so that update() costs the changes, not the box.
        Cell ids: level 1 are 0 .. n1 - 1 (x-major over the xy cells), the quarters of level-1
        cell c are n1 + 4 c + k, k = qx + 2 qy. */
    class RacerGrid
    {
    public:
        /** \brief One cell of either level. */
        struct CellInfo
        {
            /** \brief 1 or 2. */
            int level{1};
            /** \brief The level-1 cell (itself at level 1). */
            int parent{-1};
            /** \brief Level-1 xy index. */
            Eigen::Vector2i index{0, 0};
            /** \brief xy extent (m). */
            Eigen::Vector2d min{0, 0}, max{0, 0};
            /** \brief Unknown and free voxels of the task box inside. */
            std::size_t unknown{0}, free{0};
            /** \brief Part of the current partition (level 1 until split, its quarters after). */
            bool active{false};
            /** \brief Ids of the frontier clusters whose mean lies inside (setFrontiers()). */
            std::vector<int> frontiers;
            /** \brief Mean of the unknown voxels' centres; the cell's centre when none are left. */
            Eigen::Vector3d center{0, 0, 0};
        };

        /** \brief Grid over map's task box, counted once from the map as it is. */
        RacerGrid(const ExplorationMap &map, const RacerGridConfig &config);
        /** \brief Moves the voxels of changed (linear indices; repeats allowed) to their current
            state, then splits the level-1 cells that passed min_free. */
        void update(const std::vector<std::size_t> &changed);
        /** \brief Assigns clusters (id, mean) to the active cell holding their mean (cleared first). */
        void setFrontiers(const std::vector<std::pair<int, Eigen::Vector3d>> &clusters);

        /** \brief Every cell, by id. */
        const std::vector<CellInfo> &cells() const { return cells_; }
        /** \brief Number of level-1 cells. */
        int levelOneCount() const { return n1_; }
        /** \brief Level-1 cells along x and y. */
        const Eigen::Vector2i &levelOneDims() const { return dims_; }
        /** \brief True when cell id is relevant (by its counts and frontiers; active or not). */
        bool relevant(int id) const;
        /** \brief Active relevant cells, by id. */
        std::vector<int> relevantCells() const;
        /** \brief The active cell holding p (xy clamped into the box). */
        int activeCellAt(const Eigen::Vector3d &p) const;
        /** \brief True when the level-1 cells of a and b are equal or adjacent (8-neighbourhood). */
        bool neighbours(int a, int b) const;
        /** \brief True when a and b are distinct level-2 quarters of one level-1 cell. */
        bool siblings(int a, int b) const;
        /** \brief The grid as a fresh count of map would give it, for checks (splits as here). */
        RacerGrid recount() const;

    private:
        int quarterOf(const Cell &c) const;
        void move(std::size_t voxel, Voxel from, Voxel to);
        void refreshQuarter(int quarter);
        void refresh(const std::vector<int> &quarters);

        const ExplorationMap &map_;
        RacerGridConfig config_;
        Eigen::Vector2i dims_{0, 0};
        int n1_{0};
        Eigen::Vector2d step_{0, 0};
        std::vector<CellInfo> cells_;
        // Per quarter (the level-2 id less n1): unknown count and the sum of the unknown voxels'
        // cell coordinates (integers, so that increments and a recount agree exactly).
        std::vector<std::int64_t> qUnknown_, qFree_;
        std::vector<Eigen::Matrix<std::int64_t, 3, 1>> qSum_;
        std::vector<std::uint8_t> seen_;  // the state each task-box voxel had at the last update
    };
}  // namespace ompl_scope
