/* ompl_scope: conservative voxelisation of triangle meshes and point clouds. */
#include "ompl_scope/world/Scene.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace ompl_scope
{
    namespace
    {
        /** \brief Separating-axis test (Akenine-Moeller) of a triangle, given relative to the box
            centre, against the closed box [-h, h]: 3 box normals, the triangle normal, 9 edge
            cross products. Touching counts as overlap. */
        bool triangleOverlapsBox(const Eigen::Vector3d &v0, const Eigen::Vector3d &v1, const Eigen::Vector3d &v2,
                                 const Eigen::Vector3d &h)
        {
            const Eigen::Vector3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
            const Eigen::Vector3d *v[3] = {&v0, &v1, &v2};
            // Edge cross axes: a = unit_i x e_j. Its projection radius of the box is
            // sum_k h_k |a_k|, and the triangle projects onto [min, max] of a.v.
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                {
                    Eigen::Vector3d a = Eigen::Vector3d::Unit(i).cross(e[j]);
                    const double p0 = a.dot(*v[0]), p1 = a.dot(*v[1]), p2 = a.dot(*v[2]);
                    const double r = h.dot(a.cwiseAbs());
                    if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r)
                        return false;
                }
            // Box face normals: the triangle's AABB against the box.
            for (int i = 0; i < 3; ++i)
                if (std::min({v0[i], v1[i], v2[i]}) > h[i] || std::max({v0[i], v1[i], v2[i]}) < -h[i])
                    return false;
            // Triangle plane: the box straddles it when the plane distance is within its radius.
            const Eigen::Vector3d n = e[0].cross(e[1]);
            return std::abs(n.dot(v0)) <= h.dot(n.cwiseAbs());
        }
    }  // namespace

    void voxelizeMesh(const TriangleMesh &mesh, TruthGrid &grid)
    {
        const GridGeometry &g = grid.geometry();
        // A face lying exactly on a cell boundary (the office floor top at z = 0, axis-aligned
        // walls) touches the closed boxes of the cells on both sides; marking both would thicken
        // every grid-aligned surface by a cell (5% of a 2 m task box for the floor alone). So each
        // vertex is nudged by eps onto the solid side: against the outward normal (STL winding)
        // along axes the face crosses, and towards the centroid along axes it is parallel to (so
        // its edges stay within the solid's extent). Either side of a boundary stops a DDA ray,
        // which visits both cells of a boundary it crosses; an inward-wound face only costs a
        // cell of thickness. eps (10 um at 0.1 m) absorbs the float rounding of STL coordinates
        // (the office wall meant for x = 15 is at 14.99999994) and is far below what a ray resolves;
        // a DDA may thus meet a face up to eps later than the exact hit.
        const double eps = 1e-4 * g.res;
        const Eigen::Vector3d h = Eigen::Vector3d::Constant(0.5 * g.res);
        for (const Eigen::Vector3i &t : mesh.triangles)
        {
            Eigen::Vector3d v[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
            const Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]).normalized();
            const Eigen::Vector3d centroid = (v[0] + v[1] + v[2]) / 3.0;
            for (int i = 0; i < 3; ++i)
            {
                const bool parallel = !(std::abs(n[i]) > 1e-9);  // also catches degenerate triangles
                for (Eigen::Vector3d &p : v)
                    if (!parallel)
                        p[i] -= n[i] > 0 ? eps : -eps;
                    else if (p[i] != centroid[i])
                        p[i] += p[i] < centroid[i] ? eps : -eps;
            }
            const Eigen::Vector3d &a = v[0], &b = v[1], &c = v[2];
            const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
            // Cells whose closed box can meet the triangle's AABB, clipped to the grid.
            CellBox cb;
            cb.extend(g.cellOf(lo));
            cb.extend(g.cellOf(hi));
            cb = cb.clipped(g);
            if (cb.empty())
                continue;
            for (int k = cb.min.z(); k <= cb.max.z(); ++k)
                for (int j = cb.min.y(); j <= cb.max.y(); ++j)
                    for (int i = cb.min.x(); i <= cb.max.x(); ++i)
                    {
                        const Cell cell(i, j, k);
                        const Eigen::Vector3d o = g.center(cell);
                        if (triangleOverlapsBox(a - o, b - o, c - o, h))
                            grid.setOccupied(cell);
                    }
        }
    }

    void voxelizePoints(const std::vector<Eigen::Vector3d> &points, TruthGrid &grid)
    {
        for (const Eigen::Vector3d &p : points)
            grid.setOccupied(grid.geometry().cellOf(p));
    }
}  // namespace ompl_scope
