/* ompl_scope: function-based validity adapters. */
#include "ompl_scope/trajectory/Validity.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Exception.h>

#include <cmath>

namespace ob = ompl::base;

namespace ompl_scope
{
    namespace
    {
        double *positionValues(const ob::StateSpace *space, ob::State *s)
        {
            if (space->isCompound())
            {
                auto *cs = space->as<ob::CompoundStateSpace>();
                return positionValues(cs->getSubspace(0).get(), s->as<ob::CompoundState>()->components[0]);
            }
            if (space->getType() != ob::STATE_SPACE_REAL_VECTOR || space->getDimension() < 3)
                throw ompl::Exception("trajectory: state space has no R^3 position part");
            return s->as<ob::RealVectorStateSpace::StateType>()->values;
        }
    }  // namespace

    Eigen::Vector3d positionOf(const ob::StateSpace *space, const ob::State *s)
    {
        const double *v = positionValues(space, const_cast<ob::State *>(s));
        return {v[0], v[1], v[2]};
    }

    void setPositionOf(const ob::StateSpace *space, ob::State *s, const Eigen::Vector3d &p)
    {
        double *v = positionValues(space, s);
        v[0] = p.x(), v[1] = p.y(), v[2] = p.z();
    }

    bool FunctionValidityChecker::isValid(const ob::State *s) const
    {
        return fn_(positionOf(si_->getStateSpace().get(), s));
    }

    bool FunctionMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2) const
    {
        const ob::StateSpace *sp = si_->getStateSpace().get();
        const bool ok = fn_(positionOf(sp, s1), positionOf(sp, s2));
        ok ? ++valid_ : ++invalid_;
        return ok;
    }

    bool FunctionMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2,
                                              std::pair<ob::State *, double> &lastValid) const
    {
        const ob::StateSpace *sp = si_->getStateSpace().get();
        const Eigen::Vector3d a = positionOf(sp, s1), b = positionOf(sp, s2);
        if (fn_(a, b))
        {
            ++valid_;
            return true;
        }
        ++invalid_;
        // March in small steps: the last step end that still connects is the last valid state.
        const int n = std::max(1, (int)std::ceil((b - a).norm() / resolution_));
        double good = 0.0;
        for (int i = 1; i <= n; ++i)
        {
            const double f0 = (double)(i - 1) / n, f1 = (double)i / n;
            if (!fn_(a + f0 * (b - a), a + f1 * (b - a)))
                break;
            good = f1;
        }
        if (lastValid.first != nullptr)
            sp->interpolate(s1, s2, good, lastValid.first);
        lastValid.second = good;
        return false;
    }

    ob::SpaceInformationPtr makeFunctionSpaceInformation(const ob::StateSpacePtr &space, PointValidFn pointValid,
                                                         SegmentValidFn segmentValid)
    {
        auto si = std::make_shared<ob::SpaceInformation>(space);
        si->setStateValidityChecker(std::make_shared<FunctionValidityChecker>(si, std::move(pointValid)));
        si->setMotionValidator(std::make_shared<FunctionMotionValidator>(si, std::move(segmentValid)));
        si->setup();
        return si;
    }

    bool sampledSegmentValid(const PointValidFn &pointValid, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                             double step)
    {
        const int n = std::max(1, (int)std::ceil((b - a).norm() / step));
        for (int i = 0; i <= n; ++i)
            if (!pointValid(a + ((double)i / n) * (b - a)))
                return false;
        return true;
    }
}  // namespace ompl_scope
