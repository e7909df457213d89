/* ompl_scope: an OctoMap kept equal to the dense exploration map, for FCL and for writing map.bt. */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"

#include <memory>
#include <string>

namespace octomap
{
    class OcTree;
}

namespace ompl_scope
{
    /** \brief OctoMap mirror of an ExplorationMap. apply() copies the cells of each MapUpdate that
        became occupied (FCL's collide only looks at occupied leaves, and mirroring the far more
        numerous free cells costs ~2 us each, more than the whole dense update) and refreshes the
        occupancy of the inner nodes above them, which FCL's traversal needs (only those: a
        whole-tree updateInnerOccupancy() per frame cost more than the dense update; the values
        are the same, as the tree is never pruned). writeBinary() writes the full map (free and
        occupied) by building a complete tree from the dense grid once. */
    class OctomapMirror
    {
    public:
        /** \brief Empty tree at the map's resolution. */
        explicit OctomapMirror(const ExplorationMap &map);
        ~OctomapMirror();
        /** \brief Copies the changed cells of update into the tree. */
        void apply(const MapUpdate &update);
        /** \brief The tree (shared so FCL can hold it). */
        std::shared_ptr<octomap::OcTree> tree() const { return tree_; }
        /** \brief Writes the tree as a binary .bt file (atomically). */
        void writeBinary(const std::string &path) const;
        /** \brief Empties the tree. */
        void reset();
        /** \brief World position of the tree's frame. OctoMap's cells sit on multiples of the
            resolution; when the map origin is not on that lattice, cells are stored shifted by
            -offset() so each lands on one OctoMap cell, and users place the tree at offset(). */
        const Eigen::Vector3d &offset() const { return offset_; }
        /** \brief Incremented on every apply(); FCL users rebuild their object when it changes. */
        std::size_t revision() const { return revision_; }

    private:
        const ExplorationMap &map_;
        std::shared_ptr<octomap::OcTree> tree_;
        std::size_t revision_{0};
        Eigen::Vector3d offset_{0, 0, 0};
    };
}  // namespace ompl_scope
