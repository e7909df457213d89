/* Replays every stored fuzz input (tests/fuzz/seeds/<target>/ and regressions/<target>/) through
   its target's fuzzOne, in the normal build: no input may crash or raise anything but InputError. */
#include "FuzzTargets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
    namespace fs = std::filesystem;
    using Target = int (*)(const std::uint8_t *, std::size_t);

    const fs::path kFuzzDir = fs::path(OMPL_SCOPE_SOURCE_DIR) / "tests" / "fuzz";

    std::vector<fs::path> inputs(const std::string &sub, const std::string &target)
    {
        std::vector<fs::path> files;
        const fs::path dir = kFuzzDir / sub / target;
        if (fs::is_directory(dir))
            for (const auto &e : fs::directory_iterator(dir))
                if (e.is_regular_file() && e.path().filename() != "README.md")
                    files.push_back(e.path());
        std::sort(files.begin(), files.end());
        return files;
    }

    /** Runs each stored input; returns how many were run. */
    std::size_t replay(const std::string &sub, const std::string &target, Target fuzzOne)
    {
        const std::vector<fs::path> files = inputs(sub, target);
        for (const fs::path &f : files)
        {
            std::ifstream in(f, std::ios::binary);
            const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            SCOPED_TRACE(f.string());
            try
            {
                EXPECT_EQ(0, fuzzOne(reinterpret_cast<const std::uint8_t *>(bytes.data()), bytes.size()));
            }
            catch (const std::exception &e)
            {
                ADD_FAILURE() << "exception other than InputError: " << e.what();
            }
            catch (...)
            {
                ADD_FAILURE() << "non-std exception";
            }
        }
        return files.size();
    }

    struct Case
    {
        const char *name;
        Target fuzzOne;
    };

    class FuzzReplay : public ::testing::TestWithParam<Case>
    {
    };

    TEST_P(FuzzReplay, SeedsFollowTheContract)
    {
        // Every target ships seeds; an empty folder would make this test vacuous.
        EXPECT_GT(replay("seeds", GetParam().name, GetParam().fuzzOne), 0u);
    }

    TEST_P(FuzzReplay, RegressionsFollowTheContract)
    {
        replay("regressions", GetParam().name, GetParam().fuzzOne);
    }

    INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay,
                             ::testing::Values(Case{"stl", &ompl_scope::fuzz::stl::fuzzOne},
                                               Case{"pcd", &ompl_scope::fuzz::pcd::fuzzOne},
                                               Case{"octomap", &ompl_scope::fuzz::octomap::fuzzOne},
                                               Case{"problem", &ompl_scope::fuzz::problem::fuzzOne},
                                               Case{"tsp", &ompl_scope::fuzz::tsp::fuzzOne}),
                             [](const ::testing::TestParamInfo<Case> &i) { return std::string(i.param.name); });
}  // namespace
