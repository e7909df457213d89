#include "ompl_scope/planners/GoalHistory.h"

namespace ompl_scope
{
    namespace
    {
        /** Mean of the goals at places first, first + step, ..., when each lies within radius of it
            (the one spot they circle). */
        std::optional<Eigen::Vector3d> spotOf(const std::vector<std::pair<Eigen::Vector3d, double>> &goals,
                                              std::size_t first, std::size_t step, double radius)
        {
            Eigen::Vector3d m = Eigen::Vector3d::Zero();
            int n = 0;
            for (std::size_t i = first; i < goals.size(); i += step, ++n)
                m += goals[i].first;
            m /= (double)n;
            for (std::size_t i = first; i < goals.size(); i += step)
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
        const auto mine = spotOf(goals, last % 2, 2, radius), other = spotOf(goals, 1 - last % 2, 2, radius);
        if (!mine || !other || (*mine - *other).norm() <= 2 * radius)
            return std::nullopt;
        return std::make_pair(*mine, *other);
    }

    std::optional<Eigen::Vector3d> goalsCircleOneSpot(const std::vector<std::pair<Eigen::Vector3d, double>> &goals,
                                                      double coverage, double radius, double gain)
    {
        if (goals.empty() || coverage - goals.front().second >= gain)
            return std::nullopt;
        return spotOf(goals, 0, 1, radius);
    }

    std::optional<Eigen::Vector3d> goalsLoiter(const std::vector<std::pair<Eigen::Vector3d, double>> &goals,
                                               const Eigen::Vector3d &vehicleAtFirst, const Eigen::Vector3d &vehicleNow,
                                               double coverage, double radius, double gain)
    {
        const auto spot = goalsCircleOneSpot(goals, coverage, radius, gain);
        if (!spot || (vehicleNow - *spot).norm() > 2 * radius || (vehicleAtFirst - *spot).norm() > 2 * radius)
            return std::nullopt;
        return spot;
    }
}  // namespace ompl_scope
