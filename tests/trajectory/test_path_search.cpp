/* Lattice A*, shortcut (greedy + OMPL PathSimplifier) and the TrajectoryPlanner end to end. */
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/trajectory/TrajectoryPlanner.h"

#include <gtest/gtest.h>

#include <random>
#include <thread>

using namespace ompl_scope;

namespace
{
    struct Box
    {
        Eigen::Vector3d lo, hi;
        double dist(const Eigen::Vector3d &p) const { return (p.cwiseMax(lo).cwiseMin(hi) - p).norm(); }
    };
    // Boxes inflated by the vehicle radius inside bounds; segments checked every 0.05 m.
    struct BoxWorld
    {
        Box3 bounds;
        std::vector<Box> boxes;
        double radius{0.2};
        bool point(const Eigen::Vector3d &p) const
        {
            if (!bounds.contains(p))
                return false;
            for (const Box &b : boxes)
                if (b.dist(p) <= radius)
                    return false;
            return true;
        }
        PointValidFn pointFn() const
        {
            return [this](const Eigen::Vector3d &p) { return point(p); };
        }
        SegmentValidFn segmentFn() const
        {
            return [this](const Eigen::Vector3d &a, const Eigen::Vector3d &b)
            { return sampledSegmentValid(pointFn(), a, b, 0.05); };
        }
        ompl::base::SpaceInformationPtr si() const
        {
            return makeFunctionSpaceInformation(makeExplorationStateSpace(bounds), pointFn(), segmentFn());
        }
    };

    // The searches here are bounded by max_expansions alone: a wall-clock budget would make a
    // result follow the machine's load (a loaded sanitizer build runs out of it).
    constexpr double kNoWallBudget = 1e9;

    // 20 x 10 x 3 room with a wall at x = 10 leaving a 1.5 m gap at y in [8.5, 10].
    BoxWorld wallWorld()
    {
        BoxWorld w;
        w.bounds.min = {0, 0, 0}, w.bounds.max = {20, 10, 3};
        w.boxes = {{{9.8, -1, -1}, {10.2, 8.5, 4}}};
        return w;
    }
}  // namespace

TEST(PathSearch, FindsPathAroundWall)
{
    BoxWorld w = wallWorld();
    PathSearchParams p;
    p.time_budget = kNoWallBudget;
    PathSearch search(w.pointFn(), w.segmentFn(), p);
    const Eigen::Vector3d s(2, 2, 1.5), g(18, 2, 1.5);
    auto path = search.search(s, g);
    ASSERT_TRUE(path);
    EXPECT_EQ(path->front(), s);
    EXPECT_EQ(path->back(), g);
    EXPECT_TRUE(pathValid(*path, w.segmentFn()));
    EXPECT_GT(pathLength(*path), 2 * std::hypot(8.0, 6.6) - 0.5);  // must go via the gap
    std::printf("A*: %zu expansions, %.2f ms, length %.2f\n", search.stats().expansions, search.stats().ms,
                pathLength(*path));
}

TEST(PathSearch, FailsWithinBudgetWhenGoalEnclosed)
{
    BoxWorld w = wallWorld();
    w.boxes.clear();
    const Eigen::Vector3d g(15, 5, 1.5);
    for (int a = 0; a < 3; ++a)  // closed cage around the goal
    {
        Eigen::Vector3d lo = g - Eigen::Vector3d::Constant(1.2), hi = g + Eigen::Vector3d::Constant(1.2);
        Eigen::Vector3d lo2 = lo, hi2 = hi;
        hi2[a] = lo[a] + 0.1, lo2[a] = hi[a] - 0.1;
        w.boxes.push_back({lo, hi2});
        w.boxes.push_back({lo2, hi});
    }
    w.bounds.max.z() = 3.0;
    PathSearchParams p;
    p.time_budget = 0.05;
    PathSearch search(w.pointFn(), w.segmentFn(), p);
    EXPECT_FALSE(search.search({2, 2, 1.5}, g));
    EXPECT_LE(search.stats().expansions, p.max_expansions);
}

