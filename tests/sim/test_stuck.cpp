/* Stuck and livelock detection: every way a run can stall ends it with its own terminated_by,
   within a bound in simulated time and planning iterations, without touching the truth. */
#include "ompl_scope/sim/ExplorationSetup.h"

#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>

namespace fs = std::filesystem;
using namespace ompl_scope;

namespace
{
    // Room A (x in [-2, 2]) holds the start; room B (x in [2.2, 6]) lies behind a wall whose only
    // opening is a floor-to-ceiling slit of the given width around y = 0. Faces sit off the 0.1 m
    // cell boundaries, so the voxelised slit is exactly the cells the mesh leaves open.
    constexpr double kWallX0 = 2.02, kWallX1 = 2.18;

    void writeBinaryStl(const TriangleMesh &m, const fs::path &path)
    {
        std::ofstream out(path, std::ios::binary);
        const char header[80] = "ompl_scope test_stuck";
        out.write(header, 80);
        const std::uint32_t n = (std::uint32_t)m.triangles.size();
        out.write(reinterpret_cast<const char *>(&n), 4);
        for (const Eigen::Vector3i &t : m.triangles)
        {
            float v[12] = {0, 0, 0};
            for (int k = 0; k < 3; ++k)
                for (int i = 0; i < 3; ++i)
                    v[3 + 3 * k + i] = (float)m.vertices[t[k]][i];
            out.write(reinterpret_cast<const char *>(v), sizeof v);
            const std::uint16_t attr = 0;
            out.write(reinterpret_cast<const char *>(&attr), 2);
        }
    }

    Problem twoRooms(double slit)
    {
        TriangleMesh m;
        m.addBox({-2.22, -2.22, -0.22}, {6.22, 2.22, -0.02});  // floor
        m.addBox({-2.22, -2.22, 2.52}, {6.22, 2.22, 2.72});    // ceiling
        m.addBox({-2.22, -2.22, -0.02}, {-2.02, 2.22, 2.52});
        m.addBox({6.02, -2.22, -0.02}, {6.22, 2.22, 2.52});
        m.addBox({-2.02, -2.22, -0.02}, {6.02, -2.02, 2.52});
        m.addBox({-2.02, 2.02, -0.02}, {6.02, 2.22, 2.52});
        m.addBox({kWallX0, -2.02, -0.02}, {kWallX1, -0.5 * slit, 2.52});  // the dividing wall
        m.addBox({kWallX0, 0.5 * slit, -0.02}, {kWallX1, 2.02, 2.52});
        const fs::path dir = fs::temp_directory_path() / "ompl_scope_test_stuck";
        fs::create_directories(dir);
        const fs::path stl = dir / ("two_rooms_" + std::to_string((int)std::lround(slit * 100)) + ".stl");
        writeBinaryStl(m, stl);
        Problem p;
        p.name = "two_rooms";
        p.scene.file = stl.string();
        p.map_bounds = {{-2.5, -2.5, -0.5}, {6.5, 2.5, 3.0}};
        p.task_box = {{-2.0, -2.0, 0.0}, {6.0, 2.0, 2.5}};
        p.start = {0.0, 0.0, 1.0};
        p.start_yaw = 0.0;  // facing the slit
        p.time_limit = 150.0;
        return p;
    }

    /** Returns the given goals in turn whatever the map or the vehicle do: a planner that insists.
        With honourBlacklist it passes over the goals the blacklist holds, as every planner does. */
    class ScriptedPlanner : public ExplorationPlanner
    {
    public:
        ScriptedPlanner(const ompl::base::SpaceInformationPtr &si, std::vector<Eigen::Vector3d> goals,
                        bool keepAfterFirst, bool honourBlacklist = false)
          : ExplorationPlanner(si, "scripted")
          , goals_(std::move(goals))
          , keep_(keepAfterFirst)
          , honour_(honourBlacklist)
        {
        }
        PlanResult plan(const PlanningContext &ctx) override
        {
            if (keep_ && calls_ > 0)
                return PlanResult::keep();
            for (std::size_t tries = 0; tries + 1 < goals_.size(); ++tries)
            {
                if (!honour_ || !ctx.blacklist.contains(goals_[(std::size_t)calls_ % goals_.size()]))
                    break;
                ++calls_;
            }
            return PlanResult::makeGoal(goals_[(std::size_t)calls_++ % goals_.size()], 0.0);
        }
        void resetExploration() override { calls_ = 0; }

    private:
        std::vector<Eigen::Vector3d> goals_;
        bool keep_, honour_;
        int calls_{0};
    };

    struct Outcome
    {
        ExplorationResult result;
        std::unique_ptr<ExplorationSetup> setup;
    };

    using PlannerFactory = std::function<ompl::base::PlannerPtr(ExplorationSetup &)>;

