#include "harness/ReplayRecorder.h"

#include "ompl_scope/planners/scope/ScopePlanner.h"

#include <chrono>
#include <map>

namespace ompl_scope
{
    namespace harness
    {
        ReplayRecorder::ReplayRecorder(const Simulator &sim, const ExplorationPlanner &planner, int graphEvery)
          : sim_(sim), planner_(planner), graphEvery_(std::max(1, graphEvery))
        {
        }

        void ReplayRecorder::attach(Simulator &sim)
        {
            sim.options().frame_observer = [this](double t, int it, const MapUpdate &u) { observe(t, it, u); };
        }

        void ReplayRecorder::observe(double /*t*/, int iterations, const MapUpdate &update)
        {
            const auto t0 = std::chrono::steady_clock::now();
            const ExplorationMap &map = sim_.map();
            ReplayFrame f;
            auto visit = [&](std::size_t i)
            {
                const bool occ = map.state(i) == Voxel::Occupied;
                if (occ != occupied_[i])
                {
                    occupied_[i] = occ;
                    (occ ? f.added : f.removed).push_back((std::uint32_t)i);
                }
            };
            if (frames_.empty())
            {
                // The first frame also carries what the map held before it (the start's cells).
                occupied_.assign(map.geometry().size(), false);
                lastGraphIteration_ = -1;
                graphs_.clear();
                for (std::size_t i = 0; i < occupied_.size(); ++i)
                    visit(i);
            }
            else
                for (std::size_t i : update.changed)
                    visit(i);
            frames_.push_back(std::move(f));
            if (iterations != lastGraphIteration_ &&
                (lastGraphIteration_ < 0 || iterations >= lastGraphIteration_ + graphEvery_))
                snapshotGraph(iterations);
            ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        }

        void ReplayRecorder::finish()
        {
            const auto t0 = std::chrono::steady_clock::now();
            if (!frames_.empty() && (graphs_.empty() || graphs_.back().frame + 1 != frames_.size()))
                snapshotGraph(lastGraphIteration_ + 1);
            ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        }

        void ReplayRecorder::snapshotGraph(int iterations)
        {
            const auto *scope = dynamic_cast<const ScopePlanner *>(&planner_);
            if (scope == nullptr || scope->graph() == nullptr || frames_.empty())
                return;
            lastGraphIteration_ = iterations;
            const GridGeometry &g = sim_.map().geometry();
            const RegionResult &regions = scope->regions();
            ReplayGraph out;
            out.frame = (std::uint32_t)(frames_.size() - 1);
            out.iteration = iterations;
            const auto &nodes = scope->graph()->nodes();
            std::map<int, std::uint32_t> local;
            for (int id = 0; id < (int)nodes.size(); ++id)
            {
                if (!nodes[id].alive)
                    continue;
                const Cell c = g.cellOf(nodes[id].position);
                if (!g.inside(c))
                    continue;
                local[id] = (std::uint32_t)out.nodes.size();
                out.nodes.push_back((std::uint32_t)g.index(c));
                const auto r = regions.regionOf.find(id);
                out.tags.push_back(r == regions.regionOf.end() ? 0u : (std::uint32_t)r->second + 1u);
            }
            for (const auto &kv : local)
                for (int nb : nodes[kv.first].adj)
                {
                    const auto it = local.find(nb);
                    if (it != local.end() && kv.second < it->second)
                        out.edges.emplace_back(kv.second, it->second);
                }
            for (const Region &reg : regions.regions)
            {
                out.n_ext.push_back(reg.n_ext);
                out.s_iso.push_back(reg.s_iso);
            }
            graphs_.push_back(std::move(out));
        }
    }  // namespace harness
}  // namespace ompl_scope
