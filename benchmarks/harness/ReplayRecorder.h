/* ompl_scope harness: what a run's replay needs beyond its result, recorded while it flies. */
#pragma once

#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/sim/Simulator.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace ompl_scope
{
    namespace harness
    {
        /** \brief Occupied cells of the map that appeared or vanished in one frame (linear indices). */
        struct ReplayFrame
        {
            /** \brief Cells that became occupied. */
            std::vector<std::uint32_t> added;
            /** \brief Cells that stopped being occupied. */
            std::vector<std::uint32_t> removed;
        };

        /** \brief SCOPE's skeleton graph and regions at one frame. */
        struct ReplayGraph
        {
            /** \brief Frame index (into the run's trajectory). */
            std::uint32_t frame{0};
            /** \brief Planning iterations done at that frame. */
            int iteration{0};
            /** \brief Map cell (linear index) of each live node. */
            std::vector<std::uint32_t> nodes;
            /** \brief Per node: 0 not activated, 1 + region index when activated. */
            std::vector<std::uint32_t> tags;
            /** \brief Undirected edges as pairs of positions in nodes (first < second). */
            std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
            /** \brief Per region (tag - 1): N_ext, the node pairs across its border whose probes meet. */
            std::vector<int> n_ext;
            /** \brief Per region: its isolation score S_iso. */
            std::vector<double> s_iso;
        };

        /** \brief Frame observer of a Simulator: records the changes of the occupied set frame by
            frame and, for SCOPE, its skeleton graph and regions every graphEvery iterations (read
            through ScopePlanner::graph() and regions(); nothing of the run changes). */
        class ReplayRecorder
        {
        public:
            /** \brief Recorder of runs of planner in sim (both must outlive it). */
            ReplayRecorder(const Simulator &sim, const ExplorationPlanner &planner, int graphEvery = 5);
            /** \brief Installs the recorder as sim's SimOptions::frame_observer. */
            void attach(Simulator &sim);
            /** \brief The observer: one frame at time t after iterations planning iterations. */
            void observe(double t, int iterations, const MapUpdate &update);
            /** \brief Records the graph as the run left it (call after the run, before writing). */
            void finish();

            /** \brief One entry per frame observed. */
            const std::vector<ReplayFrame> &frames() const { return frames_; }
            /** \brief Graph snapshots, by frame (empty for planners without a skeleton graph). */
            const std::vector<ReplayGraph> &graphs() const { return graphs_; }
            /** \brief Wall time spent recording (ms). */
            double recordMs() const { return ms_; }

        private:
            void snapshotGraph(int iterations);

            const Simulator &sim_;
            const ExplorationPlanner &planner_;
            int graphEvery_;
            std::vector<ReplayFrame> frames_;
            std::vector<ReplayGraph> graphs_;
            std::vector<bool> occupied_;  // the occupied set as recorded so far
            int lastGraphIteration_{-1};
            double ms_{0.0};
        };
    }  // namespace harness
}  // namespace ompl_scope