    Outcome explore(const Problem &p, const PlannerFactory &make, SimOptions o = SimOptions())
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        o.deterministic = true;
        o.seed = 1;
        Outcome out;
        out.setup = std::make_unique<ExplorationSetup>(p, o);
        out.setup->setPlanner(make(*out.setup));
        out.setup->setup();
        out.setup->solve(600.0);  // wall-clock guard only; the simulated bounds end every run here
        out.result = out.setup->explorationPlanner()->lastResult();
        return out;
    }

    PlannerFactory scripted(std::vector<Eigen::Vector3d> goals, bool keepAfterFirst = false,
                            bool honourBlacklist = false)
    {
        return [goals, keepAfterFirst, honourBlacklist](ExplorationSetup &s)
        { return std::make_shared<ScriptedPlanner>(s.getSpaceInformation(), goals, keepAfterFirst, honourBlacklist); };
    }

    double closestApproach(const ExplorationResult &r, const Eigen::Vector3d &p)
    {
        double d = 1e9;
        for (const auto &s : r.trajectory)
            d = std::min(d, (s.p - p).norm());
        return d;
    }

    PlannerFactory byName(const std::string &name)
    {
        return [name](ExplorationSetup &s) { return s.setPlannerByName(name); };
    }

    double maxX(const ExplorationResult &r)
    {
        double x = -1e9;
        for (const auto &s : r.trajectory)
            x = std::max(x, s.p.x());
        return x;
    }

    /** Room B as the map knows it: fraction of its task-box cells known, and its frontier cells
        (free with an unknown face neighbour). */
    struct RoomB
    {
        double known{0};
        std::size_t frontier{0};
    };
    RoomB roomB(const ExplorationMap &map)
    {
        const GridGeometry &g = map.geometry();
        std::size_t known = 0, all = 0;
        RoomB b;
        const Cell lo = g.cellOf({kWallX1 + 0.05, -1.95, 0.05}), hi = g.cellOf({5.95, 1.95, 2.45});
        for (int z = lo.z(); z <= hi.z(); ++z)
            for (int y = lo.y(); y <= hi.y(); ++y)
                for (int x = lo.x(); x <= hi.x(); ++x, ++all)
                {
                    const Cell c(x, y, z);
                    known += map.state(c) != Voxel::Unknown;
                    if (map.state(c) != Voxel::Free)
                        continue;
                    for (int k = 0; k < 6; ++k)
                    {
                        Cell n = c;
                        n[k / 2] += k % 2 ? 1 : -1;
                        if (g.inside(n) && map.state(n) == Voxel::Unknown)
                        {
                            ++b.frontier;
                            break;
                        }
                    }
                }
        b.known = (double)known / (double)all;
        return b;
    }
}  // namespace

// (a) The camera sees room B through a 0.24 m slit (0.2 m of free cells), the vehicle is 0.4 m
// wide: the frontier behind the wall is real but unreachable. Each planner explores room A, gives
// up on room B (its own searches fail, or the simulator blacklists the goals the trajectory stage
// cannot reach, or the viewpoints it reaches cannot clear it), and the run ends as complete - not
// on the time limit, and never through the wall.
class StuckSlit : public ::testing::TestWithParam<const char *>
{
};

TEST_P(StuckSlit, FrontierBehindSlitNarrowerThanVehicleEndsTheRun)
{
    const Problem p = twoRooms(0.24);
    const Outcome o = explore(p, byName(GetParam()));
    const ExplorationResult &r = o.result;
    EXPECT_EQ(r.terminated_by, "no_reachable_frontier");
    EXPECT_TRUE(r.completed);
    EXPECT_EQ(r.collisions, 0u);
    EXPECT_LT(r.exploration_time_s, 100.0);  // room A alone: well inside the 150 s limit
    EXPECT_LT(r.iterations, 1500u);
    EXPECT_LT(maxX(r), kWallX0 - p.vehicle.radius + 0.05);
    // Room B was seen through the slit, and its frontier is still there at the end (hundreds of
    // cells, far above a cluster's 50): the run ended with it known to be out of reach.
    const RoomB b = roomB(o.setup->simulator().map());
    EXPECT_GT(b.known, 0.05);
    EXPECT_LT(b.known, 0.8);
    EXPECT_GT(b.frontier, 500u);
    // Room A is explored: at least its 32 m^3 less the walls' cells and corners.
    EXPECT_GT(r.coverage_m3, 30.0);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, StuckSlit,
                         ::testing::Values("nearest_frontier", "fuel", "faep", "racer", "falcon", "scope"));

