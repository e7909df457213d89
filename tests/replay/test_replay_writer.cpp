/* The replay writer: its byte encoding round-trips, a recorded run decodes back to the map the run
   ended with, recording leaves the run unchanged, and a run's strings stay data in the pages. */
#include "harness/ReplayEncoding.h"
#include "harness/ReplayRecorder.h"
#include "harness/ReplayWriter.h"
#include "ompl_scope/planners/scope/ScopePlanner.h"
#include "ompl_scope/sim/ExplorationSetup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace ompl_scope;
using namespace ompl_scope::harness;

namespace
{
    const std::string kEvil = "</script><script>document.title='x'</script>";

    /** Decodes a JSON string literal (the subset scriptJsonString writes) back to UTF-8. */
    std::string jsonUnquote(const std::string &lit)
    {
        EXPECT_GE(lit.size(), 2u);
        std::string out;
        for (std::size_t i = 1; i + 1 < lit.size(); ++i)
        {
            if (lit[i] != '\\')
            {
                out += lit[i];
                continue;
            }
            const char e = lit[++i];
            if (e != 'u')
            {
                out += e;
                continue;
            }
            const unsigned cp = std::stoul(lit.substr(i + 1, 4), nullptr, 16);
            i += 4;
            if (cp < 0x80)
                out += (char)cp;
            else if (cp < 0x800)
                out += {(char)(0xc0 | cp >> 6), (char)(0x80 | (cp & 63))};
            else
                out += {(char)(0xe0 | cp >> 12), (char)(0x80 | ((cp >> 6) & 63)), (char)(0x80 | (cp & 63))};
        }
        return out;
    }

    struct TinyRun
    {
        std::unique_ptr<ExplorationSetup> setup;
        std::unique_ptr<ReplayRecorder> recorder;
        ExplorationResult result;
    };

    TinyRun tinyRun(bool record, const std::string &planner = "scope")
    {
        SimOptions o;
        o.deterministic = true;
        o.time_limit_s = 8.0;
        TinyRun r;
        r.setup = std::make_unique<ExplorationSetup>(std::string(OMPL_SCOPE_SOURCE_DIR) + "/tests/data/bench_tiny.yaml",
                                                     "", o);
        r.setup->setPlannerByName(planner);
        r.setup->setup();
        r.recorder = std::make_unique<ReplayRecorder>(r.setup->simulator(), *r.setup->explorationPlanner(), 3);
        if (record)
            r.recorder->attach(r.setup->simulator());
        r.setup->solve(600.0);
        r.result = r.setup->explorationPlanner()->lastResult();
        r.recorder->finish();
        return r;
    }
}  // namespace

TEST(ReplayEncoding, VarintsAndIndexSetsRoundTrip)
{
    const std::vector<std::uint64_t> us = {0, 1, 127, 128, 300, 16383, 16384, 4294967295ull, 1ull << 53};
    const std::vector<std::int64_t> ss = {0, -1, 1, -64, 64, -65, -4000000000ll, 4000000000ll};
    ByteWriter w;
    for (auto v : us)
        w.u(v);
    for (auto v : ss)
        w.s(v);
    w.indexSet({42, 7, 1000000, 8});
    w.indexSet({});
    ByteReader r(w.bytes());
    for (auto v : us)
        EXPECT_EQ(r.u(), v);
    for (auto v : ss)
        EXPECT_EQ(r.s(), v);
    EXPECT_EQ(r.indexSet(), (std::vector<std::uint32_t>{7, 8, 42, 1000000}));
    EXPECT_TRUE(r.indexSet().empty());
    EXPECT_TRUE(r.atEnd());
    EXPECT_THROW(r.u(), std::runtime_error);
    // Small values take one byte: the gaps of dense voxel sets stay short.
    ByteWriter one;
    one.u(127);
    one.s(-64);
    EXPECT_EQ(one.bytes().size(), 2u);
}

