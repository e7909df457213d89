/* ompl_scope: the classic frontier baseline (Yamauchi 1997), UAV version. */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"

namespace ompl_scope
{
    /** \brief Goes to the reachable frontier viewpoint of least cost (FUEL's edge cost
        max(L / v + w_dir * angle(v0, first leg), |dyaw| / yaw_rate), with L the A* length on the
        known map), without any tour. Keeps its goal while the target cluster survives; replans when
        it is reached, gone or unreachable.

        @par External documentation
        B. Yamauchi, A frontier-based approach for autonomous exploration, IEEE International
        Symposium on Computational Intelligence in Robotics and Automation (CIRA), 1997.
        [[DOI]](https://doi.org/10.1109/CIRA.1997.613851) */
    class NearestFrontierPlanner : public ExplorationPlanner
    {
    public:
        /** \brief Planner on si. */
        explicit NearestFrontierPlanner(const ompl::base::SpaceInformationPtr &si);
        /** \brief One iteration. */
        PlanResult plan(const PlanningContext &ctx) override;
        /** \brief Forgets the current target. */
        void resetExploration() override { target_ = -1; }

        /** \brief Weight of the heading change in the cost (s/rad). */
        void setDirectionWeight(double w) { wDir_ = w; }
        /** \brief Weight of the heading change in the cost (s/rad). */
        double getDirectionWeight() const { return wDir_; }
        /** \brief Viewpoints closer than this to the vehicle are skipped (m). */
        void setMinGoalDistance(double d) { minDist_ = d; }
        /** \brief Viewpoints closer than this to the vehicle are skipped (m). */
        double getMinGoalDistance() const { return minDist_; }

    private:
        double wDir_{1.5};
        double minDist_{0.75};
        int target_{-1};
        Eigen::Vector3d goal_{0, 0, 0};
    };
}  // namespace ompl_scope
