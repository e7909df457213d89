#include "ompl_scope/mapping/OctomapMirror.h"

#include "ompl_scope/util/AtomicFile.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <vector>

namespace ompl_scope
{
    OctomapMirror::OctomapMirror(const ExplorationMap &map)
      : map_(map), tree_(std::make_shared<octomap::OcTree>(map.geometry().res))
    {
        const GridGeometry &g = map.geometry();
        for (int a = 0; a < 3; ++a)
            offset_[a] = g.origin[a] - g.res * std::round(g.origin[a] / g.res);
    }

    OctomapMirror::~OctomapMirror() = default;

    void OctomapMirror::reset()
    {
        tree_->clear();
        ++revision_;
    }

    void OctomapMirror::apply(const MapUpdate &update)
    {
        const GridGeometry &g = map_.geometry();
        const float hit = tree_->getClampingThresMaxLog();
        std::vector<octomap::OcTreeKey> keys;  // of the leaves set now
        for (std::size_t i : update.changed)
        {
            if (map_.state(i) != Voxel::Occupied)
                continue;
            const Eigen::Vector3d c = g.center(g.cellOfIndex(i)) - offset_;
            octomap::OcTreeKey key;
            if (!tree_->coordToKeyChecked(octomap::point3d((float)c.x(), (float)c.y(), (float)c.z()), key))
                continue;
            tree_->setNodeValue(key, hit, true);
            keys.push_back(key);
        }
        if (keys.empty())
            return;
        // The inner nodes on the paths of the new leaves, bottom up, leaf by leaf: the values
        // updateInnerOccupancy() would give, in time proportional to the change instead of the tree.
        const unsigned depth = tree_->getTreeDepth();
        std::vector<octomap::OcTreeNode *> path(depth);
        for (const octomap::OcTreeKey &key : keys)
        {
            octomap::OcTreeNode *n = tree_->getRoot();
            for (unsigned d = 0; d < depth; ++d)
            {
                path[d] = n;
                n = tree_->getNodeChild(n, octomap::computeChildIdx(key, (int)(depth - 1 - d)));
            }
            for (unsigned d = depth; d-- > 0;)
                path[d]->updateOccupancyChildren();
        }
        ++revision_;
    }

    void OctomapMirror::writeBinary(const std::string &path) const
    {
        const GridGeometry &g = map_.geometry();
        octomap::OcTree full(g.res);
        const float hit = full.getClampingThresMaxLog(), miss = full.getClampingThresMinLog();
        for (std::size_t i = 0; i < g.size(); ++i)
        {
            const Voxel v = map_.state(i);
            if (v == Voxel::Unknown)
                continue;
            const Eigen::Vector3d c = g.center(g.cellOfIndex(i)) - offset_;
            full.setNodeValue(octomap::point3d((float)c.x(), (float)c.y(), (float)c.z()),
                              v == Voxel::Occupied ? hit : miss, true);
        }
        full.updateInnerOccupancy();
        full.prune();
        writeFileAtomically(path,
                            [&](std::ostream &os)
                            {
                                if (!full.writeBinary(os))
                                    throw std::runtime_error(path + ": OctoMap writeBinary failed");
                            });
    }
}  // namespace ompl_scope
