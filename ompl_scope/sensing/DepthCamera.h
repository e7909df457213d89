/* ompl_scope: simulated depth camera: a pinhole frustum of rays cast into the voxelised truth. */
#pragma once

#include "ompl_scope/mapping/ExplorationMap.h"
#include "ompl_scope/world/Problem.h"
#include "ompl_scope/world/Scene.h"

#include <random>
#include <vector>

namespace ompl_scope
{
    /** \brief Depth camera looking along the vehicle's yaw, level (no pitch): width x height rays
        on a pinhole grid spanning the horizontal and vertical field of view; a ray stops at the
        first occupied truth cell (hit) or at the maximum Euclidean range (no hit). Optional
        Gaussian depth noise, dropouts and pose jitter (SensorConfig). */
    class DepthCamera
    {
    public:
        /** \brief Camera of the given configuration; seed drives the noise only. */
        explicit DepthCamera(const SensorConfig &config, std::uint32_t seed = 1);
        /** \brief Configuration. */
        const SensorConfig &config() const { return config_; }
        /** \brief Casts a frame from position p with heading yaw into truth. */
        DepthFrame capture(const TruthGrid &truth, const Eigen::Vector3d &p, double yaw);
        /** \brief True when world point q lies inside the frustum seen from (p, yaw) and range. */
        bool inFrustum(const Eigen::Vector3d &p, double yaw, const Eigen::Vector3d &q) const;
        /** \brief Re-seeds the noise generator. */
        void seed(std::uint32_t s) { rng_.seed(s); }

    private:
        SensorConfig config_;
        std::vector<Eigen::Vector3d> dirs_;  // unit rays in the camera frame (x forward, z up)
        double tanH_, tanV_;
        std::mt19937 rng_;
        const TruthGrid *maskOf_{nullptr};     // truth the block mask was built for
        BlockGrid blocks_;
        std::vector<std::uint8_t> emptyBlock_;  // 1 = no occupied truth cell: rays skip it
    };
}  // namespace ompl_scope
