/* ompl_scope: A* on a 26-connected lattice anchored at the start. */
#pragma once

#include "ompl_scope/trajectory/Validity.h"
#include "ompl_scope/world/Grid.h"

#include <chrono>
#include <memory_resource>
#include <optional>
#include <vector>

namespace ompl_scope
{
    /** \brief A polyline of positions. */
    using Waypoints = std::vector<Eigen::Vector3d>;

    /** \brief Parameters of PathSearch (defaults here only). */
    struct PathSearchParams
    {
        /** \brief Lattice step (m); the lattice is anchored at the start. */
        double step{0.2};
        /** \brief Give up after this many node expansions. */
        std::size_t max_expansions{200000};
        /** \brief Give up after this wall time (s). */
        double time_budget{0.1};
        /** \brief Heuristic weight (1 = admissible A*; > 1 trades optimality for speed). */
        double heuristic_weight{1.0};
        /** \brief Check each lattice edge with segmentValid (true) or only its midpoint with
            pointValid (false, cheaper: at 0.2 m steps the two end spheres plus the midpoint
            sphere cover the swept volume up to a few centimetres). */
        bool check_edges{true};
        /** \brief Optional search bounds: nodes outside are never generated. With bounds whose
            lattice has at most 2 M points, nodes are found through a dense per-thread index over
            them instead of a hash map (the same search, cheaper lookups). */
        std::optional<Box3> bounds;
    };

    /** \brief Counters of the last search. */
    struct PathSearchStats
    {
        /** \brief Nodes expanded. */
        std::size_t expansions{0};
        /** \brief Wall time (ms). */
        double ms{0.0};
        /** \brief True when the search stopped on max_expansions or time_budget. */
        bool budget_exhausted{false};
    };

    /** \brief A* from start to goal over the lattice start + step * (i, j, k); nodes accepted by
        pointValid, edges by segmentValid; Euclidean costs and heuristic. The goal is reached from
        any node within 1.5 steps whose segment to the exact goal is valid. Start and goal
        validity are not tested here (the caller decides what an invalid start means). */
    class PathSearch
    {
    public:
        /** \brief Search using the given checks and parameters. */
        PathSearch(PointValidFn pointValid, SegmentValidFn segmentValid, PathSearchParams params = {})
          : pointValid_(std::move(pointValid)), segmentValid_(std::move(segmentValid)), params_(params)
        {
        }
        /** \brief Path start ... goal (start and goal exact), or nullopt when none was found
            within the budget. */
        std::optional<Waypoints> search(const Eigen::Vector3d &start, const Eigen::Vector3d &goal);
        /** \brief Counters of the last search. */
        const PathSearchStats &stats() const { return stats_; }
        /** \brief Parameters. */
        PathSearchParams &params() { return params_; }

    private:
        /** The search proper, over a node index (dense over the bounds, or hashed). */
        template <class Index>
        std::optional<Waypoints> run(const Eigen::Vector3d &start, const Eigen::Vector3d &goal, Index &index,
                                     std::pmr::memory_resource &arena, std::chrono::steady_clock::time_point t0);
        PointValidFn pointValid_;
        SegmentValidFn segmentValid_;
        PathSearchParams params_;
        PathSearchStats stats_;
    };

    /** \brief Sum of the segment lengths of a polyline (m). */
    double pathLength(const Waypoints &path);
}  // namespace ompl_scope
