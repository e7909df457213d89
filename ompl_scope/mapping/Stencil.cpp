#include "ompl_scope/mapping/Stencil.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    namespace
    {
        // Squared distance from point p to the box of the cell at offset o (cells of edge res, the
        // centre of offset 0 at the origin).
        double boxDistance2(const Eigen::Vector3d &p, const Cell &o, double res)
        {
            const Eigen::Vector3d c = o.cast<double>() * res;
            const Eigen::Vector3d gap = ((p - c).cwiseAbs().array() - 0.5 * res).cwiseMax(0.0);
            return gap.squaredNorm();
        }
    }  // namespace

    std::vector<Cell> sphereStencil(double r, double res)
    {
        std::vector<Cell> out;
        const int m = (int)std::ceil(r / res + 0.5);
        for (int z = -m; z <= m; ++z)
            for (int y = -m; y <= m; ++y)
                for (int x = -m; x <= m; ++x)
                    if (boxDistance2(Eigen::Vector3d::Zero(), Cell(x, y, z), res) < r * r)
                        out.emplace_back(x, y, z);
        return out;
    }

    std::vector<Cell> stepStencil(const Cell &d, double r, double res, const std::vector<Cell> &sphere)
    {
        const auto inSphere = [&sphere](const Cell &o)
        { return std::find(sphere.begin(), sphere.end(), o) != sphere.end(); };
        const Eigen::Vector3d b = d.cast<double>() * res;
        std::vector<Cell> out;
        const int m = (int)std::ceil(r / res + 0.5) + 1;
        for (int z = -m; z <= m; ++z)
            for (int y = -m; y <= m; ++y)
                for (int x = -m; x <= m; ++x)
                {
                    const Cell o(x, y, z);
                    if (inSphere(o) || inSphere(o - d))
                        continue;
                    // The distance to a box is convex along the segment: ternary search for its minimum.
                    double lo = 0.0, hi = 1.0;
                    for (int it = 0; it < 100; ++it)
                    {
                        const double t1 = lo + (hi - lo) / 3, t2 = hi - (hi - lo) / 3;
                        if (boxDistance2(b * t1, o, res) < boxDistance2(b * t2, o, res))
                            hi = t2;
                        else
                            lo = t1;
                    }
                    // Overlap as sphereStencil counts it (strictly closer than r); the hair below r
                    // keeps cells at exactly r (a face the capsule runs along) out, as there.
                    if (std::sqrt(boxDistance2(b * (0.5 * (lo + hi)), o, res)) < r * (1.0 - 1e-9))
                        out.push_back(o);
                }
        return out;
    }
}  // namespace ompl_scope
