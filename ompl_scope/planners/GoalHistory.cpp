#include "ompl_scope/planners/GoalHistory.h"

namespace ompl_scope
{
    namespace
    {
        /** Mean of the goals at places first, first + 2, ..., when each lies within radius of it. */
        std::optional<Eigen::Vector3d> spotOf(const std::vector<std::pair<Eigen::Vector3d, double>> &goals,
                                              std::size_t first, double radius)
        {
            Eigen::Vector3d m = Eigen::Vector3d::Zero();
            int n = 0;
            for (std::size_t i = first; i < goals.size(); i += 2, ++n)
                m += goals[i].first;
            m /= (double)n;
            for (std::size_t i = first; i < goals.size(); i += 2)
                if ((goals[i].first - m).norm() > radius)
                    return std::nullopt;
            return m;
        }
    }  // namespace

    std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> goalsAlternate(
        const std::vector<std::pair<Eigen::Vector3d, double>> &goals, double coverage, double radius, double gain)
    {
        if (goals.size() < 4 || coverage - goals.front().second >= gain)
            return std::nullopt;
        const std::size_t last = goals.size() - 1;
        const auto mine = spotOf(goals, last % 2, radius), other = spotOf(goals, 1 - last % 2, radius);
        if (!mine || !other || (*mine - *other).norm() <= 2 * radius)
            return std::nullopt;
        return std::make_pair(*mine, *other);
    }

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
