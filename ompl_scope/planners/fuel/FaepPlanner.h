/* ompl_scope: FAEP (Zhao et al. 2023), a FUEL fork with first-leg priorities and a two-stage yaw. */
#pragma once

#include "ompl_scope/planners/fuel/FuelPlanner.h"

#include <unordered_map>

namespace ompl_scope
{
    /** \brief FUEL plus FAEP's changes (its frontier_finder.cpp's
        getFullCostMatrix and fast_exploration_manager.cpp): row-0 costs gain the map-edge term
        (0.5 x the cluster's distance to the nearest task-box side, with the large edge and corner
        bonuses near the vehicle and the x1.3 / x1.5 scaling farther away), the height penalty, a
        0.05 x heading term and the small-enclosed-area bonus (a ray from the cluster mean away from
        the viewpoint soon hits an obstacle or the box). The two-stage yaw (first toward the most
        deviating small-area viewpoint within 3 m and 120 deg, then to the goal's yaw) is flown as
        two legs, because the trajectory stage turns to one yaw per trajectory: the first leg ends
        at the fraction of the path FAEP gives the first turn, the second is issued without a
        replan when the first ends. A 360 deg spin at the start (three 120 deg turns). Differences from FAEP: Fuel.md.

        @par External documentation
        S. Zhao, Y. Zhang et al. (Zhao et al. 2023), Autonomous exploration method for fast unknown
        environment mapping by using UAV equipped with limited FOV sensor, IEEE Transactions on
        Industrial Electronics, 2023. */
    class FaepPlanner : public FuelPlanner
    {
    public:
        /** \brief Planner on si. */
        explicit FaepPlanner(const ompl::base::SpaceInformationPtr &si);
        /** \brief One iteration: the start spin, the pending second yaw leg, else FUEL's. */
        PlanResult plan(const PlanningContext &ctx) override;
        /** \brief Clears the per-run state. */
        void resetExploration() override;

        /** \brief Weight of the map-edge distance term (FAEP: 0.5). */
        void setEdgeWeight(double w) { edgeWeight_ = w; }
        /** \brief Weight of the map-edge distance term. */
        double getEdgeWeight() const { return edgeWeight_; }
        /** \brief Fly the two-stage yaw. */
        void setTwoStageYaw(bool b) { twoStage_ = b; }
        /** \brief Fly the two-stage yaw. */
        bool getTwoStageYaw() const { return twoStage_; }
        /** \brief Spin 360 deg before exploring. */
        void setStartSpin(bool b) { startSpin_ = b; }
        /** \brief Spin 360 deg before exploring. */
        bool getStartSpin() const { return startSpin_; }

    protected:
        /** \brief FAEP's row-0 terms. */
        double firstLegExtra(const PlanningContext &ctx, const FuelFrontierInfo::Entry &e, const Viewpoint &vp,
                             double L) override;
        /** \brief FAEP's two-stage yaw. */
        void finishGoal(const PlanningContext &ctx, const Refined &refined, PlanResult &r) override;

    private:
        bool inflatedOccupied(const PlanningContext &ctx, const Eigen::Vector3d &p) const;
        double edgeWeight_{0.5};
        bool twoStage_{true};
        bool startSpin_{true};
        int spin_{0};
        std::unordered_map<int, bool> smallArea_;  // cluster id -> small enclosed area (row 0)
        bool pending_{false};
        PlanResult second_;
    };
}  // namespace ompl_scope
