/* ompl_scope: path shortening (greedy line of sight + OMPL PathSimplifier). */
#pragma once

#include "ompl_scope/trajectory/PathSearch.h"

#include <cstdint>

namespace ompl_scope
{
    /** \brief Parameters of shortcut() (defaults here only). */
    struct ShortcutParams
    {
        /** \brief Run OMPL's reduceVertices + shortcutPath + collapseCloseVertices after the
            greedy pass (false: greedy pass only, no randomness). */
        bool use_ompl{true};
        /** \brief maxSteps of reduceVertices (0 = OMPL's default, the vertex count). */
        unsigned int reduce_steps{0};
        /** \brief maxSteps of shortcutPath (bounded so the cost stays predictable). */
        unsigned int shortcut_steps{50};
        /** \brief Local seed of the simplifier's RNG: the result depends only on the input. */
        std::uint32_t seed{42};
    };

    /** \brief Greedy line-of-sight pass: from each kept vertex, skip ahead to the farthest
        following vertex that is still connected by a valid segment, extending one vertex at a
        time (O(n) segment checks). Deterministic; keeps the end points. */
    Waypoints greedyShortcut(const Waypoints &path, const SegmentValidFn &segmentValid);

    /** \brief Greedy pass, then (params.use_ompl) PathSimplifier(si) without a goal, so
        findBetterGoal never runs: reduceVertices, shortcutPath (bounded), collapseCloseVertices;
        then greedy again. Every segment of the result is checked with segmentValid; if one
        fails (si disagreeing with segmentValid) the greedy result is returned. The
        simplifier's RNG is reseeded with params.seed, so the result is deterministic. */
    Waypoints shortcut(const Waypoints &path, const ompl::base::SpaceInformationPtr &si,
                       const SegmentValidFn &segmentValid, const ShortcutParams &params = {});

    /** \brief True when every segment of path passes segmentValid. */
    bool pathValid(const Waypoints &path, const SegmentValidFn &segmentValid);
}  // namespace ompl_scope
