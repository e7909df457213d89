/* ompl_scope: FUEL's cost, refinement and replanning settings, shared by FUEL, FAEP and RACER. */
#pragma once

#include "ompl_scope/planners/fuel/FuelFrontierInfo.h"
#include "ompl_scope/planners/fuel/FuelRefine.h"

#include <ompl/base/GenericParam.h>

namespace ompl_scope
{
    /** \brief The settings FUEL's planners share (Zhou et al., RA-L 2021; RACER keeps FUEL's
        viewpoint refinement and edge cost): their accessors, and declareFuelSettings() to make them
        OMPL planner parameters, so that each is declared once for every planner that has it. */
    class FuelSettings
    {
    public:
        /** \brief Heading-change weight of the first leg (s/rad; `w_dir`). */
        void setDirectionWeight(double w) { cost_.w_dir = w; }
        /** \brief See setDirectionWeight(). */
        double getDirectionWeight() const { return cost_.w_dir; }
        /** \brief Viewpoints closer than this to the vehicle are skipped (m; `min_candidate_dist`). */
        void setMinCandidateDistance(double d) { refine_.min_dist = d; }
        /** \brief See setMinCandidateDistance(). */
        double getMinCandidateDistance() const { return refine_.min_dist; }
        /** \brief Most clusters in the local refinement (`refined_num`). */
        void setRefinedNum(int n) { refine_.clusters = n; }
        /** \brief See setRefinedNum(). */
        int getRefinedNum() const { return refine_.clusters; }
        /** \brief The refinement stops after a cluster farther than this, once 2 are in (m; `refined_radius`). */
        void setRefinedRadius(double r) { refine_.radius = r; }
        /** \brief See setRefinedRadius(). */
        double getRefinedRadius() const { return refine_.radius; }
        /** \brief Most viewpoints per refined cluster (`top_view_num`). */
        void setTopViewNum(int n) { refine_.views = n; }
        /** \brief See setTopViewNum(). */
        int getTopViewNum() const { return refine_.views; }
        /** \brief Refined viewpoints keep a gain above this fraction of the best (`max_decay`). */
        void setMaxDecay(double d) { refine_.decay = d; }
        /** \brief See setMaxDecay(). */
        double getMaxDecay() const { return refine_.decay; }
        /** \brief A full replan at least this often (s; `periodic_replan`). */
        void setPeriodicReplan(double s) { periodic_ = s; }
        /** \brief See setPeriodicReplan(). */
        double getPeriodicReplan() const { return periodic_; }
        /** \brief A full replan when a cluster lost this fraction of its cells (`covered_fraction`). */
        void setCoveredFraction(double f) { coveredFraction_ = f; }
        /** \brief See setCoveredFraction(). */
        double getCoveredFraction() const { return coveredFraction_; }
        /** \brief A* lattice step of the path costs (m; `astar_step`). */
        void setAstarStep(double s) { cost_.astar_step = s; }
        /** \brief See setAstarStep(). */
        double getAstarStep() const { return cost_.astar_step; }
        /** \brief A* expansion bound of the path costs (`astar_expansions`). */
        void setAstarExpansions(int n) { cost_.astar_expansions = (std::size_t)n; }
        /** \brief See setAstarExpansions(). */
        int getAstarExpansions() const { return (int)cost_.astar_expansions; }
        /** \brief A* heuristic weight of the path costs (`astar_weight`). */
        void setAstarWeight(double w) { cost_.astar_weight = w; }
        /** \brief See setAstarWeight(). */
        double getAstarWeight() const { return cost_.astar_weight; }
        /** \brief Yaw rate of the cost (rad/s; 0: the vehicle's limit; `cost_yaw_rate`). */
        void setCostYawRate(double y) { costYawRate_ = y; }
        /** \brief See setCostYawRate(). */
        double getCostYawRate() const { return costYawRate_; }

    protected:
        /** \brief Declares the settings above as parameters of the planner whose set ps is. */
        void declareFuelSettings(ompl::base::ParamSet &ps);

        /** \brief Edge cost settings (v_max and yaw_rate are set from the problem at each replan). */
        FuelCostParams cost_;
        /** \brief Local refinement settings. */
        FuelRefineConfig refine_;
        /** \brief See setPeriodicReplan(). */
        double periodic_{1.5};
        /** \brief See setCoveredFraction(). */
        double coveredFraction_{0.2};
        /** \brief See setCostYawRate(). */
        double costYawRate_{0.0};
    };
}  // namespace ompl_scope
