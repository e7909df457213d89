/* End-to-end: ompl_scope_soak runs every planner repeatedly in one process; resident memory (the
   median over a round's runs) must not grow from round 2 to the last round by more than 10 %, a
   megabyte or two here, beyond what the allocator keeps from one run to the next (a shared_ptr
   cycle between the space information and the simulator leaks ~26 MB per run on maze_small:
   +43 % after three rounds). */
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

TEST(Soak, FivePlannersThreeRoundsInOneProcessWithoutGrowth)
{
    const fs::path out = fs::temp_directory_path() / "ompl_scope_e2e_soak.csv";
    fs::remove(out);
    const std::string cmd = std::string(OMPL_SCOPE_BINARY_DIR "/bin/ompl_scope_soak") + " --problems " +
                            OMPL_SCOPE_SOURCE_DIR "/tests/data/maze_small.yaml" +
                            " --planners nearest_frontier,fuel,faep,falcon,scope --rounds 3 --time-limit 15"
                            " --max-growth 0.10 --out " +
                            out.string() + " > /dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc));
    EXPECT_EQ(WEXITSTATUS(rc), 0) << "memory grew by more than 10 % or a run collided; see " << out;
    std::ifstream in(out);
    ASSERT_TRUE(in.good()) << "no CSV written";
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("index,round,problem,planner", 0), 0u) << line;
    int rows = 0;
    while (std::getline(in, line))
    {
        ++rows;
        std::stringstream ss(line);
        std::string field;
        int col = 0;
        double resident = 0;
        std::string collisions;
        while (std::getline(ss, field, ','))
        {
            if (col == 9)
                collisions = field;
            if (col == 10)
                resident = std::stod(field);
            ++col;
        }
        EXPECT_EQ(col, 11) << line;
        EXPECT_EQ(collisions, "0") << line;
        EXPECT_GT(resident, 1.0) << line;
    }
    EXPECT_EQ(rows, 15);
}
