/* End-to-end: ompl_scope_explore on real scenes, its outputs, determinism and bad input. */
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
    const std::string kExe = OMPL_SCOPE_BINARY_DIR "/bin/ompl_scope_explore";
    const std::string kSrc = OMPL_SCOPE_SOURCE_DIR;
    const std::string kMaps = OMPL_SCOPE_SOURCE_DIR "/../shared/maps";

    struct ToolRun
    {
        int status;
        std::string err;
    };

    ToolRun explore(const std::string &args)
    {
        // One file per process and call: ctest runs this binary's tests side by side, and an
        // unseeded rand() gives every process the same name.
        static int calls = 0;
        const std::string errFile =
            fs::temp_directory_path() / ("explore_err_" + std::to_string(getpid()) + "_" + std::to_string(calls++));
        const int rc = std::system((kExe + " " + args + " > /dev/null 2> " + errFile).c_str());
        std::ifstream in(errFile);
        std::stringstream ss;
        ss << in.rdbuf();
        fs::remove(errFile);
        return {WEXITSTATUS(rc), ss.str()};
    }

    std::string slurp(const fs::path &p)
    {
        std::ifstream in(p, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }

    double jsonNumber(const std::string &json, const std::string &key)
    {
        std::smatch m;
        if (!std::regex_search(json, m, std::regex("\"" + key + "\": ([-0-9.eE+]+)")))
            return NAN;
        return std::stod(m[1]);
    }

    std::string jsonString(const std::string &json, const std::string &key)
    {
        std::smatch m;
        if (!std::regex_search(json, m, std::regex("\"" + key + "\": \"([^\"]*)\"")))
            return "";
        return m[1];
    }

    fs::path freshDir(const std::string &name)
    {
        const fs::path d = fs::temp_directory_path() / ("ompl_scope_e2e_" + name);
        fs::remove_all(d);
        return d;
    }

    // A run of one planner on a procedural problem that must complete with 99.5 % of the observable
    // volume and no collision.
    void expectCompletes(const std::string &problem, const std::string &planner, int seed, double minCoverage)
    {
        const fs::path out = freshDir(planner + "_" + problem + "_" + std::to_string(seed));
        const ToolRun r = explore("--problem " + kSrc + "/problems/" + problem + ".yaml --planner " + planner +
                                  " --deterministic --threads 1 --no-replay --seed " + std::to_string(seed) +
                                  " --out " + out.string());
        ASSERT_EQ(r.status, 0) << r.err;
        const std::string s = slurp(out / "summary.json");
        EXPECT_EQ(jsonNumber(s, "collisions"), 0) << s;
        EXPECT_EQ(jsonString(s, "terminated_by"), "no_reachable_frontier");
        EXPECT_GE(jsonNumber(s, "coverage_m3"), minCoverage);
    }
}  // namespace

