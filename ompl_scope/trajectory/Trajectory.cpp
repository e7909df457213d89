/* ompl_scope: Trajectory. */
#include "ompl_scope/trajectory/Trajectory.h"

#include <algorithm>
#include <cmath>

namespace ompl_scope
{
    double Trajectory::length() const
    {
        double L = 0.0;
        for (std::size_t i = 1; i < samples_.size(); ++i)
            L += (samples_[i].p - samples_[i - 1].p).norm();
        return L;
    }

    TrajectorySample Trajectory::sample(double t) const
    {
        if (t <= 0.0)
            return samples_.front();
        if (t >= duration())
            return samples_.back();
        std::size_t i = std::min<std::size_t>((std::size_t)(t / dt_), samples_.size() - 2);
        const TrajectorySample &s0 = samples_[i], &s1 = samples_[i + 1];
        const double u = std::clamp((t - s0.t) / (s1.t - s0.t), 0.0, 1.0);
        TrajectorySample s;
        s.t = t;
        s.p = s0.p + u * (s1.p - s0.p);
        s.v = s0.v + u * (s1.v - s0.v);
        s.a = s0.a + u * (s1.a - s0.a);
        s.yaw = wrapYaw(s0.yaw + u * wrapYaw(s1.yaw - s0.yaw));
        s.yaw_rate = s0.yaw_rate + u * (s1.yaw_rate - s0.yaw_rate);
        return s;
    }
}  // namespace ompl_scope
