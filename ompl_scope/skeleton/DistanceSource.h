/* ompl_scope: what the skeleton graph reads: a clearance value per cell of a dense grid. */
#pragma once

#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/world/Grid.h"

#include <cstddef>
#include <functional>
#include <utility>

namespace ompl_scope
{
    /** \brief Clearance (m) per cell of a dense grid: the skeleton graph's only view of the map, so
        it can be built from the simulator's ESDF, from an OctoMap/occupancy grid's EDT, or from a
        hand-made field in a test. */
    class DistanceSource
    {
    public:
        virtual ~DistanceSource() = default;
        /** \brief Geometry of the fine grid. */
        virtual const GridGeometry &geometry() const = 0;
        /** \brief Distance (m) from cell c's centre to the nearest obstacle (0 outside the grid). */
        virtual double distance(const Cell &c) const = 0;
        /** \brief distance(c + (0, 0, k step)) for k < count into out[k stride] (step > 0); sources
            that can read a column faster than cell by cell override it. */
        virtual void distances(const Cell &c, int step, int count, double *out, std::ptrdiff_t stride) const
        {
            for (int k = 0; k < count; ++k)
                out[k * stride] = distance(Cell(c.x(), c.y(), c.z() + k * step));
        }
    };

    /** \brief Adapter for mapping/Esdf. */
    class EsdfDistanceSource : public DistanceSource
    {
    public:
        /** \brief Reads esdf (must outlive the adapter). */
        EsdfDistanceSource(const Esdf &esdf, const GridGeometry &geom) : esdf_(esdf), geom_(geom) {}
        /** \brief Geometry of the ESDF's grid. */
        const GridGeometry &geometry() const override { return geom_; }
        /** \brief ESDF value at c. */
        double distance(const Cell &c) const override { return esdf_.distance(c); }
        /** \brief ESDF values along a column (Esdf::distances). */
        void distances(const Cell &c, int step, int count, double *out, std::ptrdiff_t stride) const override
        {
            esdf_.distances(c, step, count, out, stride);
        }

    private:
        const Esdf &esdf_;
        GridGeometry geom_;
    };

    /** \brief Any callable over cells (hand-made fields, dense occupancy grids with their own EDT). */
    class FunctionDistanceSource : public DistanceSource
    {
    public:
        /** \brief Field fn over geom. */
        FunctionDistanceSource(const GridGeometry &geom, std::function<double(const Cell &)> fn)
          : geom_(geom), fn_(std::move(fn))
        {
        }
        /** \brief Geometry of the field. */
        const GridGeometry &geometry() const override { return geom_; }
        /** \brief fn(c) inside the grid, 0 outside. */
        double distance(const Cell &c) const override { return geom_.inside(c) ? fn_(c) : 0.0; }

    private:
        GridGeometry geom_;
        std::function<double(const Cell &)> fn_;
    };
}  // namespace ompl_scope
