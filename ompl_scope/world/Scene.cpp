/* ompl_scope: mesh helpers, frame change, truth grid and the reachable-volume measure. */
#include "ompl_scope/world/Scene.h"

#include <Eigen/Dense>
#include <algorithm>
#include <numeric>

namespace ompl_scope
{
    void TriangleMesh::addBox(const Eigen::Vector3d &min, const Eigen::Vector3d &max)
    {
        const int base = (int)vertices.size();
        // Corner v has x from bit 0, y from bit 1, z from bit 2.
        for (int v = 0; v < 8; ++v)
            vertices.emplace_back((v & 1) ? max.x() : min.x(), (v & 2) ? max.y() : min.y(),
                                  (v & 4) ? max.z() : min.z());
        // Two triangles per face, wound so that normals point outwards.
        static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                        {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        for (const auto &f : faces)
        {
            triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
            triangles.emplace_back(base + f[0], base + f[2], base + f[3]);
        }
    }

    void TriangleMesh::append(const TriangleMesh &other)
    {
        const int base = (int)vertices.size();
        vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
        triangles.reserve(triangles.size() + other.triangles.size());
        for (const auto &t : other.triangles)
            triangles.push_back(t + Eigen::Vector3i::Constant(base));
    }

    Eigen::Vector3d SceneTransform::toWorld(const Eigen::Vector3d &p_mesh) const
    {
        const Eigen::Matrix3d R = T_m_w.topLeftCorner<3, 3>();
        const Eigen::Vector3d t = T_m_w.topRightCorner<3, 1>();
        // T_m_w maps world to mesh, so its inverse (R^T, -R^T t) maps mesh to world.
        return R.transpose() * (scale * p_mesh - t);
    }

    TruthGrid::TruthGrid(const GridGeometry &g) : geom_(g), occ_(g.size(), 0) {}

    std::size_t TruthGrid::countOccupied() const
    {
        return (std::size_t)std::count_if(occ_.begin(), occ_.end(), [](std::uint8_t v) { return v != 0; });
    }

    void TruthGrid::dilate(int r)
    {
        if (r <= 0 || occ_.empty())
            return;
        // r rounds of 26-neighbour dilation equal one dilation by the (2r+1)^3 cube, which is
        // separable: a sliding-window "any" along x, then y, then z. O(cells) per axis.
        const std::size_t stride[3] = {1, (std::size_t)geom_.dims.x(), (std::size_t)geom_.dims.x() * geom_.dims.y()};
        std::vector<std::uint8_t> out(occ_.size());
        std::vector<int> line;
        for (int axis = 0; axis < 3; ++axis)
        {
            const int n = geom_.dims[axis];
            const std::size_t s = stride[axis];
            line.resize(n);
            for (std::size_t start = 0; start < occ_.size(); ++start)
            {
                // Visit each line once: start cells have coordinate 0 along the axis.
                if ((start / s) % n != 0)
                    continue;
                // Window count of occupied cells in [i-r, i+r].
                int count = 0;
                for (int i = 0; i < std::min(r, n); ++i)
                    count += occ_[start + i * s] != 0;
                for (int i = 0; i < n; ++i)
                {
                    if (i + r < n)
                        count += occ_[start + (i + r) * s] != 0;
                    if (i - r - 1 >= 0)
                        count -= occ_[start + (i - r - 1) * s] != 0;
                    out[start + i * s] = count > 0 ? 1 : 0;
                }
            }
            occ_.swap(out);
        }
    }
}  // namespace ompl_scope