// Control for (a): with a 0.8 m door the same planner does go through and explores room B, so
// the test above measures the slit, not a sealed scene.
TEST(Stuck, DoorWiderThanVehicleIsExplored)
{
    const Problem p = twoRooms(0.8);
    const Outcome o = explore(p, byName("nearest_frontier"));
    EXPECT_EQ(o.result.terminated_by, "no_reachable_frontier");
    EXPECT_EQ(o.result.collisions, 0u);
    EXPECT_GT(maxX(o.result), kWallX1 + 1.0);
    const RoomB b = roomB(o.setup->simulator().map());
    EXPECT_GT(b.known, 0.9);
    EXPECT_LT(b.frontier, 100u);
}

// (b) A planner that only ever targets room B (unknown, behind the wall), the inside of the wall,
// and the unseen corner of room B: the trajectory stage fails every time, each goal is
// blacklisted, and after max_consecutive_failures in a row the run ends as stuck.
TEST(Stuck, UnreachableGoalsEndTheRunAsStuck)
{
    const Problem p = twoRooms(0.24);
    const Outcome o = explore(p, scripted({{4.0, 1.0, 1.0}, {2.1, 1.0, 1.0}, {5.5, -1.5, 2.0}}));
    const ExplorationResult &r = o.result;
    const int n = SimOptions().max_consecutive_failures;
    EXPECT_EQ(r.terminated_by, "stuck");
    EXPECT_FALSE(r.completed);
    EXPECT_EQ(r.failed_goals, (std::size_t)n);
    EXPECT_EQ(r.iterations, (std::size_t)n);   // one plan() per failure, nothing else
    EXPECT_LT(r.exploration_time_s, n * 0.2);  // a failure costs about one frame
    EXPECT_EQ(r.collisions, 0u);
    EXPECT_LT(r.path_length_m, 1e-6);  // it never moved
}

// (c) A planner that returns the same reachable goal again and again: the vehicle gets there,
// re-targeting the reached goal counts as loitering, the guard blacklists the spot, the planner
// ignores that, and after max_loiters firings without progress the run ends as a livelock -
// long before the 60 s no-progress timeout would. (The vehicle passes the goal at speed and comes
// back to it from its stopping point each time, so each round takes a few seconds.)
TEST(Stuck, SameGoalAgainAndAgainEndsAsLivelock)
{
    const Problem p = twoRooms(0.24);
    const Outcome o = explore(p, scripted({{1.0, 0.5, 1.0}}));
    const ExplorationResult &r = o.result;
    const SimOptions d;
    EXPECT_EQ(r.terminated_by, "livelock");
    EXPECT_FALSE(r.completed);
    EXPECT_EQ(r.loiters, (std::size_t)d.max_loiters);
    EXPECT_EQ(r.failed_goals, 0u);  // the goal is reachable: this is not the stuck case
    EXPECT_LT(r.exploration_time_s, 0.6 * d.no_progress_timeout_s);
    EXPECT_LT(r.iterations, (std::size_t)(d.max_loiters * d.loiter_goals + 60));
    EXPECT_EQ(r.collisions, 0u);
    ASSERT_FALSE(r.trajectory.empty());
    EXPECT_LT((r.trajectory.back().p - Eigen::Vector3d(1.0, 0.5, 1.0)).norm(), 0.3);
}

// (c') Two reachable goals 1 m apart in turn: the classic loiter, same ending.
TEST(Stuck, AlternatingGoalsEndAsLivelock)
{
    const Problem p = twoRooms(0.24);
    const Outcome o = explore(p, scripted({{1.0, 0.5, 1.0}, {1.0, -0.5, 1.0}}));
    EXPECT_EQ(o.result.terminated_by, "livelock");
    EXPECT_EQ(o.result.loiters, (std::size_t)SimOptions().max_loiters);
    EXPECT_EQ(o.result.failed_goals, 0u);
    EXPECT_LT(o.result.exploration_time_s, 60.0);
    EXPECT_EQ(o.result.collisions, 0u);
}

// (c*) Goals re-picked about one spot at every planning call (every 0.05 s) while the vehicle is
// still 4 m away: a flight towards the spot, not a loop, so the one-spot guard waits until the
// vehicle is within twice loiter_radius of it. Then the script's insistence is a loop, and the
// run ends as a livelock with the vehicle there, not on the way.
TEST(Stuck, GoalsShiftingAboutAFarSpotAreAFlightNotALoiter)
{
    Problem p = twoRooms(0.24);
    p.start = {-1.5, 1.5, 1.0};
    const Eigen::Vector3d s(1.3, -1.3, 1.0);
    const std::vector<Eigen::Vector3d> goals{s + Eigen::Vector3d(0.4, 0, 0), s + Eigen::Vector3d(0, 0.4, 0),
                                             s + Eigen::Vector3d(-0.4, -0.4, 0)};
    const PlannerFactory make = [goals](ExplorationSetup &e)
    {
        auto planner = std::make_shared<ScriptedPlanner>(e.getSpaceInformation(), goals, false);
        planner->setReplanPeriod(0.05);
        return planner;
    };
    const Outcome o = explore(p, make);
    const ExplorationResult &r = o.result;
    const SimOptions d;
    EXPECT_EQ(r.terminated_by, "livelock");
    EXPECT_GE(r.loiters, (std::size_t)d.max_loiters);
    ASSERT_FALSE(r.trajectory.empty());
    EXPECT_LT((r.trajectory.back().p - s).norm(), 1.0);  // it got there (without the wait: 2.9 m off)
    EXPECT_GT(r.goals.size(), (std::size_t)(d.max_loiters * d.loiter_goals));
    EXPECT_EQ(r.collisions, 0u);
}

