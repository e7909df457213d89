/* ompl_scope: state validity on the known map: FCL sphere vs the OctoMap mirror, unknown is invalid. */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/mapping/OctomapMirror.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <memory>
#include <mutex>
#include <optional>

namespace ompl_scope
{
    class Esdf;

    /** \brief A state is valid when the vehicle sphere (radius a parameter, default 0.2 m) touches
        no occupied voxel (an FCL collide of a sphere with the OctoMap mirror) and no unknown voxel
        (FCL treats unknown as free, so the dense map is asked for every cell the sphere
        overlaps). Cells outside the map are invalid. */
    class MapValidityChecker : public ompl::base::StateValidityChecker
    {
    public:
        /** \brief Checker on map and its mirror (both must outlive it). */
        MapValidityChecker(const ompl::base::SpaceInformationPtr &si, const ExplorationMap &map, OctomapMirror &mirror,
                           double radius = 0.2);
        ~MapValidityChecker() override;

        /** \brief OMPL entry point: position of s checked as isValid(p). */
        bool isValid(const ompl::base::State *s) const override;
        /** \brief True when a sphere of the vehicle radius at p is in known free space. */
        bool isValid(const Eigen::Vector3d &p) const;
        /** \brief True when the dense map alone says the sphere at p is free (no FCL query). */
        bool isFreeInGrid(const Eigen::Vector3d &p) const { return map_.sphereFree(p, radius_); }
        /** \brief Dense-grid test of the whole sphere swept along a-b (the capsule), conservative:
            when both ends are cell centres on a lattice direction (search lattices anchored at a
            centre), the centres on the way, each O(1) with the map's clearance counts, and the
            cells each diagonal step's capsule adds (ExplorationMap::stepSafe); otherwise samples
            every half voxel with the radius inflated to cover the capsule between them. */
        bool segmentFreeInGrid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const;
        /** \brief segmentFreeInGrid(a, b), the same answer, with fewer cells read: a sample whose
            sphere lies inside a ball that field shows free (its distance at the sample's cell, less
            the sample's offset from the centre, half a cell diagonal and a margin of half a cell)
            is not scanned, nor are the samples after it inside the same ball. field must hold the
            map's current state, as the planner's ESDF does during plan(). */
        bool segmentFreeInGrid(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Esdf &field) const;
        /** \brief Centre of the cell holding p. */
        Eigen::Vector3d snapToCell(const Eigen::Vector3d &p) const
        {
            return map_.geometry().center(map_.geometry().cellOf(p));
        }
        /** \brief Cell centre that a lattice search from p should start at: the centre of p's
            cell when the segment to it is free; otherwise the nearest cell centre that is free
            and either joined to p by a free segment or, when p itself is not free, within
            escape of p (the trajectory stage's escape rule: the map can turn cells next to a
            hovering vehicle occupied or leave them unknown; without this every search from there
            fails and the run ends with frontier left). nullopt when there is none. */
        std::optional<Eigen::Vector3d> searchStart(const Eigen::Vector3d &p) const { return searchStart(p, escape_); }
        /** \brief searchStart with another escape distance (m). */
        std::optional<Eigen::Vector3d> searchStart(const Eigen::Vector3d &p, double escape) const;
        /** \brief Distance from an invalid position within which it may be left (m): the one home of
            the escape rule, read by searchStart (every planner's searches) and by the simulator's
            trajectory stage, so the two never disagree. */
        double escapeDistance() const { return escape_; }
        /** \brief Sets escapeDistance() (m, >= 0). */
        void setEscapeDistance(double d) { escape_ = d; }
        /** \brief Wall-clock guard (s) for lattice searches on this map, beside their expansion
            bounds: `normal` unless the wall guard is off, then unlimited. */
        double searchWallBudget(double normal) const { return wallGuard_ ? normal : 1e12; }
        /** \brief Lets searches on this map stop on wall time too (true) or on expansions only
            (false: deterministic mode, so that a run repeats under any load). */
        void setSearchWallGuard(bool on) { wallGuard_ = on; }
        /** \brief True when the straight segment a-b is valid: segmentFreeInGrid, and FCL at
            samples every half voxel. */
        bool segmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const;
        /** \brief Map resolution (m). */
        double resolution() const { return map_.geometry().res; }
        /** \brief The dense map's box. Every grid test here fails outside it, so a search bounded by
            it finds what an unbounded one finds (and PathSearch indexes its lattice densely). */
        Box3 gridBounds() const { return map_.geometry().bounds(); }
        /** \brief Vehicle radius (m). */
        double radius() const { return radius_; }
        /** \brief Number of FCL collide queries made so far. */
        std::size_t fclQueries() const { return fclQueries_; }

    private:
        struct FclState;
        bool fclCollides(const Eigen::Vector3d &p) const;
        // segmentFreeInGrid's tests, with field (may be null) certifying samples free.
        bool segmentFree(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Esdf *field) const;
        // Radius of a ball around p that no non-free cell's box (nor the outside of the grid) enters,
        // by field; 0 or less when it shows none.
        double freeRadius(const Eigen::Vector3d &p, const Esdf &field) const;

        const ExplorationMap &map_;
        OctomapMirror &mirror_;
        double radius_;
        double escape_{0.3};
        bool wallGuard_{true};
        mutable std::size_t fclQueries_{0};
        mutable std::mutex mutex_;  // FCL objects are rebuilt lazily; OMPL may call from threads
        std::unique_ptr<FclState> fcl_;
    };

    /** \brief Motion validator whose resolution is half a voxel (OMPL's default is a fraction of
        the space extent, about 0.57 m on a 40 m map: coarser than the walls). */
    class MapMotionValidator : public ompl::base::MotionValidator
    {
    public:
        /** \brief Validator using checker for the segment tests. */
        MapMotionValidator(const ompl::base::SpaceInformationPtr &si,
                           std::shared_ptr<const MapValidityChecker> checker);
        /** \brief True when the straight motion is valid. */
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        /** \brief As above; reports the last valid state and its fraction along the motion. */
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                         std::pair<ompl::base::State *, double> &lastValid) const override;

    private:
        std::shared_ptr<const MapValidityChecker> checker_;
    };
}  // namespace ompl_scope
