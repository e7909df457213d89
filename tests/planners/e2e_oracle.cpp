/* The known-map oracle completes on every procedural problem in problems/ (the large scale-study
   scenes aside), over five scene seeds of each generator (the file's own seed and four more at the
   same parameters): it ends as every planner does when nothing is left (no_reachable_frontier,
   not livelock, stuck or the time limit), without collisions, within the memory budget, having
   seen at least the reachable free volume, and abandoning few of its viewpoints. */
#include "ompl_scope/planners/oracle/OraclePlanner.h"
#include "ompl_scope/sim/ExplorationSetup.h"
#include "ompl_scope/world/Observability.h"

#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <filesystem>

using namespace ompl_scope;
namespace fs = std::filesystem;

namespace
{
    constexpr std::uint32_t kSceneSeeds = 5;

    /** Problem file stem and scene seed. */
    using Case = std::pair<std::string, std::uint32_t>;

    std::vector<Case> smallProceduralCases()
    {
        std::vector<std::string> stems;
        for (const auto &e : fs::directory_iterator(OMPL_SCOPE_SOURCE_DIR "/problems"))
        {
            const std::string stem = e.path().stem().string();
            if (e.path().extension() == ".yaml" && stem.find("_large") == std::string::npos &&
                stem.find("_medium") == std::string::npos)
                stems.push_back(stem);
        }
        std::sort(stems.begin(), stems.end());
        std::vector<Case> out;
        for (const auto &stem : stems)
            for (std::uint32_t seed = 1; seed <= kSceneSeeds; ++seed)
                out.emplace_back(stem, seed);
        return out;
    }
}  // namespace

class OracleCompletes : public ::testing::TestWithParam<Case>
{
};

TEST_P(OracleCompletes, EndsWithNothingLeftAndSeesTheReachableSpace)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    Problem p = loadProblem(OMPL_SCOPE_SOURCE_DIR "/problems/" + GetParam().first + ".yaml");
    ASSERT_FALSE(p.scene.generator.empty()) << p.path;
    // Seed 1 is each file's own scene; the others vary the layout at the same parameters.
    p.scene.seed = GetParam().second;
    SimOptions o;
    o.deterministic = true;
    o.seed = 1;
    ExplorationSetup setup(p, o);
    setup.setPlannerByName("oracle");
    setup.setup();
    setup.solve(3600.0);  // wall-clock guard only
    const ExplorationResult &r = setup.explorationPlanner()->lastResult();
    const auto *oracle = dynamic_cast<const OraclePlanner *>(setup.explorationPlanner());
    ASSERT_NE(oracle, nullptr);
    EXPECT_EQ(r.terminated_by, "no_reachable_frontier");
    EXPECT_TRUE(r.completed);
    EXPECT_EQ(r.collisions, 0u);
    EXPECT_LT(r.exploration_time_s, p.time_limit);
    EXPECT_LE(r.peak_rss_mb, 500.0);
    // Coverage counts known (free and occupied) task-box voxels: at least the free volume the
    // vehicle can reach.
    const Scene &scene = setup.simulator().scene();
    EXPECT_GE(r.coverage_m3, reachableFreeVolume(*scene.truth, p.task_box, p.start, 0.25));
    EXPECT_GT(oracle->tourSize(), 0u);
    EXPECT_LE(4 * oracle->abandonedCount(), oracle->tourSize());
    std::printf("%s seed %u: oracle %.1f s, %.1f m^3, tour %zu, abandoned %zu, loiters %zu, peak %.0f MB\n",
                p.name.c_str(), (unsigned)p.scene.seed, r.exploration_time_s, r.coverage_m3, oracle->tourSize(),
                oracle->abandonedCount(), (std::size_t)r.loiters, r.peak_rss_mb);
}

INSTANTIATE_TEST_SUITE_P(ProceduralProblems, OracleCompletes, ::testing::ValuesIn(smallProceduralCases()),
                         [](const auto &info)
                         { return info.param.first + "_seed" + std::to_string(info.param.second); });
