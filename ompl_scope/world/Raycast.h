/* ompl_scope: 3-D DDA (Amanatides & Woo) over the cells of a GridGeometry. */
#pragma once

#include "ompl_scope/world/Grid.h"

#include <cmath>
#include <limits>

namespace ompl_scope
{
    /** \brief Visits, in order, every cell the segment a-b passes through (a's cell first, b's last),
        calling visit(const Cell&) -> bool; stops early when visit returns false. Cells outside the
        grid are visited too: the caller decides what they mean. Returns false if stopped early. */
    template <typename Visit>
    bool traverseCells(const GridGeometry &g, const Eigen::Vector3d &a, const Eigen::Vector3d &b, Visit &&visit)
    {
        Cell c = g.cellOf(a);
        const Cell last = g.cellOf(b);
        const Eigen::Vector3d d = b - a;
        int step[3];
        double tMax[3], tDelta[3];
        for (int i = 0; i < 3; ++i)
        {
            if (d[i] > 0)
            {
                step[i] = 1;
                tDelta[i] = g.res / d[i];
                tMax[i] = (g.origin[i] + (c[i] + 1) * g.res - a[i]) / d[i];
            }
            else if (d[i] < 0)
            {
                step[i] = -1;
                tDelta[i] = -g.res / d[i];
                tMax[i] = (g.origin[i] + c[i] * g.res - a[i]) / d[i];
            }
            else
            {
                step[i] = 0;
                tDelta[i] = tMax[i] = std::numeric_limits<double>::infinity();
            }
        }
        // The cell count bounds the loop even when rounding keeps us from hitting `last` exactly.
        int remaining = std::abs(last.x() - c.x()) + std::abs(last.y() - c.y()) + std::abs(last.z() - c.z());
        while (true)
        {
            if (!visit(c))
                return false;
            if (remaining-- <= 0)
                return true;
            int axis = (tMax[0] < tMax[1]) ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
            c[axis] += step[axis];
            tMax[axis] += tDelta[axis];
        }
    }
}  // namespace ompl_scope
