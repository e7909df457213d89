/* ompl_scope: an exploration problem as a problem file (YAML) describes it. */
#pragma once

#include "ompl_scope/world/Grid.h"
#include "ompl_scope/world/Scene.h"

#include <cstdint>
#include <map>
#include <string>

namespace ompl_scope
{
    /** \brief Depth camera model (the paper's: 115 x 92 deg, 5 m, 15 Hz). */
    struct SensorConfig
    {
        /** \brief Horizontal field of view in degrees. */
        double hfov_deg{115.0};
        /** \brief Vertical field of view in degrees. */
        double vfov_deg{92.0};
        /** \brief Maximum range in metres. */
        double range{5.0};
        /** \brief Frame rate in Hz. */
        double rate_hz{15.0};
        /** \brief Rays per row. */
        int width{160};
        /** \brief Rays per column. */
        int height{120};
        /** \brief Gaussian depth noise: sigma = noise_sigma + noise_sigma_per_m * depth (m). */
        double noise_sigma{0.0};
        /** \brief Range-proportional part of the depth noise sigma (per metre). */
        double noise_sigma_per_m{0.0};
        /** \brief Probability that a ray returns nothing. */
        double dropout{0.0};
        /** \brief Gaussian pose jitter of the sensing origin (m). */
        double pose_jitter{0.0};
    };

    /** \brief Vehicle model and limits (the paper's: 2 m/s, 3 m/s^2 per axis, 1.57 rad/s). */
    struct VehicleLimits
    {
        /** \brief Collision radius of the vehicle sphere (m). */
        double radius{0.2};
        /** \brief Per-axis velocity bound (m/s). */
        double v_max{2.0};
        /** \brief Per-axis acceleration bound (m/s^2). */
        double a_max{3.0};
        /** \brief Yaw-rate bound (rad/s). */
        double yaw_rate_max{1.57};
    };

    /** \brief Where the scene comes from: a file (STL / PCD / .bt / .ot) or a generator. */
    struct SceneSource
    {
        /** \brief Scene file, resolved against the maps folder when relative; empty for generators. */
        std::string file;
        /** \brief EPEE scene yaml holding T_m_w and scale (optional, resolved like file). */
        std::string epee_config;
        /** \brief Dilation of the voxelised truth in cells (1 closes pinholes in point clouds). */
        int inflate{0};
        /** \brief Generator name: office, maze, tunnel, two_floor; empty for files. */
        std::string generator;
        /** \brief Generator seed. */
        std::uint32_t seed{1};
        /** \brief Generator-specific numeric settings (each generator lists its own keys). */
        std::map<std::string, double> params;
    };

    /** \brief A complete exploration problem. */
    struct Problem
    {
        /** \brief Problem name (file stem unless given). */
        std::string name;
        /** \brief Path of the problem file it was read from (for messages). */
        std::string path;
        /** \brief Scene source. */
        SceneSource scene;
        /** \brief Map bounds: the exploration map covers exactly these. */
        Box3 map_bounds;
        /** \brief Task box: coverage is counted inside it and frontiers live in it. */
        Box3 task_box;
        /** \brief Start position (m). */
        Eigen::Vector3d start{0, 0, 1};
        /** \brief Start yaw (rad). */
        double start_yaw{0.0};
        /** \brief Map resolution (m). */
        double resolution{0.1};
        /** \brief Sensor model. */
        SensorConfig sensor;
        /** \brief Vehicle limits. */
        VehicleLimits vehicle;
        /** \brief Simulated-time limit of one exploration run (s). */
        double time_limit{900.0};
    };

    /** \brief Reads a problem YAML. Relative scene paths resolve against mapsDir when it is not
        empty, else $OMPL_SCOPE_MAPS, else the problem file's folder. Unknown or missing keys,
        wrong types, an inverted or empty box, a task box outside the map, a start outside the
        map are InputErrors naming the file and the key. */
    Problem loadProblem(const std::string &path, const std::string &mapsDir = "");

    /** \brief Builds the scene of a problem (loads or generates, transforms, voxelises over the
        map bounds at the resolution, builds the FCL truth model). Throws InputError for missing
        or malformed scene files and for a start whose vehicle sphere touches the truth. */
    Scene buildScene(const Problem &problem);

    /** \brief Procedural scene generators (seeded, deterministic): "office" (rooms, corridors,
        doors, furniture), "maze", "tunnel", "two_floor" (two storeys joined by a staircase).
        The mesh is in world coordinates inside bounds; params override the generator defaults
        (unknown keys are InputErrors). */
    TriangleMesh generateScene(const std::string &generator, std::uint32_t seed, const Box3 &bounds,
                               const std::map<std::string, double> &params);

    /** \brief Every parameter a generator accepts, with its default. Throws
        InputError("<api>", "generator", ...) for an unknown generator name. */
    std::map<std::string, double> generatorDefaults(const std::string &generator);

    /** \brief Box the generated scene will occupy (floor slab to roof) for these params; checks
        the keys and their ranges (InputError("<api>", key, ...)) without building the mesh. */
    Box3 generatorExtent(const std::string &generator, const std::map<std::string, double> &params);
}  // namespace ompl_scope
