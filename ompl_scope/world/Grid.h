/* ompl_scope: dense voxel-grid geometry shared by the truth and the exploration map. */
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace ompl_scope
{
    namespace detail
    {
        /** (int)std::floor(x) for finite x in int range, without the libm call (cell lookups are
            on every ray's hot path). */
        inline int floorInt(double x)
        {
            const int i = (int)x;
            return i - (x < (double)i ? 1 : 0);
        }
    }  // namespace detail

    /** \brief Axis-aligned box [min, max] in metres. */
    struct Box3
    {
        /** \brief Lower corner. */
        Eigen::Vector3d min{0, 0, 0};
        /** \brief Upper corner. */
        Eigen::Vector3d max{0, 0, 0};
        /** \brief True when p lies inside (boundary included). */
        bool contains(const Eigen::Vector3d &p) const
        {
            return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
        }
        /** \brief Volume in m^3 (0 when inverted). */
        double volume() const
        {
            Eigen::Vector3d d = (max - min).cwiseMax(0.0);
            return d.x() * d.y() * d.z();
        }
        /** \brief True when every max exceeds its min. */
        bool valid() const { return (max.array() > min.array()).all(); }
    };

    /** \brief Integer cell coordinates. */
    using Cell = Eigen::Vector3i;

    /** \brief Geometry of a dense voxel grid: origin (min corner), resolution, dimensions.
        Cell (i,j,k) spans [origin + res*(i,j,k), origin + res*(i+1,j+1,k+1)). Linear index
        is i + dims.x * (j + dims.y * k). */
    struct GridGeometry
    {
        /** \brief Minimum corner of cell (0,0,0). */
        Eigen::Vector3d origin{0, 0, 0};
        /** \brief Edge length of a cell in metres. */
        double res{0.1};
        /** \brief Number of cells along x, y, z. */
        Eigen::Vector3i dims{0, 0, 0};

        /** \brief Grid covering box with cells of size res. The origin is box.min rounded down to a
            multiple of res (so cells line up with OctoMap's lattice); dims are rounded up. */
        static GridGeometry fromBox(const Box3 &box, double res)
        {
            GridGeometry g;
            for (int a = 0; a < 3; ++a)
                g.origin[a] = res * std::floor(box.min[a] / res + 1e-9);
            g.res = res;
            Eigen::Vector3d n = (box.max - g.origin) / res;
            g.dims = Eigen::Vector3i((int)std::ceil(n.x() - 1e-9), (int)std::ceil(n.y() - 1e-9),
                                     (int)std::ceil(n.z() - 1e-9));
            return g;
        }
        /** \brief Total number of cells. */
        std::size_t size() const { return (std::size_t)dims.x() * dims.y() * dims.z(); }
        /** \brief True when c lies in the grid. */
        bool inside(const Cell &c) const
        {
            return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < dims.x() && c.y() < dims.y() && c.z() < dims.z();
        }
        /** \brief Cell containing point p (may be outside the grid). */
        Cell cellOf(const Eigen::Vector3d &p) const
        {
            const Eigen::Vector3d q = (p - origin) / res;
            return Cell(detail::floorInt(q.x()), detail::floorInt(q.y()), detail::floorInt(q.z()));
        }
        /** \brief Centre of cell c in metres. */
        Eigen::Vector3d center(const Cell &c) const
        {
            return origin + res * (c.cast<double>() + Eigen::Vector3d::Constant(0.5));
        }
        /** \brief Linear index of an inside cell. */
        std::size_t index(const Cell &c) const
        {
            return (std::size_t)c.x() + (std::size_t)dims.x() * ((std::size_t)c.y() + (std::size_t)dims.y() * c.z());
        }
        /** \brief Cell of a linear index. */
        Cell cellOfIndex(std::size_t i) const
        {
            int x = (int)(i % dims.x());
            std::size_t r = i / dims.x();
            return Cell(x, (int)(r % dims.y()), (int)(r / dims.y()));
        }
        /** \brief Box covered by the grid. */
        Box3 bounds() const { return Box3{origin, origin + res * dims.cast<double>()}; }
    };

    /** \brief Axis-aligned box of cells, inclusive; empty when any min > max. */
    struct CellBox
    {
        /** \brief Lower cell (inclusive). */
        Cell min{Cell::Constant(1 << 30)};
        /** \brief Upper cell (inclusive). */
        Cell max{Cell::Constant(-(1 << 30))};
        /** \brief True when no cell is inside. */
        bool empty() const { return (min.array() > max.array()).any(); }
        /** \brief Grow to include c. */
        void extend(const Cell &c)
        {
            min = min.cwiseMin(c);
            max = max.cwiseMax(c);
        }
        /** \brief Grow to include another box. */
        void extend(const CellBox &b)
        {
            if (b.empty())
                return;
            min = min.cwiseMin(b.min);
            max = max.cwiseMax(b.max);
        }
        /** \brief Grow by m cells on each side (per axis). */
        CellBox inflated(const Cell &m) const
        {
            if (empty())
                return *this;
            return CellBox{min - m, max + m};
        }
        /** \brief Intersection with the grid's extent. */
        CellBox clipped(const GridGeometry &g) const
        {
            if (empty())
                return *this;
            return CellBox{min.cwiseMax(Cell::Zero()), max.cwiseMin(g.dims - Cell::Ones())};
        }
        /** \brief True when c is inside. */
        bool contains(const Cell &c) const
        {
            return (c.array() >= min.array()).all() && (c.array() <= max.array()).all();
        }
    };
}  // namespace ompl_scope
