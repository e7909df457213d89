/* ompl_scope: the cell offsets a vehicle sphere overlaps, at a cell centre and swept along one
   lattice step (the O(1) clearance tests of ExplorationMap). */
#pragma once

#include "ompl_scope/world/Grid.h"

#include <vector>

namespace ompl_scope
{
    /** \brief Offsets o of the cells whose box a sphere of radius r at a cell centre overlaps
        (box distance < r), for cells of edge res. */
    std::vector<Cell> sphereStencil(double r, double res);

    /** \brief Offsets (from the start cell) of the cells that the capsule of radius r swept from
        a cell centre to the centre of its neighbour d (d in {-1, 0, 1}^3, not 0) overlaps but
        neither end's sphere stencil does. On an axis step the list is empty (the nearest point
        of any box to the segment is a centre); on a diagonal step the middle of the segment can
        come closer to a side cell than either centre: cell-box distances on the lattice come in
        steps of half a cell, so it depends on r (none at r = 0.2 m and 0.1 m cells, some at 0.15
        and 0.25 m). */
    std::vector<Cell> stepStencil(const Cell &d, double r, double res, const std::vector<Cell> &sphere);

    /** \brief Index 0-26 of a lattice direction d in {-1, 0, 1}^3. */
    inline int stepIndex(const Cell &d)
    {
        return (d.x() + 1) + 3 * (d.y() + 1) + 9 * (d.z() + 1);
    }
}  // namespace ompl_scope
