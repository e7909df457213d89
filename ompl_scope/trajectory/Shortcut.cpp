/* ompl_scope: shortcutting. */
#include "ompl_scope/trajectory/Shortcut.h"

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

namespace og = ompl::geometric;

namespace ompl_scope
{
    namespace
    {
        // PathSimplifier's rng_ is protected: reseeding it makes the result input-determined
        // instead of depending on how many RNGs the process created before.
        class SeededSimplifier : public og::PathSimplifier
        {
        public:
            SeededSimplifier(const ompl::base::SpaceInformationPtr &si, std::uint32_t seed) : og::PathSimplifier(si)
            {
                rng_.setLocalSeed(seed);
            }
        };
    }  // namespace

    bool pathValid(const Waypoints &path, const SegmentValidFn &segmentValid)
    {
        for (std::size_t i = 1; i < path.size(); ++i)
            if (!segmentValid(path[i - 1], path[i]))
                return false;
        return true;
    }

    Waypoints greedyShortcut(const Waypoints &path, const SegmentValidFn &segmentValid)
    {
        if (path.size() <= 2)
            return path;
        Waypoints out{path.front()};
        std::size_t i = 0;
        while (i + 1 < path.size())
        {
            std::size_t j = i + 1;  // i -> i+1 is an input segment: kept without a check
            while (j + 1 < path.size() && segmentValid(path[i], path[j + 1]))
                ++j;
            out.push_back(path[j]);
            i = j;
        }
        return out;
    }

    Waypoints shortcut(const Waypoints &path, const ompl::base::SpaceInformationPtr &si,
                       const SegmentValidFn &segmentValid, const ShortcutParams &params)
    {
        Waypoints greedy = greedyShortcut(path, segmentValid);
        if (!params.use_ompl || greedy.size() <= 2 || !si)
            return greedy;

        const ompl::base::StateSpace *sp = si->getStateSpace().get();
        og::PathGeometric pg(si);
        for (const Eigen::Vector3d &p : greedy)
        {
            ompl::base::State *s = si->allocState();
            sp->copyFromReals(s, std::vector<double>(sp->getDimension(), 0.0));  // yaw 0: unused
            setPositionOf(sp, s, p);
            pg.append(s);
            si->freeState(s);
        }
        SeededSimplifier simplifier(si, params.seed);
        simplifier.reduceVertices(pg, params.reduce_steps);
        simplifier.shortcutPath(pg, params.shortcut_steps);
        simplifier.collapseCloseVertices(pg);

        Waypoints out;
        out.reserve(pg.getStateCount());
        for (std::size_t i = 0; i < pg.getStateCount(); ++i)
            out.push_back(positionOf(sp, pg.getState(i)));
        out.front() = greedy.front();  // exact end points (no round trip through the space)
        out.back() = greedy.back();
        out = greedyShortcut(out, segmentValid);
        if (!pathValid(out, segmentValid) || pathLength(out) > pathLength(greedy) + 1e-9)
            return greedy;
        return out;
    }
}  // namespace ompl_scope
