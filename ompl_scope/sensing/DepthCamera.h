/* ompl_scope: simulated depth camera: a pinhole frustum of rays cast into the voxelised truth. */
#pragma once

#include "ompl_scope/sensing/DepthFrame.h"
#include "ompl_scope/util/WorkerPool.h"
#include "ompl_scope/world/BlockDistance.h"
#include "ompl_scope/world/BlockRaycast.h"
#include "ompl_scope/world/Problem.h"
#include "ompl_scope/world/Scene.h"

#include <cmath>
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
        /** \brief The frustum seen from one pose, for testing many points (the heading's sine and
            cosine computed once). */
        class Frustum
        {
        public:
            /** \brief Frustum of camera seen from (p, yaw). */
            Frustum(const DepthCamera &camera, const Eigen::Vector3d &p, double yaw);
            /** \brief True when world point q lies inside it and within range. */
            bool contains(const Eigen::Vector3d &q) const
            {
                const Eigen::Vector3d d = q - p_;
                if (d.squaredNorm() > range2_)
                    return false;
                const double fwd = cy_ * d.x() + sy_ * d.y();
                if (fwd <= 1e-6)
                    return false;
                const double left = -sy_ * d.x() + cy_ * d.y();
                return std::abs(left) <= tanH_ * fwd && std::abs(d.z()) <= tanV_ * fwd;
            }

        private:
            Eigen::Vector3d p_;
            double cy_, sy_, range2_, tanH_, tanV_;
        };
        /** \brief True when world point q lies inside the frustum seen from (p, yaw) and range. */
        bool inFrustum(const Eigen::Vector3d &p, double yaw, const Eigen::Vector3d &q) const
        {
            return Frustum(*this, p, yaw).contains(q);
        }
        /** \brief Re-seeds the noise generator. */
        void seed(std::uint32_t s) { rng_.seed(s); }
        /** \brief Casts the rays of a frame on these threads (null: the caller's only); the frame
            does not depend on it. The pool must outlive the camera or be reset to null. */
        void setWorkers(WorkerPool *workers) { workers_ = workers; }

    private:
        SensorConfig config_;
        std::vector<Eigen::Vector3d> dirs_;  // unit rays in the camera frame (x forward, z up)
        double tanH_, tanV_;
        std::mt19937 rng_;
        const TruthGrid *maskOf_{nullptr};  // truth the caster and distances were built for
        BlockRaycaster caster_;
        BlockDistance emptyDist_;  // per block: distance to the nearest block holding an occupied cell
        struct RayCast
        {
            bool hit;
            Cell cell;  // the first occupied cell, when hit
        };
        std::vector<RayCast> casts_;  // per ray of the frame being captured
        WorkerPool *workers_{nullptr};
    };
}  // namespace ompl_scope
