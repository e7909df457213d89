#include "ompl_scope/sensing/DepthCamera.h"

#include "ompl_scope/world/Raycast.h"

#include <cmath>

namespace ompl_scope
{
    namespace
    {
        // Cap of the truth's block distances: 1, so a ray steps over each empty block and never
        // jumps. A jump recomputes the crossing times (a division per axis), which costs more than
        // the few block steps it saves in rooms and corridors a few metres wide (cap 8: 14 % more
        // capture instructions per frame over a flight in the 25 x 25 maze, bench_perception).
        constexpr int kEmptyCap = 1;

        // Portable uniform and normal draws (std distributions differ between libraries).
        double uniform01(std::mt19937 &g)
        {
            return (g() >> 5) * (1.0 / 134217728.0);
        }
        double gaussian(std::mt19937 &g)
        {
            const double u1 = std::max(uniform01(g), 1e-12), u2 = uniform01(g);
            return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
        }
    }  // namespace

    DepthCamera::DepthCamera(const SensorConfig &config, std::uint32_t seed) : config_(config), rng_(seed)
    {
        tanH_ = std::tan(0.5 * config.hfov_deg * M_PI / 180.0);
        tanV_ = std::tan(0.5 * config.vfov_deg * M_PI / 180.0);
        dirs_.reserve((std::size_t)config.width * config.height);
        for (int r = 0; r < config.height; ++r)
            for (int c = 0; c < config.width; ++c)
            {
                // Pixel centres on the image plane at unit focal length.
                const double u = config.width > 1 ? (2.0 * (c + 0.5) / config.width - 1.0) * tanH_ : 0.0;
                const double v = config.height > 1 ? (2.0 * (r + 0.5) / config.height - 1.0) * tanV_ : 0.0;
                dirs_.push_back(Eigen::Vector3d(1.0, -u, v).normalized());
            }
    }

    DepthCamera::Frustum::Frustum(const DepthCamera &camera, const Eigen::Vector3d &p, double yaw)
      : p_(p)
      , cy_(std::cos(yaw))
      , sy_(std::sin(yaw))
      , range2_(camera.config_.range * camera.config_.range)
      , tanH_(camera.tanH_)
      , tanV_(camera.tanV_)
    {
    }

    DepthFrame DepthCamera::capture(const TruthGrid &truth, const Eigen::Vector3d &pIn, double yaw)
    {
        const GridGeometry &g = truth.geometry();
        if (maskOf_ != &truth)
        {
            // The truth is static: find its empty blocks and their distances once.
            caster_ = BlockRaycaster(g);
            const BlockGrid &blocks = caster_.blocks();
            std::vector<std::uint8_t> empty(blocks.size(), 1);
            const std::uint8_t *occ = truth.data().data();
            for (int z = 0; z < g.dims.z(); ++z)
                for (int y = 0; y < g.dims.y(); ++y)
                    for (int x = 0; x < g.dims.x(); ++x, ++occ)
                        if (*occ)
                            empty[blocks.indexOfCell(Cell(x, y, z))] = 0;
            emptyDist_ = BlockDistance(blocks, kEmptyCap);
            emptyDist_.refresh(Cell::Zero(), blocks.dims - Cell::Ones(), [&](std::size_t b) { return empty[b] != 0; });
            maskOf_ = &truth;
        }
        // The rays are cast first, split over the worker threads (the truth is read-only); the
        // noise, which draws from one generator in ray order, is applied after, in one thread.
        const double cy = std::cos(yaw), sy = std::sin(yaw);
        const Eigen::Vector3d p = pIn;
        const std::uint8_t *occ = truth.data().data();
        casts_.resize(dirs_.size());
        const auto castPart = [&](unsigned, std::size_t r0, std::size_t r1)
        {
            for (std::size_t r = r0; r < r1; ++r)
            {
                const Eigen::Vector3d &dc = dirs_[r];
                const Eigen::Vector3d d(cy * dc.x() - sy * dc.y(), sy * dc.x() + cy * dc.y(), dc.z());
                RayCast &rc = casts_[r];
                rc.hit = false;
                caster_.traverse(
                    p, p + config_.range * d, [&](std::size_t b) { return emptyDist_[b]; },
                    [&](std::size_t i, const Cell &c)
                    {
                        if (occ[i])
                        {
                            rc.hit = true;
                            rc.cell = c;
                            return false;
                        }
                        return true;
                    });
            }
        };
        if (workers_ && workers_->size() > 1)
            workers_->parallelFor(dirs_.size(), castPart);
        else
            castPart(0, 0, dirs_.size());

        DepthFrame f;
        // Rays are cast from the true pose; the frame reports the pose the map believes (the true
        // one plus the jitter) and its hits shifted with it, as a pose estimate's error does.
        Eigen::Vector3d poseError = Eigen::Vector3d::Zero();
        if (config_.pose_jitter > 0)
            poseError = config_.pose_jitter * Eigen::Vector3d(gaussian(rng_), gaussian(rng_), gaussian(rng_));
        f.origin = p + poseError;
        f.ends.reserve(dirs_.size());
        f.hit.reserve(dirs_.size());
        const bool noisy = config_.noise_sigma > 0 || config_.noise_sigma_per_m > 0;
        for (std::size_t r = 0; r < dirs_.size(); ++r)
        {
            if (config_.dropout > 0 && uniform01(rng_) < config_.dropout)
                continue;
            const Eigen::Vector3d &dc = dirs_[r];
            const Eigen::Vector3d d(cy * dc.x() - sy * dc.y(), sy * dc.x() + cy * dc.y(), dc.z());
            const Eigen::Vector3d far = p + config_.range * d;
            bool hit = casts_[r].hit;
            const Cell &hitCell = casts_[r].cell;
            Eigen::Vector3d end = far;
            if (hit)
            {
                // Entry point of the ray into the hit cell, nudged inside it so that the map's own
                // DDA from the same origin ends in the same cell.
                const Eigen::Vector3d lo = g.origin + g.res * hitCell.cast<double>();
                double tEnter = 0.0;
                for (int i = 0; i < 3; ++i)
                {
                    if (std::abs(d[i]) < 1e-12)
                        continue;
                    const double t0 = (lo[i] - p[i]) / d[i], t1 = (lo[i] + g.res - p[i]) / d[i];
                    tEnter = std::max(tEnter, std::min(t0, t1));
                }
                double depth = tEnter;
                if (noisy)
                    depth += (config_.noise_sigma + config_.noise_sigma_per_m * depth) * gaussian(rng_);
                depth = std::max(0.0, depth);
                // Noise-free rays land in the hit cell; noisy ones wherever the noise puts them.
                end = p + d * (noisy ? depth : tEnter + 1e-3 * g.res);
                if (noisy && depth > config_.range)
                {
                    end = far;
                    hit = false;
                }
            }
            else if (!g.bounds().contains(far))
            {
                // Clip to the map so the map's DDA stops at its edge.
                double tMax = config_.range;
                const Box3 b = g.bounds();
                for (int i = 0; i < 3; ++i)
                {
                    if (d[i] > 1e-12)
                        tMax = std::min(tMax, (b.max[i] - p[i]) / d[i] - 1e-6);
                    else if (d[i] < -1e-12)
                        tMax = std::min(tMax, (b.min[i] - p[i]) / d[i] - 1e-6);
                }
                end = p + d * std::max(0.0, tMax);
            }
            f.ends.push_back((end + poseError).cast<float>());
            f.hit.push_back(hit ? 1 : 0);
        }
        return f;
    }
}  // namespace ompl_scope