// A whole exploration of a procedural maze: completes, covers it, never touches the truth,
// writes every output, and the map opens with OctoMap's reader.
TEST(Explore, NearestFrontierExploresProceduralMaze)
{
    const fs::path out = freshDir("maze");
    const ToolRun r = explore("--problem " + kSrc +
                              "/tests/data/maze_small.yaml --planner nearest_frontier "
                              "--deterministic --out " +
                              out.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string s = slurp(out / "summary.json");
    EXPECT_EQ(jsonString(s, "terminated_by"), "no_reachable_frontier");
    EXPECT_NE(s.find("\"completed\": true"), std::string::npos);
    EXPECT_EQ(jsonNumber(s, "collisions"), 0);
    // The maze's task box is 376 m^3; walls and unreachable corners leave a few percent unknown.
    EXPECT_GT(jsonNumber(s, "coverage_m3"), 0.9 * jsonNumber(s, "task_box_volume_m3"));
    EXPECT_LT(jsonNumber(s, "exploration_time_s"), 200.0);
    EXPECT_GT(jsonNumber(s, "mean_speed_mps"), 1.0);
    for (const char *f : {"trajectory.csv", "coverage.csv", "goals.csv", "map.bt", "map_topdown.pgm"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    // One row per goal answer, in time order, no later than the end; the unbuilt ones are the
    // failed goals.
    std::istringstream goals(slurp(out / "goals.csv"));
    std::string row;
    ASSERT_TRUE(std::getline(goals, row));
    EXPECT_EQ(row, "t,x,y,z,yaw,built,path_m,hint,passes,stop");
    int rows = 0, unbuilt = 0, passes = 0;
    double lastT = -1.0;
    while (std::getline(goals, row))
    {
        double t = 0, x, y, z, yaw, pathM = -1.0;
        int built = 0, hint = -1, pass = -1;
        char stop[16] = "";
        ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf,%lf,%lf,%d,%lf,%d,%d,%15s", &t, &x, &y, &z, &yaw, &built,
                              &pathM, &hint, &pass, stop),
                  10)
            << row;
        // Only a built trajectory can pass its goal; one that does not says why it stops.
        EXPECT_TRUE(pass == 0 || (pass == 1 && built)) << row;
        const std::string why = stop;
        EXPECT_EQ(why == "-", !built || pass == 1) << row;
        EXPECT_TRUE(why == "-" || why == "yaw_late" || why == "no_tail") << row;
        passes += pass;
        // A built path is at least as long as the straight line to the goal; an unbuilt one has none.
        if (built)
            EXPECT_GT(pathM, 0.0) << row;
        else
            EXPECT_EQ(pathM, 0.0) << row;
        EXPECT_TRUE(hint >= -1 && hint <= 1) << row;
        EXPECT_GE(t, lastT);
        EXPECT_LE(t, jsonNumber(s, "exploration_time_s") + 1.0);
        lastT = t;
        unbuilt += built == 0;
        ++rows;
    }
    EXPECT_GT(rows, 4);
    EXPECT_EQ(unbuilt, jsonNumber(s, "failed_goals"));
    // The shared stage passes goals at speed (pass-through on): some trajectories go on beyond their
    // goal, the others (a goal yaw too far to turn in time, no free tail) stop at it.
    EXPECT_GT(passes, 0);
    EXPECT_LT(passes, rows - unbuilt + 1);
    octomap::OcTree tree(0.1);
    ASSERT_TRUE(tree.readBinary((out / "map.bt").string()));
    EXPECT_GT(tree.getNumLeafNodes(), 1000u);
    const std::string traj = slurp(out / "trajectory.csv");
    EXPECT_EQ(traj.rfind("t,x,y,z,yaw,vx,vy,vz\n", 0), 0u);
}

// Same seed, deterministic mode: byte-identical trajectories.
TEST(Explore, DeterministicModeRepeatsExactly)
{
    const fs::path a = freshDir("det_a"), b = freshDir("det_b");
    const std::string common = "--problem " + kSrc +
                               "/tests/data/maze_small.yaml --planner nearest_frontier "
                               "--deterministic --seed 7 --time-limit 25 --out ";
    ASSERT_EQ(explore(common + a.string()).status, 0);
    ASSERT_EQ(explore(common + b.string()).status, 0);
    const std::string ta = slurp(a / "trajectory.csv"), tb = slurp(b / "trajectory.csv");
    EXPECT_GT(ta.size(), 1000u);
    EXPECT_EQ(ta, tb);
    EXPECT_EQ(jsonString(slurp(a / "summary.json"), "terminated_by"), "time_limit");
}

// The thread count changes no result: with two threads the camera, the map and the frontier
// stage split their loops, and FUEL, RACER and FALCON their cost matrices' path searches.
TEST(Explore, EveryPlannerFliesTheSameWithOneAndTwoThreads)
{
    for (const std::string planner : {"scope", "fuel", "racer", "falcon"})
    {
        const fs::path a = freshDir(planner + "_threads_1"), b = freshDir(planner + "_threads_2");
        const std::string common = "--problem " + kSrc + "/tests/data/maze_small.yaml --planner " + planner +
                                   " --deterministic --seed 3 --time-limit 30 --no-replay ";
        ASSERT_EQ(explore(common + "--threads 1 --out " + a.string()).status, 0) << planner;
        ASSERT_EQ(explore(common + "--threads 2 --out " + b.string()).status, 0) << planner;
        const std::string ta = slurp(a / "trajectory.csv"), tb = slurp(b / "trajectory.csv");
        EXPECT_GT(ta.size(), 1000u) << planner;
        EXPECT_EQ(ta, tb) << planner;
        EXPECT_EQ(slurp(a / "goals.csv"), slurp(b / "goals.csv")) << planner;
    }
}

// Bad input: one line naming the file and field, exit status 2, no output folder.
TEST(Explore, BadInputIsRejectedCleanly)
{
    const fs::path tmp = freshDir("bad");
    fs::create_directories(tmp);
    auto write = [&](const std::string &name, const std::string &text)
    {
        std::ofstream(tmp / name) << text;
        return (tmp / name).string();
    };
    const std::string good = slurp(kSrc + "/tests/data/maze_small.yaml");
    struct Case
    {
        std::string args, mustMention;
    };
    const std::string unknownKey = write("unknown_key.yaml", good + "colour: red\n");
    const std::string inverted =
        write("inverted.yaml",
              std::regex_replace(good, std::regex("task_box:.*\n"), "task_box: {min: [1, 1, 2], max: [0, 0, 0]}\n"));
    const std::string truncated = write("truncated.stl", std::string(84, 's'));
    const std::string stlProblem = write(
        "stl.yaml", std::regex_replace(good, std::regex("scene:\n(  .*\n)+"), "scene:\n  file: " + truncated + "\n"));
    const std::vector<Case> cases = {
        {"--problem /nonexistent.yaml --planner nearest_frontier", "nonexistent.yaml"},
        {"--problem " + unknownKey + " --planner nearest_frontier", "colour"},
        {"--problem " + inverted + " --planner nearest_frontier", "task_box"},
        {"--problem " + stlProblem + " --planner nearest_frontier", "truncated.stl"},
        {"--problem " + kSrc + "/tests/data/maze_small.yaml --planner no_such_planner", "no_such_planner"},
        {"--problem " + kSrc + "/tests/data/maze_small.yaml --planner nearest_frontier --param bogus=1", "bogus"},
        {"--problem " + kSrc + "/tests/data/maze_small.yaml --planner nearest_frontier --param w_dir=abc", "w_dir"},
        {"--problem " + kSrc + "/tests/data/maze_small.yaml --planner nearest_frontier --seed -3", "--seed"},
        {"--planner nearest_frontier", "--problem"},
    };
    int k = 0;
    for (const auto &c : cases)
    {
        const fs::path out = tmp / ("out" + std::to_string(k++));
        const ToolRun r = explore(c.args + " --out " + out.string());
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.mustMention), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(out)) << c.args;
    }
}

