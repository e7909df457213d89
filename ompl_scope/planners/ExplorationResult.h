/* ompl_scope: metrics of one exploration run (what summary.json and the benchmark log report). */
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace ompl_scope
{
    /** \brief One flown sample (t, position, yaw, velocity). */
    struct FlownSample
    {
        /** \brief Simulated time (s). */
        double t;
        /** \brief Position (m). */
        Eigen::Vector3d p;
        /** \brief Yaw (rad). */
        double yaw;
        /** \brief Velocity (m/s). */
        Eigen::Vector3d v;
    };

    /** \brief One goal a planner answered with (goals.csv). */
    struct GoalRecord
    {
        /** \brief Simulated time the new trajectory would start (s). */
        double t;
        /** \brief Goal position (m). */
        Eigen::Vector3d p;
        /** \brief Goal yaw (rad). */
        double yaw;
        /** \brief True when the trajectory stage built a trajectory to it. */
        bool built;
        /** \brief Length of the built path from the vehicle (m; 0 when not built). */
        double path_m{0.0};
        /** \brief 1: the built path follows the planner's path hint; 0: the planner gave none (the
            stage's A* found the path); -1: the hint was blocked on the map (A* found the path). */
        int hint{0};
        /** \brief True when the built trajectory passes the goal at speed (it goes on beyond it),
            false when it comes to rest at the goal (no free tail, or a goal yaw the pass cannot reach in time). */
        bool passes{false};
        /** \brief True when the built trajectory stops at the goal because the goal's yaw needs
            longer than the flight to it; a built goal neither passed nor yaw-late had no free tail. */
        bool yaw_late{false};
    };

    /** \brief The state of a run at one frame: what the benchmark log samples as progress. */
    struct ProgressSample
    {
        /** \brief Simulated time (s). */
        double t;
        /** \brief Coverage (m^3). */
        double coverage_m3;
        /** \brief Path flown so far (m). */
        double path_length_m;
        /** \brief Wall-clock planning time of the iterations so far (s). */
        double planning_s;
        /** \brief Frontier cells on the map. */
        std::size_t frontier_cells;
    };

    /** \brief Summary statistics of a series. */
    struct SeriesStats
    {
        /** \brief Number of values. */
        std::size_t n{0};
        /** \brief Mean. */
        double mean{0};
        /** \brief Standard deviation (population). */
        double std{0};
        /** \brief Median. */
        double p50{0};
        /** \brief 95th percentile. */
        double p95{0};
        /** \brief Maximum. */
        double max{0};
        /** \brief Statistics of values (empty: all zero). */
        static SeriesStats of(std::vector<double> values);
    };

    /** \brief Everything one run measured. */
    struct ExplorationResult
    {
        /** \brief True when the run ended because no reachable frontier was left. */
        bool completed{false};
        /** \brief Why the run ended: no_reachable_frontier, time_limit, ptc, no_progress, stuck, livelock. */
        std::string terminated_by;
        /** \brief Simulated exploration time (s). */
        double exploration_time_s{0};
        /** \brief Flown path length (m). */
        double path_length_m{0};
        /** \brief Coverage at the end (m^3). */
        double coverage_m3{0};
        /** \brief Task box volume (m^3). */
        double task_box_volume_m3{0};
        /** \brief Planning iterations run. */
        std::size_t iterations{0};
        /** \brief Planning time per iteration (ms, the planner's stages + trajectory). */
        std::vector<double> planning_ms;
        /** \brief Planning time of the iterations that planned anew (not Keep answers) (ms). */
        std::vector<double> replan_ms;
        /** \brief Whole cycle per iteration (ms, mapping and frontier detection included). */
        std::vector<double> total_ms;
        /** \brief Sum over iterations of each stage (ms), and the count of iterations it ran in. */
        std::map<std::string, std::pair<double, std::size_t>> stage_ms;
        /** \brief Per-frame perception time summed over the run (ms): sensing, mapping, frontier. */
        std::map<std::string, double> perception_ms;
        /** \brief Frames sensed. */
        std::size_t frames{0};
        /** \brief Ground-truth collision episodes of the flown path. */
        std::size_t collisions{0};
        /** \brief Wall time of the run (s). */
        double wall_time_s{0};
        /** \brief Peak resident memory of the process (MB). */
        double peak_rss_mb{0};
        /** \brief Turns in place the simulator made because the planner saw no target yet. */
        std::size_t spins{0};
        /** \brief Areas blacklisted because goals kept circling them without progress. */
        std::size_t loiters{0};
        /** \brief Times goals alternated between two spots without progress (one held back). */
        std::size_t alternations{0};
        /** \brief Goals the trajectory stage could not reach (blacklisted). */
        std::size_t failed_goals{0};
        /** \brief Times the map showed the rest of the flight blocked (the path was re-planned or the vehicle braked). */
        std::size_t blocked_paths{0};
        /** \brief Times the vehicle braked to rest because its blocked flight had no replacement. */
        std::size_t brakes{0};
        /** \brief Of brakes, those along the flown path because a straight stop was not free on the map. */
        std::size_t path_brakes{0};
        /** \brief Frontier cells (and clusters of at least min_cluster_size cells) left at the end:
            a run that ends with no_reachable_frontier and frontier left saw it but found no way there. */
        std::size_t frontier_cells_left{0};
        /** \brief See frontier_cells_left. */
        std::size_t frontier_clusters_left{0};
        /** \brief Flown trajectory at the frame rate. */
        std::vector<FlownSample> trajectory;
        /** \brief Every goal answer of the planner, in order (Keep answers are not goals). */
        std::vector<GoalRecord> goals;
        /** \brief (t, coverage m^3) at every frame. */
        std::vector<std::pair<double, double>> coverage;
        /** \brief The run's state at every frame (the frame's coverage, before its planning). */
        std::vector<ProgressSample> progress;
        /** \brief Mean flight speed (m/s). */
        double meanSpeed() const { return exploration_time_s > 0 ? path_length_m / exploration_time_s : 0.0; }
    };
}  // namespace ompl_scope
