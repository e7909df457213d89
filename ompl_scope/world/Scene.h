/* ompl_scope: ground truth of a scene: geometry, voxelised truth, FCL truth model. */
#pragma once

#include "ompl_scope/world/Grid.h"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace ompl_scope
{
    /** \brief Indexed triangle mesh in metres. */
    struct TriangleMesh
    {
        /** \brief Vertex positions. */
        std::vector<Eigen::Vector3d> vertices;
        /** \brief Vertex indices of each triangle. */
        std::vector<Eigen::Vector3i> triangles;
        /** \brief Appends an axis-aligned solid box as 12 triangles. */
        void addBox(const Eigen::Vector3d &min, const Eigen::Vector3d &max);
        /** \brief Appends another mesh. */
        void append(const TriangleMesh &other);
    };

    /** \brief Frame change of an EPEE scene: p_world = R^T (scale * p_mesh - t), with
        T_m_w = [R t; 0 1] mapping world to mesh (see shared/maps/README.md). */
    struct SceneTransform
    {
        /** \brief World-to-mesh transform as EPEE's yaml gives it. */
        Eigen::Matrix4d T_m_w{Eigen::Matrix4d::Identity()};
        /** \brief Factor applied to mesh coordinates before the transform. */
        double scale{1.0};
        /** \brief Maps a mesh-frame point to the world frame. */
        Eigen::Vector3d toWorld(const Eigen::Vector3d &p_mesh) const;
    };

    /** \brief Dense occupied / free truth at the map resolution, cast into by the sensor. */
    class TruthGrid
    {
    public:
        /** \brief All-free grid of the given geometry. */
        explicit TruthGrid(const GridGeometry &g = GridGeometry());
        /** \brief Grid geometry. */
        const GridGeometry &geometry() const { return geom_; }
        /** \brief True for an occupied inside cell; cells outside the grid are free. */
        bool occupied(const Cell &c) const { return geom_.inside(c) && occ_[geom_.index(c)] != 0; }
        /** \brief Occupancy of the cell holding p. */
        bool occupiedAt(const Eigen::Vector3d &p) const { return occupied(geom_.cellOf(p)); }
        /** \brief Marks cell c occupied (ignored outside). */
        void setOccupied(const Cell &c, bool occ = true)
        {
            if (geom_.inside(c))
                occ_[geom_.index(c)] = occ ? 1 : 0;
        }
        /** \brief Raw occupancy bytes, indexed by GridGeometry::index. */
        const std::vector<std::uint8_t> &data() const { return occ_; }
        /** \brief Number of occupied cells. */
        std::size_t countOccupied() const;
        /** \brief Dilates the occupied set by r cells (26-neighbourhood, r rounds). */
        void dilate(int r);

    private:
        GridGeometry geom_;
        std::vector<std::uint8_t> occ_;
    };

    /** \brief Marks every cell a triangle of mesh touches (conservative triangle/box overlap). */
    void voxelizeMesh(const TriangleMesh &mesh, TruthGrid &grid);

    /** \brief Marks the cell of every point. */
    void voxelizePoints(const std::vector<Eigen::Vector3d> &points, TruthGrid &grid);

    /** \brief Exact collision model of the truth on FCL, for the ground-truth audit. Built from the
        mesh when there is one (BVH of OBBRSS), otherwise from the occupied truth voxels (octree). */
    class FclTruthModel
    {
    public:
        /** \brief Model of a triangle mesh. */
        static std::shared_ptr<FclTruthModel> fromMesh(const TriangleMesh &mesh);
        /** \brief Model of the occupied voxels of a truth grid (cubes of the grid resolution). */
        static std::shared_ptr<FclTruthModel> fromGrid(const TruthGrid &grid);
        virtual ~FclTruthModel() = default;
        /** \brief True when a sphere of the given radius at p touches the truth (FCL collide). */
        virtual bool sphereCollides(const Eigen::Vector3d &p, double radius) const = 0;
    };

    /** \brief A loaded scene: truth grid, FCL model, and the source geometry when it is a mesh. */
    struct Scene
    {
        /** \brief Name (file stem or generator name). */
        std::string name;
        /** \brief Voxelised truth at the map resolution over the map bounds. */
        std::shared_ptr<TruthGrid> truth;
        /** \brief FCL model for the collision audit. */
        std::shared_ptr<FclTruthModel> fclModel;
        /** \brief The world-frame mesh (empty for point clouds and OctoMaps). */
        TriangleMesh mesh;
    };
}  // namespace ompl_scope
