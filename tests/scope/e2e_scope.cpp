/* End-to-end: SCOPE explores a procedural maze with ompl_scope_explore: completes, covers it,
   never touches the truth, in bounded time, and writes its skeleton graph. */
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace
{
    std::string slurp(const fs::path &p)
    {
        std::ifstream in(p);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    double number(const std::string &json, const std::string &key)
    {
        std::smatch m;
        if (!std::regex_search(json, m, std::regex("\"" + key + "\": ([-0-9.eE+]+)")))
            return NAN;
        return std::stod(m[1]);
    }
}  // namespace

TEST(ScopeExplore, ProceduralMaze)
{
    const fs::path out = fs::temp_directory_path() / "ompl_scope_e2e_scope_maze";
    fs::remove_all(out);
    const std::string cmd = std::string(OMPL_SCOPE_BINARY_DIR "/bin/ompl_scope_explore") + " --problem " +
                            OMPL_SCOPE_SOURCE_DIR "/tests/data/maze_small.yaml --planner scope --deterministic --out " +
                            out.string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string s = slurp(out / "summary.json");
    EXPECT_NE(s.find("\"completed\": true"), std::string::npos) << s;
    EXPECT_EQ(number(s, "collisions"), 0.0);
    EXPECT_NE(s.find("\"terminated_by\": \"no_reachable_frontier\""), std::string::npos) << s;
    // The maze's free volume is known at the end (measured 362 of the 376 m^3 box), in bounded
    // time (measured 52 s of simulated time with --deterministic; the bound leaves room for
    // planner changes but fails on a stall or an oscillation, which run to the 240 s limit).
    EXPECT_GT(number(s, "coverage_m3"), 0.9 * 11.2 * 11.2 * 3.0);
    EXPECT_LT(number(s, "exploration_time_s"), 90.0);
    // SCOPE's stages are all recorded, and the skeleton graph is written as undirected GraphML.
    for (const char *st : {"\"skeleton\"", "\"regions\"", "\"pp\""})
        EXPECT_NE(s.find(st), std::string::npos) << st;
    const std::string g = slurp(out / "skeleton.graphml");
    EXPECT_NE(g.find("edgedefault=\"undirected\""), std::string::npos);
    EXPECT_NE(g.find("<edge "), std::string::npos);
    EXPECT_NE(g.find("key=\"activated\""), std::string::npos);
}