namespace
{
    // A room of random pillars (seeded) in the wall world: many detours for the lattice.
    BoxWorld pillarWorld()
    {
        BoxWorld w = wallWorld();
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> ux(1.0, 19.0), uy(0.5, 9.5);
        for (int i = 0; i < 40; ++i)
        {
            const Eigen::Vector3d c(ux(rng), uy(rng), 1.5);
            w.boxes.push_back({c - Eigen::Vector3d(0.3, 0.3, 2.0), c + Eigen::Vector3d(0.3, 0.3, 2.0)});
        }
        return w;
    }
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pillarQueries(const BoxWorld &w)
    {
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> ux(0.5, 19.5), uy(0.5, 9.5), uz(0.5, 2.5);
        std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> q;
        while (q.size() < 40)
        {
            const Eigen::Vector3d a(ux(rng), uy(rng), uz(rng)), b(ux(rng), uy(rng), uz(rng));
            if (w.point(a) && w.point(b))
                q.emplace_back(a, b);
        }
        return q;
    }
}  // namespace

// Bounds whose every test fails outside (the map's grid, as the planners pass) change nothing but
// the node index: the dense per-thread one finds the paths of the hashed one, expansion for
// expansion, with a greedy weight and a budget (FUEL's cost searches) and with plain A*.
TEST(PathSearch, BoundedByWhereTestsFailItFindsTheUnboundedPaths)
{
    const BoxWorld w = pillarWorld();
    for (const double weight : {1.0, 1e4})
    {
        PathSearchParams p;
        p.step = 0.4;
        p.heuristic_weight = weight;
        p.max_expansions = 600;
        p.check_edges = false;
        p.time_budget = kNoWallBudget;
        PathSearch hashed(w.pointFn(), w.segmentFn(), p);
        p.bounds = w.bounds;
        PathSearch dense(w.pointFn(), w.segmentFn(), p);
        int found = 0, exhausted = 0;
        for (const auto &[a, b] : pillarQueries(w))
        {
            const auto r0 = hashed.search(a, b);
            const auto r1 = dense.search(a, b);
            ASSERT_EQ(r0.has_value(), r1.has_value());
            EXPECT_EQ(hashed.stats().expansions, dense.stats().expansions);
            if (r0)
            {
                ASSERT_EQ(r0->size(), r1->size());
                for (std::size_t i = 0; i < r0->size(); ++i)
                    EXPECT_EQ((*r0)[i], (*r1)[i]);
            }
            found += r0.has_value();
            exhausted += hashed.stats().budget_exhausted;
        }
        EXPECT_GT(found, 10);  // the comparison covers found paths...
        if (weight > 1.0)
            EXPECT_GT(exhausted, 0);  // ...and searches stopped by their budget
    }
}

// The dense index is per thread and reused from search to search: searches on two threads at once
// give what the same searches give one after another.
TEST(PathSearch, DenseSearchesOnTwoThreadsMatchOneThread)
{
    const BoxWorld w = pillarWorld();
    const auto queries = pillarQueries(w);
    PathSearchParams p;
    p.step = 0.4;
    p.max_expansions = 2000;
    p.time_budget = kNoWallBudget;
    p.bounds = w.bounds;
    auto lengths = [&](std::size_t from, std::size_t step)
    {
        PathSearch s(w.pointFn(), w.segmentFn(), p);
        std::vector<double> out(queries.size(), -1.0);
        for (std::size_t i = from; i < queries.size(); i += step)
            if (const auto r = s.search(queries[i].first, queries[i].second))
                out[i] = pathLength(*r);
        return out;
    };
    const std::vector<double> serial = lengths(0, 1);
    std::vector<double> even, odd;
    std::thread t0([&] { even = lengths(0, 2); }), t1([&] { odd = lengths(1, 2); });
    t0.join();
    t1.join();
    for (std::size_t i = 0; i < queries.size(); ++i)
        EXPECT_EQ(serial[i], i % 2 ? odd[i] : even[i]) << "query " << i;
}

