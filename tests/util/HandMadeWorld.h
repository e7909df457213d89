/* Test fixture: a hand-made exploration world (map, mirror, ESDF, checker, camera, frontier,
   blacklist) over a box, known free (optionally walled by its outer voxels) but for unknown
   pillars, for planner tests that call plan() without a simulator. */
#pragma once

#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/mapping/Esdf.h"
#include "ompl_scope/mapping/OctomapMirror.h"
#include "ompl_scope/planners/ExplorationPlanner.h"

#include <cmath>
#include <memory>

namespace ompl_scope::fixtures
{
    /** \brief Id of the first cluster of fm whose mean lies within 0.5 m of x along x, or -2. */
    inline int clusterAtX(const FrontierManager &fm, double x)
    {
        for (const auto &c : fm.clusters())
            if (std::abs(c.mean.x() - x) < 0.5)
                return c.id;
        return -2;
    }

    struct HandMadeWorld
    {
        Problem problem;
        ExplorationMap map;
        OctomapMirror mirror{map};
        Esdf esdf{map};
        ompl::base::SpaceInformationPtr si;
        std::shared_ptr<MapValidityChecker> checker;
        DepthCamera camera{SensorConfig()};
        FrontierManager frontier;
        Blacklist blacklist;
        StageTimer timer;
        MapUpdate changes;

        /** \brief Box b at 0.1 m, all free; walls: the grid's outer voxels occupied (the distance
            field, and so a skeleton, needs walls where the box ends). */
        explicit HandMadeWorld(const Box3 &b, bool walls = false, const FrontierConfig &fc = FrontierConfig())
          : problem(makeProblem(b))
          , map(GridGeometry::fromBox(b, 0.1), b)
          , si(std::make_shared<ExplorationSpaceInformation>(makeExplorationStateSpace(b)))
          , frontier(map, camera, 0.2, fc)
        {
            const GridGeometry &g = map.geometry();
            for (std::size_t i = 0; i < g.size(); ++i)
            {
                const Cell c = g.cellOfIndex(i);
                const bool face = walls && ((c.array() == 0).any() || (c.array() == g.dims.array() - 1).any());
                map.set(c, face ? Voxel::Occupied : Voxel::Free);
            }
            map.trackClearance(problem.vehicle.radius);
            checker = std::make_shared<MapValidityChecker>(si, map, mirror, problem.vehicle.radius);
        }
        static Problem makeProblem(const Box3 &b)
        {
            Problem p;
            p.map_bounds = b;
            p.task_box = b;
            return p;
        }
        /** \brief Unknown column of side s (m) centred at (x, y), full height (z 0-2 m). */
        void pillar(double x, double y, double s)
        {
            const GridGeometry &g = map.geometry();
            const Cell lo = g.cellOf({x - s / 2 + 0.01, y - s / 2 + 0.01, 0.0});
            const Cell hi = g.cellOf({x + s / 2 - 0.01, y + s / 2 - 0.01, 1.99});
            for (int z = lo.z(); z <= hi.z(); ++z)
                for (int yy = lo.y(); yy <= hi.y(); ++yy)
                    for (int xx = lo.x(); xx <= hi.x(); ++xx)
                        map.set(Cell(xx, yy, z), Voxel::Unknown);
        }
        /** \brief Commits the map and updates mirror, ESDF and frontier. */
        void commit()
        {
            changes = map.commit();
            mirror.apply(changes);
            esdf.update(changes);
            frontier.update(changes);
        }
        /** \brief Status of planner's answer at s moved to time t with remaining s of flight left
            and no map change since the last plan (timer cleared). */
        PlanResult::Status planAgain(ExplorationPlanner &planner, VehicleState s, double t, double remaining)
        {
            timer.clear();
            changes = MapUpdate();
            s.time = t;
            PlanningContext ctx = context(s);
            ctx.remaining_s = remaining;
            return planner.plan(ctx).status;
        }
        /** \brief True when p is one of c's viewpoints (c may be null). */
        static bool isViewpointOf(const FrontierCluster *c, const Eigen::Vector3d &p)
        {
            bool found = false;
            for (std::size_t i = 0; c && i < c->viewpoints.size(); ++i)
                found = found || (c->viewpoints[i].position - p).norm() < 1e-9;
            return found;
        }
        /** \brief Planning context at vehicle state s (with the ESDF). */
        PlanningContext context(const VehicleState &s)
        {
            return PlanningContext{problem, map,     frontier, &esdf, *checker, blacklist,
                                   camera,  changes, s,        timer, 0.0,      nullptr};
        }
    };
}  // namespace ompl_scope::fixtures