TEST(ReplayEncoding, ZlibAndBase64)
{
    std::string data;
    for (int i = 0; i < 100000; ++i)
        data += (char)(i % 7 == 0 ? i & 255 : 1);
    const std::string z = zlibCompress(data);
    EXPECT_LT(z.size(), data.size() / 4);
    EXPECT_EQ(zlibDecompress(z), data);
    EXPECT_THROW(zlibDecompress(z.substr(0, z.size() / 2)), std::runtime_error);
    // RFC 4648, section 10.
    EXPECT_EQ(base64(""), "");
    EXPECT_EQ(base64("f"), "Zg==");
    EXPECT_EQ(base64("fo"), "Zm8=");
    EXPECT_EQ(base64("foo"), "Zm9v");
    EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
    EXPECT_EQ(base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(ReplayEscaping, ScriptJsonStringsCannotLeaveTheirScript)
{
    for (const std::string s : {kEvil, std::string("a\"b\\c\n\t"), std::string("<!-- x -->&amp;"),
                                std::string("caf\xc3\xa9 \xe2\x80\xa8 line"), std::string("\x01\x7f")})
    {
        const std::string lit = scriptJsonString(s);
        EXPECT_EQ(lit.find('<'), std::string::npos) << lit;
        EXPECT_EQ(lit.find('>'), std::string::npos) << lit;
        EXPECT_EQ(lit.find('&'), std::string::npos) << lit;
        EXPECT_EQ(lit.find("\xe2\x80\xa8"), std::string::npos) << lit;
        for (char c : lit)
            EXPECT_GE((unsigned char)c, 0x20u) << lit;
        EXPECT_EQ(jsonUnquote(lit), s);
    }
    // Invalid UTF-8 becomes U+FFFD instead of passing through.
    EXPECT_EQ(scriptJsonString("a\xff"
                               "b"),
              "\"a\\ufffdb\"");
    EXPECT_EQ(htmlEscape(kEvil), "&lt;/script&gt;&lt;script&gt;document.title=&#39;x&#39;&lt;/script&gt;");
}

TEST(ReplayEscaping, TemplateMarkersAreFilledOnceInOnePass)
{
    const std::string page = fillTemplate("<a>@@A@@</a><b>@@B@@</b>", {{"A", "@@B@@"}, {"B", "2"}});
    EXPECT_EQ(page, "<a>@@B@@</a><b>2</b>");
    EXPECT_THROW(fillTemplate("@@A@@ @@C@@", {{"A", "1"}}), std::runtime_error);
    EXPECT_THROW(fillTemplate("@@A@@ @@A@@", {{"A", "1"}}), std::runtime_error);
    EXPECT_THROW(fillTemplate("@@A@@", {{"A", "1"}, {"B", "2"}}), std::runtime_error);
    EXPECT_THROW(fillTemplate("@@A", {{"A", "1"}}), std::runtime_error);
}

TEST(ReplayEscaping, StudyPageShowsNamesAsText)
{
    const std::string md = "| planner | time (s) |\n|---|---:|\n| " + kEvil + " | 12.5 |\n";
    const std::string page =
        studyPageHtml(kEvil, md, {"figures/a<b>.png"}, {{kEvil, "scope", 2, "runs/x/scope/2", true}});
    EXPECT_EQ(page.find("<script"), std::string::npos);
    EXPECT_NE(page.find("<th>planner</th><th>time (s)</th>"), std::string::npos);
    EXPECT_NE(page.find("<td>&lt;/script&gt;&lt;script&gt;document.title=&#39;x&#39;&lt;/script&gt;</td><td>12.5</td>"),
              std::string::npos);
    EXPECT_NE(page.find("src=\"figures/a&lt;b&gt;.png\""), std::string::npos);
    EXPECT_NE(page.find("href=\"runs/x/scope/2/replay.html\""), std::string::npos);
}

TEST(ReplayRecorder, RecordingLeavesTheRunUnchanged)
{
    const TinyRun with = tinyRun(true), without = tinyRun(false);
    ASSERT_EQ(with.result.trajectory.size(), without.result.trajectory.size());
    for (std::size_t i = 0; i < with.result.trajectory.size(); ++i)
        ASSERT_EQ(with.result.trajectory[i].p, without.result.trajectory[i].p) << "frame " << i;
    EXPECT_EQ(with.recorder->frames().size(), with.result.trajectory.size());
    EXPECT_TRUE(without.recorder->frames().empty());
}

TEST(ReplayRecorder, EncodedRunDecodesToTheFinalMap)
{
    const TinyRun run = tinyRun(true);
    const Simulator &sim = run.setup->simulator();
    const ExplorationResult &r = run.result;
    ASSERT_GT(r.trajectory.size(), 20u);
    ByteReader in(encodeReplay(r, sim, *run.recorder));
    EXPECT_EQ(in.u(), 2u);
    const auto truth = in.indexSet();
    ASSERT_FALSE(truth.empty());
    const GridGeometry &g = sim.map().geometry();
    const Box3 &box = sim.problem().task_box;
    for (std::uint32_t i : truth)
    {
        const Cell c = g.cellOfIndex(i);
        ASSERT_TRUE(sim.scene().truth->occupied(c));
        // A face the flight can see: a free neighbour inside the task box.
        bool faces = false;
        for (int a = 0; a < 3; ++a)
            for (int s : {-1, 1})
            {
                Cell k = c;
                k[a] += s;
                faces = faces || (!sim.scene().truth->occupied(k) && box.contains(g.center(k)));
            }
        ASSERT_TRUE(faces) << "cell " << i;
    }
    const std::size_t n = in.u();
    ASSERT_EQ(n, r.trajectory.size());
    std::set<std::uint32_t> occ;
    std::size_t afterFirst = 0;
    for (std::size_t f = 0; f < n; ++f)
    {
        for (std::uint32_t i : in.indexSet())
            ASSERT_TRUE(occ.insert(i).second) << "cell " << i << " added twice";
        for (std::uint32_t i : in.indexSet())
            ASSERT_EQ(occ.erase(i), 1u) << "cell " << i << " removed but not there";
        if (f == 0)
            afterFirst = occ.size();
    }
    std::set<std::uint32_t> final;
    for (std::size_t i = 0; i < g.size(); ++i)
        if (sim.map().state(i) == Voxel::Occupied)
            final.insert((std::uint32_t)i);
    EXPECT_EQ(occ, final);
    EXPECT_LT(afterFirst, final.size());  // the map grows over the frames
    std::int64_t t = 0, x = 0, y = 0, z = 0;
    for (std::size_t f = 0; f < n; ++f)
    {
        t += in.s(), x += in.s(), y += in.s(), z += in.s();
        EXPECT_NEAR(in.s() / 1e3, std::remainder(r.trajectory[f].yaw, 2 * M_PI), 1e-3);
        EXPECT_NEAR(in.u() / 1e3, r.trajectory[f].v.norm(), 1e-3);
        ASSERT_NEAR(t / 1e3, r.trajectory[f].t, 1e-3);
        ASSERT_NEAR((Eigen::Vector3d(x, y, z) / 1e3 - r.trajectory[f].p).norm(), 0.0, 1e-3);
    }
    std::int64_t c = 0;
    for (std::size_t f = 0; f < n; ++f)
        c += in.s();
    EXPECT_NEAR(c / 1e3, r.coverage.back().second, 1e-3);
    const std::size_t goals = in.u();
    EXPECT_EQ(goals, r.goals.size());
    for (std::size_t k = 0; k < goals * 6; ++k)
        k % 6 == 5 ? (void)in.u() : (void)in.s();
    const std::size_t graphs = in.u();
    ASSERT_GE(graphs, 2u);
    std::size_t nodes = 0, activated = 0, regions = 0;
    std::vector<double> scores;
    for (std::size_t k = 0; k < graphs; ++k)
    {
        EXPECT_LT(in.u(), n);
        in.u();
        nodes = in.indexSet().size();
        activated = 0;
        for (std::size_t i = 0; i < nodes; ++i)
            activated += in.u() > 0 ? 1 : 0;
        const std::size_t edges = in.u();
        std::size_t a = 0;
        for (std::size_t e = 0; e < edges; ++e)
        {
            a += in.u();
            ASSERT_LT(a + in.u(), nodes);
        }
        regions = in.u();
        scores.clear();
        for (std::size_t i = 0; i < regions; ++i)
        {
            in.u();
            scores.push_back(in.u() / 1e4);
        }
    }
    EXPECT_TRUE(in.atEnd());
    const auto *scope = dynamic_cast<const ScopePlanner *>(run.setup->explorationPlanner());
    ASSERT_NE(scope, nullptr);
    EXPECT_EQ(nodes, scope->graph()->numNodes());
    // The tagged nodes are the live nodes of the last analysis's regions (an iteration that keeps
    // its goal skips the analysis, and nodes can go in the meantime).
    std::size_t regioned = 0;
    for (const auto &kv : scope->regions().regionOf)
        regioned += kv.first < (int)scope->graph()->nodes().size() && scope->graph()->nodes()[kv.first].alive &&
                    g.inside(g.cellOf(scope->graph()->nodes()[kv.first].position));
    EXPECT_EQ(activated, regioned);
    EXPECT_GT(regioned, 0u);
    ASSERT_EQ(regions, scope->regions().regions.size());
    for (std::size_t i = 0; i < regions; ++i)
        EXPECT_NEAR(scores[i], scope->regions().regions[i].s_iso, 1e-4) << "region " << i;
}
