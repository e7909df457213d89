/* End to end: ompl_scope_explore writes replay.html for a short SCOPE run of a problem whose name is
   markup; tests/replay/browser_check.js renders it in headless Chromium (playwright-core, pinned by
   tests/replay/package.json and package-lock.json, installed into the build folder) and checks it.
   The screenshots stay in <build>/replay_e2e as artefacts. */
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace
{
    const std::string kSrc = OMPL_SCOPE_SOURCE_DIR;
    const std::string kWork = std::string(OMPL_SCOPE_BINARY_DIR) + "/replay_e2e";
    const std::string kEvil = "</script><script>document.title='x'</script>";

    std::string slurp(const fs::path &p)
    {
        std::ifstream in(p);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }

    int sh(const std::string &cmd)
    {
        const int rc = std::system(cmd.c_str());
        return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
    }

    /** playwright-core at the locked version in kWork/node_modules (npm ci when it is not there). */
    void installPlaywright()
    {
        fs::create_directories(kWork);
        const fs::path installed = fs::path(kWork) / "node_modules/playwright-core/package.json";
        const std::string lock = slurp(kSrc + "/tests/replay/package-lock.json");
        if (fs::exists(installed) && slurp(fs::path(kWork) / "package-lock.json") == lock)
            return;
        fs::copy_file(kSrc + "/tests/replay/package.json", fs::path(kWork) / "package.json",
                      fs::copy_options::overwrite_existing);
        fs::copy_file(kSrc + "/tests/replay/package-lock.json", fs::path(kWork) / "package-lock.json",
                      fs::copy_options::overwrite_existing);
        ASSERT_EQ(sh("cd '" + kWork + "' && npm ci --no-audit --no-fund --ignore-scripts >npm.log 2>&1"), 0)
            << slurp(fs::path(kWork) / "npm.log");
    }
}  // namespace

TEST(ReplayE2E, ChromiumRendersAShortScopeRun)
{
    ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "Debian's chromium is missing: run setup.sh --tests";
    installPlaywright();
    ASSERT_FALSE(HasFailure());
    const fs::path dir = fs::temp_directory_path() / ("ompl_scope_e2e_replay_" + std::to_string(getpid()));
    fs::create_directories(dir);
    // The tiny maze under a name that is markup: the page must show it as text.
    std::string yaml = slurp(kSrc + "/tests/data/bench_tiny.yaml");
    yaml = std::regex_replace(yaml, std::regex("\nname: [^\n]*"), "\nname: \"" + kEvil + "\"");
    {
        std::ofstream(dir / "evil.yaml") << yaml;
    }
    const std::string exe = std::string(OMPL_SCOPE_BINARY_DIR) + "/bin/ompl_scope_explore";
    ASSERT_EQ(sh(exe + " --problem '" + (dir / "evil.yaml").string() +
                 "' --planner scope --deterministic --time-limit 25 --out '" + (dir / "run").string() + "' > '" +
                 (dir / "explore.log").string() + "' 2>&1"),
              0)
        << slurp(dir / "explore.log");
    const std::string page = slurp(dir / "run/replay.html");
    ASSERT_FALSE(page.empty());
    EXPECT_EQ(page.find(kEvil), std::string::npos);
    EXPECT_EQ(page.find("<script>document.title"), std::string::npos);

    const std::string out = (dir / "browser.json").string();
    const int rc =
        sh("NODE_PATH='" + kWork + "/node_modules' node '" + kSrc + "/tests/replay/browser_check.js' '" +
           (dir / "run/replay.html").string() + "' '" + kWork + "/screenshot' \"" + kEvil + "\" > '" + out + "' 2>&1");
    const std::string report = slurp(out);
    std::cout << report;
    EXPECT_EQ(rc, 0) << report;
    EXPECT_TRUE(fs::exists(kWork + "/screenshot.png"));
    if (!HasFailure())
        fs::remove_all(dir);
}

TEST(ReplayE2E, StudyPageLinksEveryRunsReplay)
{
    const fs::path out = fs::temp_directory_path() / ("ompl_scope_e2e_study_page_" + std::to_string(getpid()));
    const std::string bin = std::string(OMPL_SCOPE_BINARY_DIR) + "/bin/ompl_scope_benchmark";
    const std::string problem = kSrc + "/tests/data/bench_tiny.yaml";
    fs::create_directories(out);
    for (const bool replay : {true, false})
    {
        const fs::path dir = out / (replay ? "with" : "without");
        ASSERT_EQ(
            sh(bin + " --problems '" + problem + "' --planners nearest_frontier --runs 1 --no-oracle --no-figures" +
               " --time-limit 10 " + (replay ? "" : "--no-replay ") + "--out '" + dir.string() + "' > '" +
               (out / "log").string() + "' 2>&1"),
            0)
            << slurp(out / "log");
        const std::string index = slurp(dir / "index.html");
        ASSERT_FALSE(index.empty());
        EXPECT_NE(index.find("<td>nearest_frontier</td>"), std::string::npos);  // table.md's rows
        const fs::path run = dir / "runs/bench_tiny/nearest_frontier/0";
        EXPECT_EQ(fs::exists(run / "replay.html"), replay);
        EXPECT_EQ(index.find("href=\"runs/bench_tiny/nearest_frontier/0/replay.html\"") != std::string::npos, replay);
    }
    if (!HasFailure())
        fs::remove_all(out);
}
