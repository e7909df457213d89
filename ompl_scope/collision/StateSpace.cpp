#include "ompl_scope/collision/StateSpace.h"

#include "ompl_scope/util/Angle.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/util/Exception.h>

#include <cmath>

namespace ob = ompl::base;

namespace ompl_scope
{
    ob::StateSpacePtr makeExplorationStateSpace(const Box3 &mapBounds)
    {
        auto r3 = std::make_shared<ob::RealVectorStateSpace>(3);
        ob::RealVectorBounds b(3);
        for (int i = 0; i < 3; ++i)
        {
            b.setLow(i, mapBounds.min[i]);
            b.setHigh(i, mapBounds.max[i]);
        }
        r3->setBounds(b);
        auto space = std::make_shared<ob::CompoundStateSpace>();
        space->addSubspace(r3, 1.0);
        space->addSubspace(std::make_shared<ob::SO2StateSpace>(), 0.2);
        space->lock();
        return space;
    }

    Eigen::Vector3d statePosition(const ob::State *s)
    {
        const double *v = s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0)->values;
        return Eigen::Vector3d(v[0], v[1], v[2]);
    }

    double stateYaw(const ob::State *s)
    {
        return s->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1)->value;
    }

    void setState(ob::State *s, const Eigen::Vector3d &p, double yaw)
    {
        double *v = s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0)->values;
        v[0] = p.x();
        v[1] = p.y();
        v[2] = p.z();
        // SO2StateSpace asserts its bounds in distance(): wrap here, the one place states are made.
        if (!std::isfinite(yaw))
            throw ompl::Exception("setState", "yaw is not finite");
        s->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1)->value = wrapYaw(yaw);
    }
}  // namespace ompl_scope
