/* ompl_scope: FUEL's local viewpoint refinement (layered graph over the next tour clusters),
   shared by FUEL, FAEP and RACER. */
#pragma once

#include "ompl_scope/frontier/Frontier.h"
#include "ompl_scope/planners/PlanningContext.h"
#include "ompl_scope/planners/fuel/FuelFrontierInfo.h"

#include <functional>
#include <vector>

namespace ompl_scope
{
    /** \brief Settings of the refinement (FUEL's refine_num, refined_radius, top_view_num,
        max_decay, min_candidate_dist). */
    struct FuelRefineConfig
    {
        /** \brief Most clusters refined. */
        int clusters{7};
        /** \brief Stop after a cluster farther than this from the vehicle, once 2 are in (m). */
        double radius{5.0};
        /** \brief Most viewpoints per refined cluster. */
        int views{15};
        /** \brief Refined viewpoints keep a gain above this fraction of the best. */
        double decay{0.8};
        /** \brief Viewpoints closer than this to the vehicle are skipped while others exist (m). */
        double min_dist{0.75};
    };

    /** \brief Cost from a viewpoint to the pose a refined tour ends at (RACER: the next grid
        cell's centre). */
    using FuelRefineEnd = std::function<double(const Viewpoint &)>;

    /** \brief Result of fuelRefine(). */
    struct FuelRefined
    {
        /** \brief Number of leading tour clusters refined (at least 1). */
        std::size_t count{0};
        /** \brief Chosen viewpoint per refined cluster, in tour order; the first is the goal. */
        std::vector<Viewpoint> views;
    };

    /** \brief FUEL's local refinement (Zhou et al., RA-L 2021): the first tour clusters (at most
        cfg.clusters, stopping after the first whose top viewpoint is beyond cfg.radius once 2 are
        in); per cluster up to cfg.views viewpoints with gain above cfg.decay x best, at least
        cfg.min_dist from the vehicle when any are; the last cluster offers its top viewpoint only
        (unless it is the only one, or end is given: the end pose is then the last layer, end its cost); Dijkstra on the
        layered DAG from the vehicle state with cost.full as edge cost. tour lists each tour
        cluster's viewpoints by decreasing gain (never empty), in tour order; tour is not empty. */
    FuelRefined fuelRefine(const VehicleState &s, FuelPathCost &cost,
                           const std::vector<const std::vector<Viewpoint> *> &tour, const FuelRefineConfig &cfg,
                           const FuelRefineEnd &end = nullptr);
}  // namespace ompl_scope
