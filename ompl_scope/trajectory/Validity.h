/* ompl_scope: validity checks as plain functions, and OMPL adapters around them. */
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <Eigen/Core>

#include <functional>

namespace ompl_scope
{
    /** \brief True when the vehicle sphere centred at p is valid. */
    using PointValidFn = std::function<bool(const Eigen::Vector3d &)>;
    /** \brief True when the straight motion of the vehicle sphere from a to b is valid. */
    using SegmentValidFn = std::function<bool(const Eigen::Vector3d &, const Eigen::Vector3d &)>;

    /** \brief Position of a state of a RealVector(>=3) space or of a compound space whose first
        subspace is one (e.g. makeExplorationStateSpace). Lets this stage run on either. */
    Eigen::Vector3d positionOf(const ompl::base::StateSpace *space, const ompl::base::State *s);
    /** \brief Writes p into the position part of s (same spaces as positionOf); the rest of the
        state (yaw) is left as it is. */
    void setPositionOf(const ompl::base::StateSpace *space, ompl::base::State *s, const Eigen::Vector3d &p);

    /** \brief Validity checker that asks a point function about the state's position. */
    class FunctionValidityChecker : public ompl::base::StateValidityChecker
    {
    public:
        /** \brief Checker calling fn on the position of each state. */
        FunctionValidityChecker(const ompl::base::SpaceInformationPtr &si, PointValidFn fn)
          : ompl::base::StateValidityChecker(si), fn_(std::move(fn))
        {
        }
        /** \brief fn(position of s). */
        bool isValid(const ompl::base::State *s) const override;

    private:
        PointValidFn fn_;
    };

    /** \brief Motion validator that asks a segment function about the straight motion between
        the positions of two states (the yaw never affects validity here). */
    class FunctionMotionValidator : public ompl::base::MotionValidator
    {
    public:
        /** \brief Validator calling fn; lastValid is searched in steps of resolution (m). */
        FunctionMotionValidator(const ompl::base::SpaceInformationPtr &si, SegmentValidFn fn, double resolution = 0.05)
          : ompl::base::MotionValidator(si), fn_(std::move(fn)), resolution_(resolution)
        {
        }
        /** \brief fn(position of s1, position of s2). */
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        /** \brief As above; on failure reports the last valid state found by marching from s1. */
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                         std::pair<ompl::base::State *, double> &lastValid) const override;

    private:
        SegmentValidFn fn_;
        double resolution_;
    };

    /** \brief A SpaceInformation on space whose checker and motion validator are the functions;
        set up and ready for PathSimplifier. */
    ompl::base::SpaceInformationPtr makeFunctionSpaceInformation(const ompl::base::StateSpacePtr &space,
                                                                 PointValidFn pointValid, SegmentValidFn segmentValid);

    /** \brief Segment check by point checks every step metres (end points included); a generic
        helper for callers that only have a point test. */
    bool sampledSegmentValid(const PointValidFn &pointValid, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                             double step = 0.05);
}  // namespace ompl_scope
