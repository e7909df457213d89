// SCOPE's proximal planner (paper III-C): start nodes, candidates within 2 hops, C_pos, PIR,
// secondary targets for the yaw.
#include "ompl_scope/planners/scope/ScopePlanner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace ompl_scope
{
    double scopeInitTime(const Eigen::Vector3d &v, const Eigen::Vector3d &d0, double vMax, double aMax)
    {
        const double vc = v.dot(d0);
        const double a = std::abs(vc);
        double t = (vMax - a) * (vMax - a) / (2.0 * vMax * aMax);
        if (vc < 0)
            t += 2.0 * a / aMax;
        return t;
    }

    double scopePositionCost(const std::vector<Eigen::Vector3d> &path, const Eigen::Vector3d &v0, double vMax,
                             double aMax, double vzMax)
    {
        double L = 0.0, dz = 0.0, turns = 0.0, tInit = 0.0;
        Eigen::Vector3d prevDir = Eigen::Vector3d::Zero();
        bool first = true;
        for (std::size_t i = 1; i < path.size(); ++i)
        {
            const Eigen::Vector3d seg = path[i] - path[i - 1];
            const double len = seg.norm();
            if (len < 1e-9)
                continue;
            const Eigen::Vector3d d = seg / len;
            L += len;
            dz += std::abs(seg.z());
            if (first)
                tInit = scopeInitTime(v0, d, vMax, aMax);
            else
                turns += scopeInitTime(prevDir * vMax, d, vMax, aMax);
            prevDir = d;
            first = false;
        }
        return L / vMax + tInit + turns + dz / vzMax;
    }

    bool ScopePlanner::bestViewpoint(const PlanningContext &ctx, int node, Candidate &c, bool refine) const
    {
        // The node's most informative viewpoint over the clusters it owns (with viewpoint_tolerance,
        // the quickest of the nearly most informative).
        c.node = node;
        c.vp = nullptr;
        const Eigen::Vector3d p = ctx.state.position;
        // The goal still ahead of the vehicle stays usable however near: sensing from it is what
        // retires a frontier it cannot clear, and one left unvisited is a flight back later.
        const bool closingIn = approachGoal_ && haveGoal_ && ctx.state.velocity.dot(goal_ - p) > 0.0;
        auto usable = [&](const Viewpoint &vp)
        {
            return !ctx.blacklist.contains(vp.position) &&
                   ((vp.position - p).norm() >= minGoalDist_ || (closingIn && (vp.position - goal_).norm() < 0.3));
        };
        for (const auto &cl : assign_->nodes()[node].clusters)
        {
            const FrontierCluster *f = ctx.frontier.find(cl.first);
            if (f == nullptr)
                continue;
            for (const Viewpoint &vp : f->viewpoints)
            {
                if (!usable(vp))
                    continue;
                if (c.vp == nullptr || vp.gain > c.vp->gain)
                {
                    c.vp = &vp;
                    c.cluster = f;
                }
                break;
            }
        }
        if (c.vp == nullptr || !refine || viewpointTolerance_ <= 0.0)
            return c.vp != nullptr;
        // Nearly as informative is as good: of those, the quickest to reach (straight line, the
        // turn from the vehicle's velocity), so the goal is not the far side of what it sees.
        const VehicleLimits &lim = ctx.problem.vehicle;
        const double floor = (1.0 - viewpointTolerance_) * c.vp->gain;
        auto quick = [&](const Viewpoint &vp)
        {
            const Eigen::Vector3d d = vp.position - p;
            const double len = d.norm();
            double q =
                len < 1e-9 ? 0.0 : len / lim.v_max + scopeInitTime(ctx.state.velocity, d / len, lim.v_max, lim.a_max);
            // Goal stability, as between candidates: near-equal viewpoints must not trade places.
            return haveGoal_ && (vp.position - goal_).norm() < 1.0 ? q * (1.0 - switchMargin_) : q;
        };
        double best = quick(*c.vp);
        for (const auto &cl : assign_->nodes()[node].clusters)
        {
            const FrontierCluster *f = ctx.frontier.find(cl.first);
            if (f == nullptr)
                continue;
            for (const Viewpoint &vp : f->viewpoints)  // sorted by gain, most first
            {
                if (vp.gain < floor)
                    break;
                if (!usable(vp))
                    continue;
                const double t = quick(vp);
                if (t < best)
                {
                    best = t;
                    c.vp = &vp;
                    c.cluster = f;
                }
            }
        }
        return true;
    }

    std::vector<Eigen::Vector3d> ScopePlanner::nodePath(const GraphSearch &gs, int node) const
    {
        std::vector<Eigen::Vector3d> out;
        for (int id : gs.pathTo(node))
            out.push_back(graph_->nodes()[id].position);
        return out;
    }

    std::pair<std::size_t, std::size_t> scopeRouteSpan(std::size_t n,
                                                       const std::function<bool(std::size_t)> &seenFromVehicle,
                                                       const std::function<bool(std::size_t)> &seesViewpoint,
                                                       const std::function<bool()> &viewpointSeenFromVehicle, bool trim)
    {
        std::size_t first = 0, last = n;
        while (first + 1 < last && first < 3 && seenFromVehicle(first + 1))
            ++first;
        if (trim && last >= first + 2 && seesViewpoint(last - 2))
            --last;  // the viewpoint is seen before its node: no detour to the node and back
        if (trim && last == first + 1 && viewpointSeenFromVehicle())
            last = first;
        return {first, last};
    }

    namespace
    {
        // Smallest f(j, d, |d|) over the other viewpoints j (d = vp[j] - vp[i], coincident ones
        // skipped), 0 when there is none: the next leg and its lower bound share it.
        template <typename F>
        double minOverOthers(const std::vector<Eigen::Vector3d> &vp, std::size_t i, F f)
        {
            double best = -1.0;
            for (std::size_t j = 0; j < vp.size(); ++j)
            {
                const Eigen::Vector3d d = vp[j] - vp[i];
                const double len = d.norm();
                if (j == i || len < 1e-9)
                    continue;
                const double t = f(j, d, len);
                if (best < 0.0 || t < best)
                    best = t;
            }
            return std::max(0.0, best);
        }
    }  // namespace

    double scopeNextLegTime(const std::vector<Eigen::Vector3d> &vp, std::size_t i, const Eigen::Vector3d &arrive,
                            double vMax, double aMax)
    {
        return minOverOthers(vp, i,
                             [&](std::size_t, const Eigen::Vector3d &d, double len)
                             { return len / vMax + scopeInitTime(arrive * vMax, d / len, vMax, aMax); });
    }

    std::vector<double> scopeNextLegTimes(const std::vector<Eigen::Vector3d> &vp,
                                          const std::vector<Eigen::Vector3d> &arrive, double vMax, double aMax)
    {
        std::vector<double> next(vp.size(), 0.0);
        for (std::size_t i = 0; i < vp.size(); ++i)
            next[i] = scopeNextLegTime(vp, i, arrive[i], vMax, aMax);
        return next;
    }

    double scopeOpenPathTime(const std::vector<Eigen::Vector3d> &pts, std::size_t from, const Eigen::Vector3d &arrive,
                             double vMax, double aMax, std::size_t *first)
    {
        // At most sequence_length (7) points: every order of the others, (n - 1)! of them.
        std::vector<std::size_t> rest;
        for (std::size_t j = 0; j < pts.size(); ++j)
            if (j != from)
                rest.push_back(j);
        double best = rest.empty() ? 0.0 : std::numeric_limits<double>::infinity();
        do
        {
            double t = 0.0;
            std::size_t at = from;
            Eigen::Vector3d dir = arrive;
            for (std::size_t j : rest)
            {
                const Eigen::Vector3d d = pts[j] - pts[at];
                const double len = d.norm();
                if (len > 1e-9)
                {
                    const Eigen::Vector3d u = d / len;
                    t += len / vMax + scopeInitTime(dir * vMax, u, vMax, aMax);
                    dir = u;
                }
                at = j;
            }
            if (t < best && first != nullptr)
                *first = rest.front();
            best = std::min(best, t);
        } while (std::next_permutation(rest.begin(), rest.end()));
        return best;
    }

    std::vector<Eigen::Vector3d> ScopePlanner::route(const PlanningContext &ctx, const GraphSearch &gs,
                                                     const Candidate &c)
    {
        const std::vector<int> ids = gs.pathTo(c.node);
        auto pos = [&](std::size_t i) { return graph_->nodes()[ids[i]].position; };
        auto seen = [&](std::size_t i)
        {
            // Candidates share their first nodes: each is tested once per iteration.
            auto it = seenFromStart_.find(ids[i]);
            if (it == seenFromStart_.end())
                it =
                    seenFromStart_.emplace(ids[i], ctx.checker.segmentFreeInGrid(routeStart_, pos(i), *ctx.esdf)).first;
            return it->second;
        };
        const auto span = scopeRouteSpan(
            ids.size(), seen,
            [&](std::size_t i) { return ctx.checker.segmentFreeInGrid(pos(i), c.vp->position, *ctx.esdf); },
            [&] { return ctx.checker.segmentFreeInGrid(routeStart_, c.vp->position, *ctx.esdf); }, trimRoute_);
        std::vector<Eigen::Vector3d> out;
        for (std::size_t i = span.first; i < span.second; ++i)
            out.push_back(pos(i));
        return out;
    }

    bool ScopePlanner::proximal(const PlanningContext &ctx, const GraphSearch &gs, const std::vector<int> &hops,
                                const std::vector<int> &activated, Candidate &out)
    {
        const VehicleLimits &lim = ctx.problem.vehicle;
        const Eigen::Vector3d p = ctx.state.position;
        std::vector<Candidate> cands;
        std::vector<Eigen::Vector3d> vps;
        for (int id : activated)
        {
            if (hops[id] < 0 || hops[id] >= 3)  // h_skel < 3
                continue;
            Candidate c;
            if (!bestViewpoint(ctx, id, c))
                continue;
            cands.push_back(c);
            vps.push_back(c.vp->position);
        }
        if (cands.empty())
            return false;
        // Isolated regions first (PIR): finish them now rather than come back later.
        std::vector<std::size_t> pool;
        if (usePir_)
            for (std::size_t i = 0; i < cands.size(); ++i)
            {
                auto r = regions_.regionOf.find(cands[i].node);
                if (r != regions_.regionOf.end() && regions_.regions[r->second].s_iso > isoThr_)
                    pool.push_back(i);
            }
        if (pool.empty())
            for (std::size_t i = 0; i < cands.size(); ++i)
                pool.push_back(i);
        // A sequence scores its n cheapest candidates by C_pos alone first: the bound is C_pos's.
        const std::size_t seqN = sequenceLength_ >= 2 && lookahead_ > 0.0 ? (std::size_t)sequenceLength_ : 0;
        // The exact cost needs the route's segment tests, so candidates are costed in the order of a
        // lower bound (straight line, no turns, nearest neighbour as the next leg) and the search
        // stops when the bound exceeds the best cost: the same choice as costing all of them.
        std::vector<double> bound(cands.size(), 0.0);
        for (std::size_t i : pool)
        {
            const Eigen::Vector3d d = vps[i] - p;
            double b = d.norm() / lim.v_max + std::abs(d.z()) / lim.v_max;
            if (lookahead_ > 0.0 && seqN == 0)
            {
                const double nearest =
                    minOverOthers(vps, i, [](std::size_t, const Eigen::Vector3d &, double len) { return len; });
                b += lookahead_ * nearest / lim.v_max;
            }
            if (nearGoal(cands[i]) && seqN == 0)
                b *= 1.0 - switchMargin_;
            bound[i] = b * (1.0 - 1e-9);  // below the exact cost despite rounding
        }
        std::stable_sort(pool.begin(), pool.end(), [&](std::size_t a, std::size_t b) { return bound[a] < bound[b]; });
        std::size_t best = pool.front();
        double bestCost = std::numeric_limits<double>::infinity();
        std::vector<std::size_t> costed;  // sequence: candidates costed, cheapest first
        std::vector<Eigen::Vector3d> arrive(cands.size(), Eigen::Vector3d::Zero());
        for (std::size_t i : pool)
        {
            if (bound[i] > bestCost)
                break;
            Candidate &c = cands[i];
            std::vector<Eigen::Vector3d> path{p};
            if (trimRoute_)
            {
                c.route = route(ctx, gs, c);
                c.routed = true;
            }
            for (const auto &q : trimRoute_ ? c.route : nodePath(gs, c.node))
                path.push_back(q);
            path.push_back(c.vp->position);
            c.cost = scopePositionCost(path, ctx.state.velocity, lim.v_max, lim.a_max, lim.v_max);
            const Eigen::Vector3d last = path.back() - path[path.size() - 2];
            arrive[i] = last.norm() > 1e-9 ? Eigen::Vector3d(last.normalized()) : Eigen::Vector3d::Zero();
            if (seqN > 0)
            {
                // Keep the n cheapest viewpoints (nodes sharing a cluster offer the same one: it
                // counts once, by its cheaper route); the search stops once the n-th is below
                // every bound left.
                auto same =
                    std::find_if(costed.begin(), costed.end(), [&](std::size_t j) { return cands[j].vp == c.vp; });
                if (same != costed.end())
                {
                    if (cands[*same].cost <= c.cost)
                        continue;
                    costed.erase(same);
                }
                costed.insert(
                    std::upper_bound(costed.begin(), costed.end(), i,
                                     [&](std::size_t a, std::size_t b) { return cands[a].cost < cands[b].cost; }),
                    i);
                if (costed.size() > seqN)
                    costed.pop_back();
                if (costed.size() == seqN)
                    bestCost = cands[costed.back()].cost;
                continue;
            }
            if (lookahead_ > 0.0)
            {
                // A two-viewpoint sequence: do not fly past a viewpoint that must be come back to.
                c.cost += lookahead_ * scopeNextLegTime(vps, i, arrive[i], lim.v_max, lim.a_max);
            }
            // Stay on the current goal unless another is better by the margin (no oscillation).
            if (nearGoal(c))
                c.cost *= 1.0 - switchMargin_;
            if (c.cost < bestCost || (c.cost == bestCost && i < best))
            {
                bestCost = c.cost;
                best = i;
            }
        }
        if (seqN > 0)
            best = bestOfSequence(ctx, cands, vps, arrive, costed, best);
        out = cands[best];
        return true;
    }

    bool ScopePlanner::nearGoal(const Candidate &c) const
    {
        return haveGoal_ && (c.vp->position - goal_).norm() < 1.0;
    }

    std::size_t ScopePlanner::bestOfSequence(const PlanningContext &ctx, std::vector<Candidate> &cands,
                                             const std::vector<Eigen::Vector3d> &vps,
                                             const std::vector<Eigen::Vector3d> &arrive,
                                             const std::vector<std::size_t> &costed, std::size_t best) const
    {
        // The paper's "viewpoint sequences in the vicinity": each of the n cheapest, followed by
        // the best order of the others.
        const VehicleLimits &lim = ctx.problem.vehicle;
        std::vector<Eigen::Vector3d> pts;
        for (std::size_t i : costed)
            pts.push_back(vps[i]);
        double bestCost = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < costed.size(); ++k)
        {
            Candidate &c = cands[costed[k]];
            std::size_t first = k;
            c.cost += lookahead_ * scopeOpenPathTime(pts, k, arrive[costed[k]], lim.v_max, lim.a_max, &first);
            c.next = first != k ? cands[costed[first]].vp : nullptr;
            if (nearGoal(c))
                c.cost *= 1.0 - switchMargin_;
            if (c.cost < bestCost || (c.cost == bestCost && costed[k] < best))
            {
                bestCost = c.cost;
                best = costed[k];
            }
        }
        return best;
    }

    double ScopePlanner::refineYaw(const PlanningContext &ctx, const Candidate &c,
                                   const std::vector<int> &activated) const
    {
        // Secondary targets (activated nodes within one hop of the primary) turn the heading
        // towards where exploration goes next, if the primary frontier stays in view.
        if (!secondaryYaw_)
            return c.vp->yaw;
        std::vector<Eigen::Vector3d> pts = c.cluster->samples;
        bool any = false;
        for (int nb : graph_->nodes()[c.node].adj)
            if (std::binary_search(activated.begin(), activated.end(), nb))
            {
                const NodeFrontier &nf = assign_->nodes()[nb];
                for (int k = 0; k < std::min(nf.count, 8); ++k)
                    pts.push_back(nf.centroid());
                any = true;
            }
        if (!any)
            return c.vp->yaw;
        const double yaw = FrontierManager::facingYaw(c.vp->position, pts);
        const int g0 = ctx.frontier.visibleCount(c.vp->position, c.vp->yaw, c.cluster->samples);
        const int g1 = ctx.frontier.visibleCount(c.vp->position, yaw, c.cluster->samples);
        return g1 >= 0.8 * g0 ? yaw : c.vp->yaw;
    }

    PlanResult ScopePlanner::emit(const PlanningContext &ctx, const GraphSearch &gs, const Candidate &c,
                                  const std::vector<int> &activated)
    {
        const double yaw = refineYaw(ctx, c, activated);
        double dyaw = std::abs(std::remainder(yaw - goalYaw_, 2.0 * M_PI));
        if (haveGoal_ && ctx.remaining_s > 0.0 && (c.vp->position - goal_).norm() < 0.3 && dyaw < 0.3)
            return PlanResult::keep(c.node);
        PlanResult r = PlanResult::makeGoal(c.vp->position, yaw, c.node);
        r.path = c.routed ? c.route : route(ctx, gs, c);  // the path hint along the skeleton
        if (c.next != nullptr)  // the sequence's next viewpoint: the flight passes the goal towards it
        {
            r.next = c.next->position;
            r.next_yaw = c.next->yaw;
        }
        haveGoal_ = true;
        commitTo(*c.cluster);
        goal_ = c.vp->position;
        goalYaw_ = yaw;
        return r;
    }
}  // namespace ompl_scope
