/* End-to-end: SCOPE explores the two-storey procedural building on both floors: the run completes
   without touching the truth, and on each floor at least 95 % of the free cells the vehicle can
   reach (computed from the truth) are known in the final map.bt. */
#include "ompl_scope/world/Observability.h"
#include "ompl_scope/world/Problem.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace ompl_scope;

TEST(ScopeExplore, TwoFloorBuildingOnBothFloors)
{
    const std::string problemFile = OMPL_SCOPE_SOURCE_DIR "/problems/two_floor.yaml";
    const fs::path out = fs::temp_directory_path() / "ompl_scope_e2e_scope_two_floor";
    fs::remove_all(out);
    const std::string cmd = std::string(OMPL_SCOPE_BINARY_DIR "/bin/ompl_scope_explore") + " --problem " + problemFile +
                            " --planner scope --deterministic --out " + out.string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(out / "summary.json");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string s = ss.str();
    EXPECT_NE(s.find("\"completed\": true"), std::string::npos) << s;
    EXPECT_NE(s.find("\"collisions\": 0,"), std::string::npos) << s;

    const Problem p = loadProblem(problemFile);
    const Scene scene = buildScene(p);
    const GridGeometry &g = scene.truth->geometry();
    const std::vector<std::uint8_t> reach = reachableCells(*scene.truth, p.start, p.vehicle.radius, &p.task_box);
    ASSERT_FALSE(reach.empty());
    octomap::OcTree map((out / "map.bt").string());
    // The upper floor's walking surface: the generator's storey height (2.8 m) plus its slab (0.3 m).
    const double upperFloor = 3.1;
    std::size_t total[2] = {0, 0}, known[2] = {0, 0};
    for (std::size_t i = 0; i < reach.size(); ++i)
    {
        if (!reach[i])
            continue;
        const Eigen::Vector3d c = g.center(g.cellOfIndex(i));
        const int floor = c.z() >= upperFloor ? 1 : 0;
        ++total[floor];
        if (map.search(c.x(), c.y(), c.z()) != nullptr)
            ++known[floor];
    }
    for (int f = 0; f < 2; ++f)
    {
        ASSERT_GT(total[f], 100000u) << "floor " << f << " has almost no reachable space";
        EXPECT_GE((double)known[f], 0.95 * (double)total[f])
            << "floor " << f << ": " << known[f] << " of " << total[f] << " reachable free cells known";
    }
}
