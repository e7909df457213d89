/* ompl_scope: the trajectory stage as the simulator runs it for every planner. */
#pragma once

#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/planners/PlanningContext.h"
#include "ompl_scope/trajectory/PathSearch.h"
#include "ompl_scope/trajectory/TimeParameterization.h"

#include <optional>

namespace ompl_scope
{
    /** \brief A built trajectory with the waypoints it follows. */
    struct StageResult
    {
        /** \brief Waypoints (first = start). */
        Waypoints waypoints;
        /** \brief Time-parameterised trajectory. */
        Trajectory trajectory;
    };

    /** \brief Start state -> goal pose: the planner's path hint when it is valid, else A* on the
        dense map; shortcut with OMPL's PathSimplifier on the FCL checker; time-parameterised from
        the current velocity under the vehicle limits. Dense-grid checks (exact for voxels, and
        cheaper than FCL queries) guard the search and the corridor. */
    class TrajectoryStage
    {
    public:
        /** \brief Stage on checker (and the SpaceInformation it is installed on). */
        TrajectoryStage(const MapValidityChecker &checker, ompl::base::SpaceInformationPtr si,
                        const VehicleLimits &limits);
        /** \brief Trajectory from start to the result's goal, or nullopt when unreachable. */
        std::optional<StageResult> build(const VehicleState &start, const PlanResult &goal);
        /** \brief Re-times built from state s (the vehicle's real state at the switch). */
        std::optional<Trajectory> retime(const TrajectorySample &s, const StageResult &built, double goalYaw);

    private:
        const MapValidityChecker &checker_;
        ompl::base::SpaceInformationPtr si_;
        PointValidFn point_;
        SegmentValidFn segment_;
        PathSearch search_;
        TimeParameterization timing_;
    };
}  // namespace ompl_scope
