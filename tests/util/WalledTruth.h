/* Test helper: a ground truth at 0.1 m whose grid's outer voxels are walls, floor and ceiling,
   plus the full-height inner walls a predicate on the (x, y) cell names. */
#pragma once

#include "ompl_scope/world/Scene.h"

namespace ompl_scope::fixtures
{
    /** \brief Truth over b at 0.1 m: the outer shell occupied, and every column (x, y) with
        inner(x, y) true. */
    template <typename Inner>
    TruthGrid walledTruth(const Box3 &b, Inner &&inner)
    {
        TruthGrid t(GridGeometry::fromBox(b, 0.1));
        const Eigen::Vector3i d = t.geometry().dims;
        for (int z = 0; z < d.z(); ++z)
            for (int y = 0; y < d.y(); ++y)
                for (int x = 0; x < d.x(); ++x)
                    if (x == 0 || y == 0 || z == 0 || x == d.x() - 1 || y == d.y() - 1 || z == d.z() - 1 || inner(x, y))
                        t.setOccupied(Cell(x, y, z));
        return t;
    }
}  // namespace ompl_scope::fixtures
