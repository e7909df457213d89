#include "ompl_scope/planners/GoalHistory.h"

namespace ompl_scope
{
    bool goalsCircleOneSpot(const std::vector<std::pair<Eigen::Vector3d, double>> &goals, double coverage,
                            double radius, double gain)
    {
        if (goals.empty() || coverage - goals.front().second >= gain)
            return false;
        Eigen::Vector3d m = Eigen::Vector3d::Zero();
        for (const auto &g : goals)
            m += g.first;
        m /= (double)goals.size();
        for (const auto &g : goals)
            if ((g.first - m).norm() > radius)
                return false;
        return true;
    }
}  // namespace ompl_scope
