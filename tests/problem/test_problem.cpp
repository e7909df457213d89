/* Problem files: every shipped problem loads and builds; bad input is refused naming file and key. */
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/Observability.h"
#include "ompl_scope/world/Problem.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <unistd.h>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

using namespace ompl_scope;
namespace fs = std::filesystem;

namespace
{
    const std::string kProblems = OMPL_SCOPE_SOURCE_DIR "/problems";
    const std::string kMaps = OMPL_SCOPE_SOURCE_DIR "/../shared/maps";

    fs::path tempDir()
    {
        fs::path d = fs::temp_directory_path() / ("ompl_scope_test_problem_" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }

    std::string writeFile(const std::string &name, const std::string &text)
    {
        fs::path p = tempDir() / name;
        std::ofstream(p) << text;
        return p.string();
    }

    std::vector<std::string> problemFiles()
    {
        std::vector<std::string> out;
        for (const char *sub : {"", "/epee"})
            for (const auto &e : fs::directory_iterator(kProblems + sub))
                if (e.path().extension() == ".yaml")
                    out.push_back(e.path().string());
        std::sort(out.begin(), out.end());
        return out;
    }

    /** The top-level lines of a small valid procedural problem, by key. */
    std::map<std::string, std::string> baseLines()
    {
        return {{"name", "name: tiny"},
                {"scene", "scene: {generator: maze, seed: 3, params: {cells_x: 3, cells_y: 3}}"},
                {"map_bounds", "map_bounds: {min: [-5, -5, -1], max: [5, 5, 4]}"},
                {"task_box", "task_box: {min: [-3, -3, 0], max: [3, 3, 3]}"},
                {"start", "start: {position: [0, 0, 1], yaw: 0.5}"},
                {"resolution", "resolution: 0.1"},
                {"sensor", "sensor: {hfov_deg: 90, vfov_deg: 60, range: 4, width: 8, height: 6}"},
                {"vehicle", "vehicle: {radius: 0.2, v_max: 1.5}"},
                {"time_limit", "time_limit: 100"}};
    }

    std::string compose(std::map<std::string, std::string> lines)
    {
        std::string s;
        for (const auto &kv : lines)
            if (!kv.second.empty())
                s += kv.second + "\n";
        return s;
    }
}  // namespace

TEST(Problem, BaseProblemIsValid)
{
    Problem p = loadProblem(writeFile("base.yaml", compose(baseLines())));
    EXPECT_EQ(p.name, "tiny");
    EXPECT_EQ(p.scene.generator, "maze");
    EXPECT_EQ(p.scene.seed, 3u);
    EXPECT_DOUBLE_EQ(p.scene.params.at("cells_x"), 3.0);
    EXPECT_DOUBLE_EQ(p.start_yaw, 0.5);
    EXPECT_DOUBLE_EQ(p.sensor.hfov_deg, 90.0);
    EXPECT_EQ(p.sensor.width, 8);
    EXPECT_DOUBLE_EQ(p.sensor.rate_hz, 15.0);  // default kept
    EXPECT_DOUBLE_EQ(p.vehicle.v_max, 1.5);
    EXPECT_DOUBLE_EQ(p.time_limit, 100.0);
    Scene s = buildScene(p);
    EXPECT_GT(s.truth->countOccupied(), 0u);
}

TEST(Problem, EveryShippedProblemBuildsWithAFreeStart)
{
    if (!fs::exists(kMaps + "/complex_office.stl"))
        FAIL() << "shared maps not found at " << kMaps << " (tests need ../shared/maps)";
    std::vector<std::string> files = problemFiles();
    ASSERT_GE(files.size(), 7u);
    for (const std::string &f : files)
    {
        SCOPED_TRACE(f);
        Problem p = loadProblem(f, kMaps);
        Scene s;
        ASSERT_NO_THROW(s = buildScene(p));
        ASSERT_TRUE(s.truth && s.fclModel);
        EXPECT_FALSE(s.fclModel->sphereCollides(p.start, p.vehicle.radius));
        EXPECT_FALSE(s.fclModel->sphereCollides(p.start, 0.5)) << "start needs 0.5 m clearance";
        EXPECT_TRUE(p.task_box.contains(p.start));
        double v = reachableFreeVolume(*s.truth, p.task_box, p.start, 0.25);
        // A tunnel network fills a small part of the square it spans (tunnel_large: 8 %).
        EXPECT_GT(v, (p.scene.generator == "tunnel" ? 0.05 : 0.2) * p.task_box.volume());
        EXPECT_LT(v, p.task_box.volume());
        std::printf("%-16s task box %8.2f m^3, reachable free %8.2f m^3\n", p.name.c_str(), p.task_box.volume(), v);
    }
}

TEST(Problem, EpeeTaskBoxesMatchTheMapsReadme)
{
    if (!fs::exists(kMaps + "/complex_office.stl"))
        FAIL() << "shared maps not found at " << kMaps << " (tests need ../shared/maps)";
    // README: 1800, 2394.6 (34.6^2 * 2 is in fact 2394.32), 1680 m^3.
    std::map<std::string, double> expected{{"complex_office", 1800.0}, {"octa_maze", 2394.6}, {"darpa_tunnel", 1680.0}};
    for (const auto &kv : expected)
    {
        Problem p = loadProblem(kProblems + "/epee/" + kv.first + ".yaml", kMaps);
        EXPECT_NEAR(p.task_box.volume(), kv.second, 0.5) << kv.first;
        EXPECT_EQ(fs::path(p.scene.epee_config).filename(), kv.first + ".yaml");
    }
}

TEST(Problem, StartInCollisionIsRefused)
{
    if (!fs::exists(kMaps + "/complex_office.stl"))
        FAIL() << "shared maps not found at " << kMaps << " (tests need ../shared/maps)";
    // README: complex_office (0, 0, 1) is 0.17 m from a diagonal wall.
    std::string f = writeFile("office_bad_start.yaml",
                              "scene: {file: complex_office.stl, epee_config: complex_office.yaml}\n"
                              "map_bounds: {min: [-20, -20, -1], max: [20, 20, 3]}\n"
                              "task_box: {min: [-15, -15, 0], max: [15, 15, 2]}\n"
                              "start: {position: [0, 0, 1]}\nresolution: 0.1\n");
    Problem p = loadProblem(f, kMaps);
    try
    {
        buildScene(p);
        FAIL() << "start in collision was accepted";
    }
    catch (const InputError &e)
    {
        std::string w = e.what();
        EXPECT_NE(w.find(f), std::string::npos) << w;
        EXPECT_NE(w.find("start.position"), std::string::npos) << w;
        EXPECT_NE(w.find("collides"), std::string::npos) << w;
    }
}

TEST(Problem, SceneFilesResolveAgainstMapsDirThenEnvThenProblemDir)
{
    if (!fs::exists(kMaps + "/complex_office.stl"))
        FAIL() << "shared maps not found at " << kMaps << " (tests need ../shared/maps)";
    std::string f = writeFile("resolve.yaml",
                              "scene: {file: complex_office.stl}\n"
                              "map_bounds: {min: [-20, -20, -1], max: [20, 20, 3]}\n"
                              "task_box: {min: [-15, -15, 0], max: [15, 15, 2]}\n"
                              "start: {position: [0.5, -0.5, 1]}\nresolution: 0.1\n");
    ::unsetenv("OMPL_SCOPE_MAPS");
    EXPECT_EQ(fs::path(loadProblem(f, kMaps).scene.file), fs::path(kMaps + "/complex_office.stl").lexically_normal());
    ::setenv("OMPL_SCOPE_MAPS", kMaps.c_str(), 1);
    EXPECT_NO_THROW(loadProblem(f));
    ::unsetenv("OMPL_SCOPE_MAPS");
    try
    {
        loadProblem(f);  // falls back to the temp dir, which has no STL
        FAIL() << "missing scene file accepted";
    }
    catch (const InputError &e)
    {
        std::string w = e.what();
        EXPECT_NE(w.find("scene.file: not found: "), std::string::npos) << w;
        EXPECT_NE(w.find((tempDir() / "complex_office.stl").string()), std::string::npos) << w;
        EXPECT_NE(w.find("OMPL_SCOPE_MAPS"), std::string::npos) << w;
    }
}

struct BadCase
{
    const char *what;
    std::map<std::string, std::string> change;  // top-level key -> replacement line ("" removes it)
    const char *key;                            // must appear in what()
};

TEST(Problem, BadInputIsAnInputErrorNamingFileAndKey)
{
    const std::vector<BadCase> cases{
        {"unknown top key", {{"zz", "colour: red"}}, "colour: unknown key"},
        {"unknown sensor key", {{"sensor", "sensor: {hfv_deg: 90}"}}, "sensor.hfv_deg: unknown key"},
        {"unknown vehicle key", {{"vehicle", "vehicle: {speed: 1}"}}, "vehicle.speed: unknown key"},
        {"unknown start key", {{"start", "start: {position: [0, 0, 1], pitch: 0}"}}, "start.pitch: unknown key"},
        {"unknown scene key", {{"scene", "scene: {generator: maze, colour: 1}"}}, "scene.colour: unknown key"},
        {"unknown param",
         {{"scene", "scene: {generator: maze, params: {cells: 3}}"}},
         "scene.params.cells: unknown key"},
        {"unknown box key", {{"task_box", "task_box: {min: [-3, -3, 0], max: [3, 3, 3], mid: 0}"}}, "task_box.mid"},
        {"missing scene", {{"scene", ""}}, "scene: missing"},
        {"missing map_bounds", {{"map_bounds", ""}}, "map_bounds: missing"},
        {"missing task_box", {{"task_box", ""}}, "task_box: missing"},
        {"missing start", {{"start", ""}}, "start: missing"},
        {"missing position", {{"start", "start: {yaw: 0}"}}, "start.position: missing"},
        {"missing resolution", {{"resolution", ""}}, "resolution: missing"},
        {"missing box max", {{"task_box", "task_box: {min: [-3, -3, 0]}"}}, "task_box.max: missing"},
        {"resolution not a number", {{"resolution", "resolution: fine"}}, "resolution"},
        {"resolution nan", {{"resolution", "resolution: .nan"}}, "resolution"},
        {"resolution zero", {{"resolution", "resolution: 0"}}, "resolution"},
        {"resolution negative", {{"resolution", "resolution: -0.1"}}, "resolution"},
        {"position too short", {{"start", "start: {position: [0, 0]}"}}, "start.position"},
        {"position not a list", {{"start", "start: {position: 3}"}}, "start.position"},
        {"position inf", {{"start", "start: {position: [0, .inf, 1]}"}}, "start.position"},
        {"yaw a list", {{"start", "start: {position: [0, 0, 1], yaw: [1]}"}}, "start.yaw"},
        {"bounds min too long",
         {{"map_bounds", "map_bounds: {min: [-5, -5, -1, 0], max: [5, 5, 4]}"}},
         "map_bounds.min"},
        {"inverted map", {{"map_bounds", "map_bounds: {min: [5, -5, -1], max: [-5, 5, 4]}"}}, "map_bounds"},
        {"empty task box", {{"task_box", "task_box: {min: [-3, -3, 0], max: [3, 3, 0]}"}}, "task_box"},
        {"task box outside", {{"task_box", "task_box: {min: [-3, -3, 0], max: [3, 3, 5]}"}}, "task_box"},
        {"start outside", {{"start", "start: {position: [0, 0, 9]}"}}, "start.position"},
        {"sensor width 0", {{"sensor", "sensor: {width: 0}"}}, "sensor.width"},
        {"sensor height 0", {{"sensor", "sensor: {height: 0}"}}, "sensor.height"},
        {"sensor width fractional", {{"sensor", "sensor: {width: 1.5}"}}, "sensor.width"},
        {"hfov 180", {{"sensor", "sensor: {hfov_deg: 180}"}}, "sensor.hfov_deg"},
        {"vfov 0", {{"sensor", "sensor: {vfov_deg: 0}"}}, "sensor.vfov_deg"},
        {"range 0", {{"sensor", "sensor: {range: 0}"}}, "sensor.range"},
        {"rate negative", {{"sensor", "sensor: {rate_hz: -1}"}}, "sensor.rate_hz"},
        {"dropout 1", {{"sensor", "sensor: {dropout: 1}"}}, "sensor.dropout"},
        {"noise negative", {{"sensor", "sensor: {noise_sigma: -0.1}"}}, "sensor.noise_sigma"},
        {"sensor not a map", {{"sensor", "sensor: 5"}}, "sensor"},
        {"radius 0", {{"vehicle", "vehicle: {radius: 0}"}}, "vehicle.radius"},
        {"v_max text", {{"vehicle", "vehicle: {v_max: fast}"}}, "vehicle.v_max"},
        {"time limit 0", {{"time_limit", "time_limit: 0"}}, "time_limit"},
        {"name a list", {{"name", "name: [a]"}}, "name"},
        {"file and generator", {{"scene", "scene: {generator: maze, file: x.stl}"}}, "scene"},
        {"neither file nor generator", {{"scene", "scene: {inflate: 1}"}}, "scene"},
        {"scene file missing", {{"scene", "scene: {file: no_such_scene.stl}"}}, "scene.file: not found: "},
        {"epee config missing",
         {{"scene", "scene: {generator: maze, epee_config: nope.yaml}"}},
         "scene.epee_config: not found"},
        {"unknown generator", {{"scene", "scene: {generator: castle}"}}, "scene.generator"},
        {"seed negative", {{"scene", "scene: {generator: maze, seed: -1}"}}, "scene.seed"},
        {"seed text", {{"scene", "scene: {generator: maze, seed: abc}"}}, "scene.seed"},
        {"inflate negative", {{"scene", "scene: {generator: maze, inflate: -1}"}}, "scene.inflate"},
        {"param out of range", {{"scene", "scene: {generator: maze, params: {cells_x: 1}}"}}, "scene.params.cells_x"},
        {"param not a number", {{"scene", "scene: {generator: maze, params: {loops: many}}"}}, "scene.params.loops"},
        {"scene too big for map", {{"scene", "scene: {generator: maze, params: {cells_x: 9}}"}}, "map_bounds"},
        {"yaml syntax", {{"zz", "resolution: [0.1"}}, "line"},
        {"top key twice", {{"zz", "resolution: 0.2"}}, "resolution: given twice"},
        {"nested key twice", {{"sensor", "sensor: {range: 4, range: 5}"}}, "sensor.range: given twice"},
        {"param twice",
         {{"scene", "scene: {generator: maze, params: {cells_x: 3, cells_x: 4}}"}},
         "scene.params.cells_x: given twice"},
        {"root not a map",
         {{"name", "- a"},
          {"scene", ""},
          {"map_bounds", ""},
          {"task_box", ""},
          {"start", ""},
          {"resolution", ""},
          {"sensor", ""},
          {"vehicle", ""},
          {"time_limit", ""}},
         "expected a mapping"},
    };
    int n = 0;
    for (const BadCase &c : cases)
    {
        SCOPED_TRACE(c.what);
        std::map<std::string, std::string> lines = baseLines();
        for (const auto &kv : c.change)
            lines[kv.first] = kv.second;
        std::string f = writeFile("bad_" + std::to_string(n++) + ".yaml", compose(lines));
        try
        {
            loadProblem(f, tempDir().string());
            ADD_FAILURE() << "accepted: " << compose(lines);
        }
        catch (const InputError &e)
        {
            std::string w = e.what();
            EXPECT_EQ(w.rfind(f + ": ", 0), 0u) << w;  // starts with the file name
            EXPECT_NE(w.find(c.key), std::string::npos) << "expected '" << c.key << "' in: " << w;
        }
    }
}

TEST(Problem, MissingProblemFileIsAnInputError)
{
    EXPECT_THROW(loadProblem("/nonexistent/problem.yaml"), InputError);
}

TEST(Problem, OctomapScenesLoadTheirOccupiedLeaves)
{
    // A 4 x 4 m floor of 0.2 m leaves (coarser than the 0.1 m map, so each leaf covers 8 cells).
    octomap::OcTree tree(0.2);
    for (double x = -1.9; x < 2.0; x += 0.2)
        for (double y = -1.9; y < 2.0; y += 0.2)
            tree.updateNode(octomap::point3d((float)x, (float)y, -0.1f), true);
    std::string bt = (tempDir() / "floor.bt").string();
    ASSERT_TRUE(tree.writeBinary(bt));
    std::string text =
        "scene: {file: floor.bt}\n"
        "map_bounds: {min: [-3, -3, -1], max: [3, 3, 3]}\n"
        "task_box: {min: [-2, -2, 0], max: [2, 2, 2]}\n";
    Problem p = loadProblem(writeFile("floor.yaml", text + "start: {position: [0, 0, 1]}\nresolution: 0.1\n"),
                            tempDir().string());
    Scene s = buildScene(p);
    EXPECT_TRUE(s.mesh.triangles.empty());
    EXPECT_EQ(s.truth->countOccupied(), 40u * 40u * 2u);
    EXPECT_TRUE(s.truth->occupiedAt({1.95, -1.95, -0.05}));
    EXPECT_FALSE(s.truth->occupiedAt({0, 0, 0.05}));
    Problem low = loadProblem(writeFile("floor_low.yaml", text + "start: {position: [0, 0, 0.1]}\nresolution: 0.1\n"),
                              tempDir().string());
    EXPECT_THROW(buildScene(low), InputError);
}
