/* ompl_scope: FALCON's coverage path, local SOP and FUEL-style refinement (its coverage_path and local SOP). */
#pragma once

#include "ompl_scope/frontier/Frontier.h"
#include "ompl_scope/planners/PlanningContext.h"
#include "ompl_scope/planners/falcon/FalconPaths.h"
#include "ompl_scope/planners/falcon/FalconZones.h"
#include "ompl_scope/tsp/Solver.h"

#include <vector>

namespace ompl_scope
{
    /** \brief A frontier cluster as the local planner sees it: its top usable viewpoint. */
    struct FalconFrontier
    {
        /** \brief The cluster. */
        const FrontierCluster *cluster{nullptr};
        /** \brief Index of the top viewpoint that is far enough and not blacklisted. */
        int view{0};
        /** \brief Free zone holding that viewpoint (-1 when none). */
        int zone{-1};
        /** \brief Cell holding that viewpoint (-1 outside the decomposition). */
        int cell{-1};
        /** \brief Viewpoint position. */
        Eigen::Vector3d position() const { return cluster->viewpoints[view].position; }
        /** \brief Viewpoint yaw. */
        double yaw() const { return cluster->viewpoints[view].yaw; }
    };

    /** \brief Settings of the coverage path (FALCON's exploration manager defaults). */
    struct FalconTourConfig
    {
        /** \brief Within this distance (m) costs come from A*, beyond it from the graph. */
        double radius{15.0};
        /** \brief Factor on every cost touching unknown space. */
        double unknown_penalty{2.0};
        /** \brief CP zones after the next one that enter the SOP. */
        int sop_cp{3};
        /** \brief Frontiers that enter the SOP (nearest first). */
        int sop_frontiers{10};
    };

    /** \brief (N+1) x (N+1) ATSP matrix over {pose, zones} with FALCON's encoding: pose to a free
        zone = path time within the radius, else 1000 + d; pose to an unknown zone = 2 (1000 + d);
        zone to zone = 1 m A* path time within the radius, else graph distance / v (1000 + d when
        disconnected); x unknown_penalty when either end is unknown; column 0 is zero (open tour). */
    tsp::CostMatrix falconCoverageMatrix(const FalconZones &zones, FalconPaths &paths, const VehicleState &s,
                                         const std::vector<int> &active, const FalconTourConfig &cfg);

    /** \brief The coverage path: active zones in tour order (pose excluded) and the cost of each
        leg (pose to the first, then zone to zone). */
    struct FalconCoveragePath
    {
        /** \brief Zone ids in visiting order. */
        std::vector<int> zones;
        /** \brief Leg costs (same length as zones). */
        std::vector<double> legs;
        /** \brief Matrix node of each zone (1-based; node 0 is the pose). */
        std::vector<int> nodes;
        /** \brief The ATSP matrix (direct costs for the SOP). */
        tsp::CostMatrix matrix;
    };

    /** \brief Solves the open ATSP of falconCoverageMatrix. */
    FalconCoveragePath falconCoveragePath(tsp::CostMatrix m, const std::vector<int> &active,
                                          const tsp::SolverOptions &opts);

    /** \brief Local SOP: start, the frontiers, and the CP zones after the next one (their order
        kept by precedence). Returns the frontiers (indices into fr) visited before the first CP
        node, and in nextCp the zone that follows them (-1 when none). */
    std::vector<int> falconLocalOrder(const FalconZones &zones, FalconPaths &paths, const VehicleState &s,
                                      const std::vector<FalconFrontier> &fr, const FalconCoveragePath &cp,
                                      const FalconTourConfig &cfg, const tsp::SolverOptions &opts, int &nextCp,
                                      std::size_t &sopNodes);

    /** \brief Settings of the FUEL-style refinement. */
    struct FalconRefineConfig
    {
        /** \brief Most clusters refined. */
        int clusters{7};
        /** \brief Stop adding clusters beyond this distance (m) once two are in. */
        double radius{5.0};
        /** \brief Most viewpoints per cluster. */
        int views{15};
        /** \brief Viewpoints keep gain > decay x the best. */
        double decay{0.8};
        /** \brief Viewpoints closer than this to the vehicle are skipped (m). */
        double min_dist{0.5};
    };

    /** \brief Layered DAG pose -> views of each cluster -> end (the next CP centre, or the top
        view of the last cluster when end is null); shortest path by path time on straight
        segments when free, else the free A*. Returns the chosen viewpoint of the first cluster. */
    Viewpoint falconRefine(FalconPaths &paths, const VehicleState &s, const std::vector<FalconFrontier> &seq,
                           const Eigen::Vector3d *end, const Blacklist &blacklist, const FalconRefineConfig &cfg);
}  // namespace ompl_scope
