#include "ompl_scope/mapping/OctomapMirror.h"

#include "ompl_scope/util/AtomicFile.h"

#include <octomap/OcTree.h>

#include <cmath>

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
        bool any = false;
        for (std::size_t i : update.changed)
        {
            if (map_.state(i) != Voxel::Occupied)
                continue;
            const Eigen::Vector3d c = g.center(g.cellOfIndex(i)) - offset_;
            tree_->setNodeValue(octomap::point3d((float)c.x(), (float)c.y(), (float)c.z()), hit, true);
            any = true;
        }
        if (any)
        {
            tree_->updateInnerOccupancy();
            ++revision_;
        }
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
        writeFileAtomically(path, [&](std::ostream &os) {
            if (!full.writeBinary(os))
                throw std::runtime_error(path + ": OctoMap writeBinary failed");
        });
    }
}  // namespace ompl_scope