// (c'') Two goals 3.2 m apart in turn, both in view from the start, switched at every planning
// call: the vehicle is turned back at each switch and no frontier is cleared. The alternation guard
// holds back the spot the vehicle is leaving; a planner that honours the blacklist then keeps the
// other goal (several goals in a row at one spot) and the vehicle gets there. With a hold of 0 the
// goals keep alternating to the end. Either way the script comes back for ever and the guard's
// streak ends the run as a livelock, well before the no-progress timeout.
TEST(Stuck, GoalsFlippingBetweenTwoSpotsHoldOneBack)
{
    const Problem p = twoRooms(0.24);
    const Eigen::Vector3d a(1.6, -1.6, 1.0), b(1.6, 1.6, 1.0);
    // The longest run of consecutive goals at one spot, and that spot.
    auto longestStay = [](const ExplorationResult &r)
    {
        std::size_t best = 0, run = 0;
        Eigen::Vector3d spot = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < r.goals.size(); ++i)
        {
            run = i > 0 && (r.goals[i].p - r.goals[i - 1].p).norm() < 0.3 ? run + 1 : 1;
            if (run > best)
                best = run, spot = r.goals[i].p;
        }
        return std::make_pair(best, spot);
    };

    const Outcome o = explore(p, scripted({a, b}, false, /*honourBlacklist=*/true));
    const ExplorationResult &r = o.result;
    EXPECT_GE(r.alternations, 1u);
    const auto [stay, spot] = longestStay(r);
    EXPECT_GE(stay, 3u);
    EXPECT_LT(closestApproach(r, spot), 0.3);
    EXPECT_EQ(r.terminated_by, "livelock");
    EXPECT_LT(r.exploration_time_s, SimOptions().no_progress_timeout_s);
    EXPECT_EQ(r.collisions, 0u);

    SimOptions noHold;
    noHold.alternation_hold_s = 0.0;
    const Outcome f = explore(p, scripted({a, b}, false, true), noHold);
    EXPECT_GE(f.result.alternations, 1u);
    EXPECT_EQ(longestStay(f.result).first, 1u);  // strictly alternating to the end
    EXPECT_EQ(f.result.terminated_by, "livelock");
}

// A planner that answers Keep for ever once it has arrived: coverage stops growing and the run
// ends on the no-progress timeout (shortened here to 20 s), one frame after it expires.
TEST(Stuck, NoCoverageProgressEndsTheRun)
{
    const Problem p = twoRooms(0.24);
    SimOptions opt;
    opt.no_progress_timeout_s = 20.0;
    const Outcome o = explore(p, scripted({{1.0, 0.5, 1.0}}, /*keepAfterFirst=*/true), opt);
    const ExplorationResult &r = o.result;
    EXPECT_EQ(r.terminated_by, "no_progress");
    EXPECT_FALSE(r.completed);
    // The last frame that added coverage, then exactly the timeout.
    double lastGain = 0.0, best = 0.0;
    for (const auto &c : r.coverage)
        if (c.second > best + 0.1)
        {
            best = c.second;
            lastGain = c.first;
        }
    const double timeout = opt.no_progress_timeout_s;
    EXPECT_GT(r.exploration_time_s, lastGain + timeout - 1e-6);
    EXPECT_LT(r.exploration_time_s, lastGain + timeout + 0.2);
    EXPECT_EQ(r.collisions, 0u);
}

// Searches that stop on the wall clock make a deterministic run depend on the machine's load
// (an A* of the trajectory stage can run out of its 2 s under five processes on two cores, and a
// run of a study then differs from the same seed run alone). In deterministic mode the
// simulator turns the wall guard of every search on its map off; otherwise it stays.
TEST(Stuck, DeterministicModeSearchesStopOnExpansionsOnly)
{
    const Problem p = twoRooms(0.8);
    for (bool deterministic : {true, false})
    {
        SimOptions o;
        o.deterministic = deterministic;
        ExplorationSetup setup(p, o);
        const auto &checker = setup.simulator().checker();
        ASSERT_TRUE(checker);
        if (deterministic)
            EXPECT_GT(checker->searchWallBudget(2.0), 1e9);
        else
            EXPECT_DOUBLE_EQ(checker->searchWallBudget(2.0), 2.0);
    }
}
