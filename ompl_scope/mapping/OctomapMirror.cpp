#include "ompl_scope/mapping/OctomapMirror.h"

#include "ompl_scope/util/AtomicFile.h"

#include <octomap/OcTree.h>

#include <algorithm>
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
        // Cells go in by blocks aligned to the tree's nodes of kBlock^3 leaves, each set with
        // inner-node updates and pruning on (lazy_eval off), so every block is pruned as soon as
        // it is complete: the tree never holds much more than its pruned self and one block, where
        // a lazy fill holds every known cell as a leaf before prune().
        const int kBlock = 32;
        const Eigen::Vector3d c0 = g.center(Cell::Zero()) - offset_;
        const octomap::OcTreeKey k0 = full.coordToKey(octomap::point3d((float)c0.x(), (float)c0.y(), (float)c0.z()));
        Cell first, last;
        for (int a = 0; a < 3; ++a)
        {
            first[a] = k0[a] / kBlock;
            last[a] = (k0[a] + g.dims[a] - 1) / kBlock;
        }
        auto range = [&](int a, int b, int &lo, int &hi)
        {
            lo = std::max(0, b * kBlock - (int)k0[a]);
            hi = std::min(g.dims[a], (b + 1) * kBlock - (int)k0[a]);
        };
        Cell lo, hi;
        for (int bz = first.z(); bz <= last.z(); ++bz)
            for (int by = first.y(); by <= last.y(); ++by)
                for (int bx = first.x(); bx <= last.x(); ++bx)
                {
                    range(0, bx, lo.x(), hi.x());
                    range(1, by, lo.y(), hi.y());
                    range(2, bz, lo.z(), hi.z());
                    for (int z = lo.z(); z < hi.z(); ++z)
                        for (int y = lo.y(); y < hi.y(); ++y)
                            for (int x = lo.x(); x < hi.x(); ++x)
                            {
                                const Cell cell(x, y, z);
                                const Voxel v = map_.state(cell);
                                if (v == Voxel::Unknown)
                                    continue;
                                const Eigen::Vector3d c = g.center(cell) - offset_;
                                full.setNodeValue(octomap::point3d((float)c.x(), (float)c.y(), (float)c.z()),
                                                  v == Voxel::Occupied ? hit : miss, false);
                            }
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