// Bounds keep the lattice inside them: with the way round the wall outside, no path.
TEST(PathSearch, BoundsKeepNodesInside)
{
    BoxWorld w = wallWorld();
    PathSearchParams p;
    p.time_budget = kNoWallBudget;
    p.bounds = Box3{{0, 0, 0}, {20, 8.0, 3}};  // the gap is at y in [8.5, 10]
    PathSearch search(w.pointFn(), w.segmentFn(), p);
    EXPECT_FALSE(search.search({2, 2, 1.5}, {18, 2, 1.5}));
    p.bounds->max.y() = 10.0;
    PathSearch wide(w.pointFn(), w.segmentFn(), p);
    EXPECT_TRUE(wide.search({2, 2, 1.5}, {18, 2, 1.5}));
}

// Bounds too large for the dense index (over 2 M lattice points) take the hashed one, which must
// keep the lattice inside them just the same: the world's tests pass in the gap, so only the
// bounds stop the way round, and the extra bounds lie where the world's tests fail, so both
// indices expand the same nodes.
TEST(PathSearch, HashedIndexKeepsNodesInsideLargeBounds)
{
    const BoxWorld w = wallWorld();
    PathSearchParams p;
    p.time_budget = kNoWallBudget;
    p.bounds = Box3{{0, 0, 0}, {20, 8.0, 3}};  // the gap at y in [8.5, 10] is outside
    PathSearch dense(w.pointFn(), w.segmentFn(), p);
    EXPECT_FALSE(dense.search({2, 2, 1.5}, {18, 2, 1.5}));
    const std::size_t expanded = dense.stats().expansions;
    p.bounds = Box3{{0, -1000, 0}, {20, 8.0, 3}};  // about 100 x 5040 x 15 points: hashed
    PathSearch hashed(w.pointFn(), w.segmentFn(), p);
    EXPECT_FALSE(hashed.search({2, 2, 1.5}, {18, 2, 1.5}));
    EXPECT_EQ(expanded, hashed.stats().expansions);
    EXPECT_GT(expanded, 1000u);  // the whole bounded side of the wall was searched
}

TEST(Shortcut, NeverInvalidAndDeterministic)
{
    BoxWorld w = wallWorld();
    w.boxes.push_back({{4, 3, -1}, {5, 7, 4}});
    w.boxes.push_back({{14, 1, -1}, {15, 6, 4}});
    auto si = w.si();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> X(0.5, 19.5), Y(0.5, 9.5), Z(0.5, 2.5);
    PathSearchParams p;
    p.time_budget = kNoWallBudget;
    PathSearch search(w.pointFn(), w.segmentFn(), p);
    int tested = 0;
    for (int i = 0; i < 30; ++i)
    {
        const Eigen::Vector3d s(X(rng), Y(rng), Z(rng)), g(X(rng), Y(rng), Z(rng));
        if (!w.point(s) || !w.point(g))
            continue;
        auto path = search.search(s, g);
        ASSERT_TRUE(path);
        const Waypoints a = shortcut(*path, si, w.segmentFn()), b = shortcut(*path, si, w.segmentFn());
        ASSERT_TRUE(pathValid(a, w.segmentFn()));
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t k = 0; k < a.size(); ++k)
            ASSERT_EQ(a[k], b[k]);  // same input -> same output, bit for bit
        EXPECT_LE(pathLength(a), pathLength(*path) + 1e-9);
        EXPECT_EQ(a.front(), s);
        EXPECT_EQ(a.back(), g);
        const Waypoints gr = greedyShortcut(*path, w.segmentFn());
        EXPECT_TRUE(pathValid(gr, w.segmentFn()));
        ++tested;
    }
    EXPECT_GT(tested, 15);
}

