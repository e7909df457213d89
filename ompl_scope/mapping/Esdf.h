/* ompl_scope: incremental Euclidean distance field of the exploration map (dynamicEDT3D). */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"

#include <memory>

class DynamicEDT3D;

namespace ompl_scope
{
    /** \brief Distance (m) from each cell centre to the nearest non-free cell centre (occupied or
        unknown: planning happens in known free space only), clamped at maxDist. Wraps dynamicEDT3D's
        DynamicEDT3D on the dense grid and feeds it only the cells each MapUpdate changed, so the
        brushfire work stays inside the changed region. */
    class Esdf
    {
    public:
        /** \brief Field over map's grid, saturating at maxDist metres. */
        Esdf(const ExplorationMap &map, double maxDist = 2.0);
        ~Esdf();
        /** \brief Back to all unknown (distance 0 everywhere). */
        void reset();
        /** \brief Applies the cells of update and re-propagates distances. */
        void update(const MapUpdate &update);
        /** \brief Distance at cell c (0 outside the grid). */
        double distance(const Cell &c) const;
        /** \brief Distance at the cell holding p. */
        double distanceAt(const Eigen::Vector3d &p) const { return distance(map_.geometry().cellOf(p)); }
        /** \brief Saturation distance (m). */
        double maxDistance() const { return maxDist_; }
        /** \brief AABB of the cells whose distance may have changed in the last update. */
        const CellBox &changedBox() const { return changed_; }

    private:
        const ExplorationMap &map_;
        double maxDist_;
        std::unique_ptr<DynamicEDT3D> edt_;
        CellBox changed_;
    };
}  // namespace ompl_scope