// The shared complex_office with the yaml's start (0, 0, 1) starts in collision (maps README).
TEST(Explore, StartInCollisionIsRefused)
{
    const fs::path tmp = freshDir("collide");
    fs::create_directories(tmp);
    std::string p = slurp(kSrc + "/problems/epee/complex_office.yaml");
    ASSERT_FALSE(p.empty());
    p = std::regex_replace(p, std::regex("start:.*\n"), "start: {position: [0.0, 0.0, 1.0], yaw: 0.0}\n");
    std::ofstream(tmp / "office_collide.yaml") << p;
    const ToolRun r = explore("--problem " + (tmp / "office_collide.yaml").string() + " --maps " + kMaps +
                              " --planner nearest_frontier --out " + (tmp / "out").string());
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("start.position"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp / "out"));
}

// Regression: FAEP on complex_office, seed 4, once kept a trajectory after the map turned a wall
// cell next to it occupied (first seen edge-on) and grazed the wall at 2 m/s. The simulator
// re-checks the rest of the flight after every frame and re-plans or brakes.
TEST(Explore, PathBlockedByALateSeenWallIsReplannedNotFlown)
{
    const fs::path out = freshDir("faep_office_4");
    const ToolRun r = explore("--problem " + kSrc + "/problems/epee/complex_office.yaml --maps " + kMaps +
                              " --planner faep --deterministic --seed 4 --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string s = slurp(out / "summary.json");
    EXPECT_EQ(jsonNumber(s, "collisions"), 0) << s;
    EXPECT_EQ(jsonString(s, "terminated_by"), "no_reachable_frontier");
    EXPECT_GE(jsonNumber(s, "coverage_m3"), 1635.0);  // the observable volume is 1640.9 m^3
}

// FALCON on the octa maze, seed 5, flies a curve along a wall when a frame shows the rest of its
// flight blocked and its replan finds no way: the straight-line stop from that curve crosses cells
// the map does not show free, so the vehicle brakes along the path it was flying instead.
TEST(Explore, BlockedFlightOnACurveBrakesAlongItsPath)
{
    const fs::path out = freshDir("falcon_octa_5");
    const ToolRun r =
        explore("--problem " + kSrc + "/problems/epee/octa_maze.yaml --maps " + kMaps +
                " --planner falcon --deterministic --threads 1 --no-replay --seed 5 --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string s = slurp(out / "summary.json");
    EXPECT_GE(jsonNumber(s, "path_brakes"), 1) << "the run no longer exercises the stop along the path";
    EXPECT_EQ(jsonNumber(s, "collisions"), 0) << s;
    EXPECT_EQ(jsonString(s, "terminated_by"), "no_reachable_frontier");
    EXPECT_GE(jsonNumber(s, "coverage_m3"), 1952.3);  // 99.5 % of the observable 1962.1 m^3
}

// FUEL on problems/office.yaml, seed 7: at 116 s the only clusters left have their top viewpoints
// on an island of known free space beyond a neck narrower than the vehicle, while other viewpoints
// of the same clusters can be reached. FUEL goes on while any viewpoint can be reached (its tour
// and refinement take the reachable ones), so the run covers the office instead of ending at half.
TEST(Explore, FuelGoesOnWhileAnyViewpointCanBeReached)
{
    expectCompletes("office", "fuel", 7, 1117.5);  // 99.5 % of the observable 1123.1 m^3
}

// FAEP on problems/maze.yaml, seed 16, flies 43 m through explored space towards one cluster
// while its periodic replans re-pick neighbouring viewpoints of it: six goals about one spot with
// under 2 m^3 gained, all issued 12-40 m away. That is a flight, not a loiter, so the guard
// waits for the vehicle to be near the spot when the window's first goal came.
TEST(Explore, LongFlightTowardsOneClusterIsNotALoiter)
{
    expectCompletes("maze", "faep", 16, 1169.0);  // 99.5 % of the observable 1174.9 m^3
}
