#include "ompl_scope/collision/MapValidityChecker.h"

#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/mapping/Esdf.h"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include <ompl/base/SpaceInformation.h>

#include <cmath>

namespace ob = ompl::base;

namespace ompl_scope
{
    struct MapValidityChecker::FclState
    {
        std::size_t revision{(std::size_t)-1};
        std::unique_ptr<fcl::CollisionObjectd> octree;
        std::unique_ptr<fcl::CollisionObjectd> sphere;
    };

    MapValidityChecker::MapValidityChecker(const ob::SpaceInformationPtr &si, const ExplorationMap &map,
                                           OctomapMirror &mirror, double radius)
      : ob::StateValidityChecker(si), map_(map), mirror_(mirror), radius_(radius), fcl_(new FclState)
    {
        fcl_->sphere = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(radius));
    }

    MapValidityChecker::~MapValidityChecker() = default;

    bool MapValidityChecker::isValid(const ob::State *s) const
    {
        return isValid(statePosition(s));
    }

    bool MapValidityChecker::isValid(const Eigen::Vector3d &p) const
    {
        // The dense test covers unknown space (which FCL calls free) and is cheap; FCL then
        // confirms against the occupied leaves of the mirror.
        if (!map_.sphereFree(p, radius_))
            return false;
        return !fclCollides(p);
    }

    bool MapValidityChecker::fclCollides(const Eigen::Vector3d &p) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (fcl_->revision != mirror_.revision())
        {
            // fcl::OcTree keeps a live pointer but copies thresholds and bounds at construction.
            auto geom = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(mirror_.tree()));
            fcl_->octree = std::make_unique<fcl::CollisionObjectd>(geom);
            fcl_->octree->setTranslation(mirror_.offset());
            fcl_->octree->computeAABB();
            fcl_->revision = mirror_.revision();
        }
        if (mirror_.tree()->size() == 0)
            return false;
        ++fclQueries_;
        fcl_->sphere->setTranslation(p);
        fcl_->sphere->computeAABB();
        fcl::CollisionRequestd req(1, false);
        fcl::CollisionResultd res;
        fcl::collide(fcl_->sphere.get(), fcl_->octree.get(), req, res);
        return res.isCollision();
    }

    bool MapValidityChecker::segmentFreeInGrid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
    {
        return segmentFree(a, b, nullptr);
    }

    bool MapValidityChecker::segmentFreeInGrid(const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                               const Esdf &field) const
    {
        return segmentFree(a, b, &field);
    }

    double MapValidityChecker::freeRadius(const Eigen::Vector3d &p, const Esdf &field) const
    {
        // The nearest non-free centre is at least d from the centre of p's cell; a cell's box
        // reaches half its diagonal beyond its centre. Half a cell more absorbs the field's
        // rounding. Cells outside the grid are occupied and not in the field: the ball stays inside.
        const GridGeometry &g = map_.geometry();
        const Cell c = g.cellOf(p);
        const double d = field.distance(c);
        if (d <= 0.0)
            return 0.0;
        const double rho = d - (p - g.center(c)).norm() - (0.5 * std::sqrt(3.0) + 0.5) * g.res;
        const Eigen::Vector3d hi = g.origin + g.res * g.dims.cast<double>();
        return std::min({rho, (p - g.origin).minCoeff(), (hi - p).minCoeff()});
    }

    bool MapValidityChecker::segmentFree(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Esdf *field) const
    {
        const GridGeometry &g = map_.geometry();
        const Cell ca = g.cellOf(a), cb = g.cellOf(b);
        // Exact centres along the way only on lattice directions (each axis moves 0 or n cells).
        const Cell delta = (cb - ca).cwiseAbs();
        const int m = std::max(1, delta.maxCoeff());
        bool centres = (g.center(ca) - a).squaredNorm() < 1e-12 && (g.center(cb) - b).squaredNorm() < 1e-12;
        for (int i = 0; i < 3 && centres; ++i)
            centres = delta[i] == 0 || delta[i] == m;
        if (centres && map_.clearanceRadius() == radius_)
        {
            // Centre to centre in lattice steps: the spheres at the centres (O(1) each) and the
            // cells the capsule between two centres adds on a diagonal step.
            const Cell d = (cb - ca).cwiseSign();
            Cell c = ca;
            for (int i = 0; i <= m; ++i, c += d)
                if (!map_.cellSafe(c) || (i < m && !map_.stepSafe(c, d)))
                    return false;
            return true;
        }
        // Samples at most half a voxel apart; a sphere of radius R = sqrt(r^2 + (s/2)^2) at each
        // covers the capsule of radius r between it and its neighbours (s the spacing): with r at
        // the samples only, a corner between two samples could be grazed by up to 1.6 mm. The
        // ends keep radius r (a state valid at r can be left), with samples 1 mm inside each end.
        const double len = (b - a).norm();
        const int n = std::max(1, (int)std::ceil(len / (0.5 * g.res)));
        // A sphere (centre p at arc length t, radius R) inside the last ball the field certified
        // free (centre at arc length tBall, radius rho) is free; otherwise the field is asked for a
        // new ball, and only a sphere it cannot vouch for is scanned cell by cell.
        double tBall = 0.0, rho = -1.0;
        auto sphereFree = [&](const Eigen::Vector3d &p, double t, double R)
        {
            if (field != nullptr)
            {
                if (std::abs(t - tBall) + R <= rho)
                    return true;
                const double r = freeRadius(p, *field);
                if (r >= R)
                {
                    tBall = t;
                    rho = r;
                    return true;
                }
            }
            return map_.sphereFree(p, R);
        };
        if (!sphereFree(a, 0.0, radius_) || !sphereFree(b, len, radius_))
            return false;
        if (len < 1e-9)
            return true;
        const double eps = std::min(1e-3, 0.25 * len), s = len / n;
        const double rIn = std::sqrt(radius_ * radius_ + 0.25 * s * s);
        const Eigen::Vector3d u = (b - a) / len;
        if (!sphereFree(a + eps * u, eps, rIn) || !sphereFree(b - eps * u, len - eps, rIn))
            return false;
        for (int i = 1; i < n; ++i)
            if (!sphereFree(a + (b - a) * ((double)i / n), len * ((double)i / n), rIn))
                return false;
        return true;
    }

    std::optional<Eigen::Vector3d> MapValidityChecker::searchStart(const Eigen::Vector3d &p, double escape) const
    {
        const Eigen::Vector3d s = snapToCell(p);
        if (segmentFreeInGrid(p, s))
            return s;
        const GridGeometry &g = map_.geometry();
        const bool pFree = isFreeInGrid(p);
        const Cell c0 = g.cellOf(p);
        const int k = std::max(1, (int)std::ceil(escape / g.res));
        std::optional<Eigen::Vector3d> best;
        double bestD2 = escape * escape;
        for (int dz = -k; dz <= k; ++dz)
            for (int dy = -k; dy <= k; ++dy)
                for (int dx = -k; dx <= k; ++dx)
                {
                    const Cell c(c0.x() + dx, c0.y() + dy, c0.z() + dz);
                    if (!g.inside(c))
                        continue;
                    const Eigen::Vector3d q = g.center(c);
                    const double d2 = (q - p).squaredNorm();
                    // Ties broken by scan order, so the choice is deterministic.
                    if (d2 >= bestD2 || !isFreeInGrid(q) || (pFree && !segmentFreeInGrid(p, q)))
                        continue;
                    bestD2 = d2;
                    best = q;
                }
        return best;
    }

    bool MapValidityChecker::segmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
    {
        // The dense map decides (segmentFreeInGrid covers the swept sphere); FCL confirms at the samples.
        if (!segmentFreeInGrid(a, b))
            return false;
        const double step = 0.5 * map_.geometry().res;
        const int n = std::max(1, (int)std::ceil((b - a).norm() / step));
        for (int i = 0; i <= n; ++i)
            if (fclCollides(a + (b - a) * ((double)i / n)))
                return false;
        return true;
    }

    MapMotionValidator::MapMotionValidator(const ob::SpaceInformationPtr &si,
                                           std::shared_ptr<const MapValidityChecker> checker)
      : ob::MotionValidator(si), checker_(std::move(checker))
    {
    }

    bool MapMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2) const
    {
        const bool ok = checker_->segmentValid(statePosition(s1), statePosition(s2));
        if (ok)
            ++valid_;
        else
            ++invalid_;
        return ok;
    }

    bool MapMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2,
                                         std::pair<ob::State *, double> &lastValid) const
    {
        const Eigen::Vector3d a = statePosition(s1), b = statePosition(s2);
        const double step = 0.5 * checker_->resolution();
        const int n = std::max(1, (int)std::ceil((b - a).norm() / step));
        for (int i = 1; i <= n; ++i)
        {
            const double f = (double)i / n;
            if (!checker_->isValid(a + (b - a) * f))
            {
                const double fl = (double)(i - 1) / n;
                if (lastValid.first != nullptr)
                    si_->getStateSpace()->interpolate(s1, s2, fl, lastValid.first);
                lastValid.second = fl;
                ++invalid_;
                return false;
            }
        }
        ++valid_;
        return true;
    }
}  // namespace ompl_scope