TEST(TrajectoryPlanner, PlansAroundWallWithMovingStart)
{
    BoxWorld w = wallWorld();
    TrajectoryPlannerParams params;
    params.search.time_budget = kNoWallBudget;
    TrajectoryPlanner planner(w.pointFn(), w.segmentFn(), w.si(), params);
    TrajectoryRequest req;
    req.start_p = {3, 2, 1.5}, req.start_v = {-1.5, 1.0, 0.3};
    req.goal_p = {17, 3, 1.5}, req.goal_yaw = 2.0;
    const TrajectoryResult r = planner.plan(req);
    ASSERT_EQ(r.status, PlanStatus::ok) << toString(r.status);
    const auto &s = r.trajectory.samples();
    EXPECT_LE((s.front().v - req.start_v).norm(), 1e-12);
    EXPECT_LE((s.back().p - req.goal_p).norm(), 1e-9);
    for (std::size_t k = 1; k < s.size(); ++k)
        ASSERT_TRUE(w.segmentFn()(s[k - 1].p, s[k].p)) << k;
    std::printf(
        "planner: %zu waypoints, L=%.2f, T=%.2f s (estimate %.2f), search %.2f ms, shortcut %.2f ms, "
        "timing %.2f ms, start mode %d, stops %d\n",
        r.waypoints.size(), r.path_length, r.trajectory.duration(), estimateTime(r.waypoints, req.start_v, req.limits),
        r.search_ms, r.shortcut_ms, r.parameterize_ms, (int)r.time_stats.start, r.time_stats.corner_stops);

    // A valid hint is used; a goal in the wall is refused; an enclosed start escapes.
    req.hint = Waypoints{{3, 2, 1.5}, {9, 9.2, 1.5}, {11, 9.2, 1.5}, {17, 3, 1.5}};
    EXPECT_TRUE(planner.plan(req).used_hint);
    req.hint.reset();
    req.goal_p = {10, 2, 1.5};
    EXPECT_EQ(planner.plan(req).status, PlanStatus::goal_invalid);
    req.goal_p = {17, 3, 1.5};
    req.start_p = {9.65, 4, 1.5}, req.start_v = Eigen::Vector3d::Zero();  // 0.05 m inside the inflation
    const TrajectoryResult esc = planner.plan(req);
    EXPECT_TRUE(esc.start_relaxed);
    EXPECT_EQ(esc.status, PlanStatus::ok) << toString(esc.status);
}

