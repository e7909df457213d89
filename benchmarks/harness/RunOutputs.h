/* ompl_scope: the files one exploration run leaves (summary.json, trajectory.csv, coverage.csv, map.bt). */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/sim/Simulator.h"

#include <ostream>
#include <string>

namespace ompl_scope
{
    /** \brief Identity of a run for its summary. */
    struct RunInfo
    {
        /** \brief Problem name. */
        std::string problem;
        /** \brief Planner name. */
        std::string planner;
        /** \brief Seed. */
        std::uint32_t seed{1};
        /** \brief Deterministic mode. */
        bool deterministic{false};
    };

    /** \brief Top-down PGM of map over the task box's height band (0 occupied, 255 free, 128
        unknown; row 0 at max y). */
    void writeTopDown(std::ostream &os, const ExplorationMap &map);

    /** \brief summary.json text of a run. */
    std::string summaryJson(const RunInfo &info, const ExplorationResult &r);

    /** \brief Writes summary.json, trajectory.csv (t,x,y,z,yaw,vx,vy,vz), coverage.csv
        (t,coverage_m3) and map.bt into dir (created if missing), each through a temporary name,
        plus the planner's own outputs. */
    void writeRunOutputs(const std::string &dir, const RunInfo &info, const ExplorationResult &r, const Simulator &sim,
                         const ExplorationPlanner &planner);
}  // namespace ompl_scope