TEST(TrajectoryPlanner, PassesTheGoalAtSpeedAndStopsInKnownFreeSpace)
{
    BoxWorld w = wallWorld();
    TrajectoryPlannerParams params;
    params.search.time_budget = kNoWallBudget;
    TrajectoryPlanner planner(w.pointFn(), w.segmentFn(), w.si(), params);
    TrajectoryRequest req;
    req.start_p = {3, 2, 1.5}, req.start_v = {1.5, 0, 0};
    req.goal_p = {7, 2, 1.5}, req.goal_yaw = 0.0;
    req.pass_through = true;
    req.next = Eigen::Vector3d(7, 6, 1.5);  // the next target: the tail turns towards it
    req.next_yaw = 1.0;
    auto speedAtGoal = [&](const TrajectoryResult &r)
    {
        double best = 1e9, v = 0;
        for (const TrajectorySample &s : r.trajectory.samples())
            if ((s.p - req.goal_p).norm() < best)
                best = (s.p - req.goal_p).norm(), v = s.v.norm();
        return v;
    };
    auto expectSafe = [&](const TrajectoryResult &r)
    {
        ASSERT_EQ(r.status, PlanStatus::ok) << toString(r.status);
        const auto &s = r.trajectory.samples();
        for (std::size_t k = 1; k < s.size(); ++k)
            ASSERT_TRUE(w.segmentFn()(s[k - 1].p, s[k].p)) << k;
        EXPECT_LE(s.back().v.norm(), 1e-12);                        // at rest ...
        EXPECT_TRUE(w.point(s.back().p));                           // ... in free space
        EXPECT_LE((r.waypoints.back() - req.goal_p).norm(), 1e-9);  // waypoints end at the goal
    };
    TrajectoryResult r = planner.plan(req);
    expectSafe(r);
    ASSERT_EQ(r.tail.size(), 1u);
    EXPECT_FALSE(r.yaw_late);
    EXPECT_NEAR((r.tail.front() - req.goal_p).normalized().dot(Eigen::Vector3d(0, 1, 0)), 1.0, 1e-9);
    EXPECT_GT(speedAtGoal(r), 0.5);
    EXPECT_LT(r.trajectory.goalTime(), r.trajectory.duration());

    // A goal 0.8 m ahead whose yaw is a half turn away: the tail is free, but the turn needs about
    // 2 s and the flight well under 1 s, so the trajectory stops at the goal and says why.
    {
        TrajectoryRequest near = req;
        near.goal_p = {3.8, 2, 1.5};
        near.goal_yaw = 3.0;
        const TrajectoryResult late = planner.plan(near);
        ASSERT_EQ(late.status, PlanStatus::ok);
        EXPECT_TRUE(late.tail.empty());
        EXPECT_TRUE(late.yaw_late);
        EXPECT_DOUBLE_EQ(late.trajectory.goalTime(), late.trajectory.duration());
    }

    // The next target behind the wall: the tail runs straight on, and only as far as is free.
    req.goal_p = {8.6, 2, 1.5};
    req.next = Eigen::Vector3d(12, 2, 1.5);
    r = planner.plan(req);
    expectSafe(r);
    ASSERT_EQ(r.tail.size(), 1u);
    EXPECT_LE(r.tail.front().x(), 9.8 - w.radius);
    EXPECT_GT(speedAtGoal(r), 0.5);

    // No room past the goal: the trajectory stops at it (goal time = end).
    req.goal_p = {9.5, 2, 1.5};
    req.next.reset();
    r = planner.plan(req);
    expectSafe(r);
    EXPECT_TRUE(r.tail.empty());
    EXPECT_LE((r.trajectory.samples().back().p - req.goal_p).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(r.trajectory.goalTime(), r.trajectory.duration());

    // Random goals and next targets in the room: every trajectory valid, within the limits'
    // speed and at rest in free space, passing its goal within the tolerance.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> X(0.5, 19.5), Y(0.5, 9.5), Z(0.5, 2.5), V(-1.5, 1.5);
    int passed = 0;
    for (int trial = 0; trial < 40; ++trial)
    {
        req.start_p = {X(rng), Y(rng), Z(rng)}, req.start_v = {V(rng), V(rng), 0.2 * V(rng)};
        req.goal_p = {X(rng), Y(rng), Z(rng)};
        req.next = Eigen::Vector3d(X(rng), Y(rng), Z(rng));
        req.goal_yaw = V(rng);
        if (!w.point(req.start_p) || !w.point(req.goal_p) ||
            !w.segmentFn()(req.start_p, req.start_p + req.start_v * 0.7))
            continue;
        SCOPED_TRACE(trial);
        r = planner.plan(req);
        expectSafe(r);
        for (const TrajectorySample &s : r.trajectory.samples())
            ASSERT_LE(s.v.cwiseAbs().maxCoeff(), req.limits.v_max * 1.001);
        if (r.tail.empty())
            continue;
        ++passed;
        const TrajectorySample g = r.trajectory.sample(r.trajectory.goalTime());
        EXPECT_LE((g.p - req.goal_p).norm(), planner.params().pass_tolerance + 0.03);
        EXPECT_NEAR(wrapYaw(g.yaw - req.goal_yaw), 0.0, 1e-9);
    }
    EXPECT_GT(passed, 10);
}
