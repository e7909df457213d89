/* Tests of the scene readers: the shared maps, hand-written files, and every kind of bad input. */
#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/Loaders.h"

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace ompl_scope;
namespace fs = std::filesystem;

namespace
{
    /** Path of a shared map; the test FAILS (not skips) when it is missing. */
    std::string mapPath(const std::string &name)
    {
        const std::string p = std::string(OMPL_SCOPE_SOURCE_DIR) + "/../shared/maps/" + name;
        EXPECT_TRUE(fs::exists(p)) << "shared map missing: " << p;
        return p;
    }

    /** Fresh scratch folder under the build tree. */
    std::string tmpPath(const std::string &name)
    {
        const fs::path dir = fs::path(OMPL_SCOPE_BINARY_DIR) / "test_tmp" / "world_loaders";
        fs::create_directories(dir);
        return (dir / name).string();
    }

    void writeFile(const std::string &path, const std::string &bytes)
    {
        std::ofstream(path, std::ios::binary).write(bytes.data(), (std::streamsize)bytes.size());
    }

    std::string readFile(const std::string &path)
    {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }

    template <typename T>
    void put(std::string &s, T v)
    {
        s.append(reinterpret_cast<const char *>(&v), sizeof(T));  // the test host is little-endian
    }

    /** Expects fn to throw an InputError whose message names the file. */
    template <typename F>
    void expectInputError(const std::string &path, F fn, const std::string &fragment = "")
    {
        try
        {
            fn();
            ADD_FAILURE() << "no InputError for " << path;
        }
        catch (const InputError &e)
        {
            const std::string what = e.what();
            EXPECT_NE(what.find(fs::path(path).filename().string()), std::string::npos) << what;
            EXPECT_NE(what.find(fragment), std::string::npos) << what << " (wanted '" << fragment << "')";
        }
    }

    Eigen::Vector3d lo(const std::vector<Eigen::Vector3d> &v)
    {
        Eigen::Vector3d m = Eigen::Vector3d::Constant(1e300);
        for (const auto &p : v)
            m = m.cwiseMin(p);
        return m;
    }
    Eigen::Vector3d hi(const std::vector<Eigen::Vector3d> &v)
    {
        Eigen::Vector3d m = Eigen::Vector3d::Constant(-1e300);
        for (const auto &p : v)
            m = m.cwiseMax(p);
        return m;
    }
}  // namespace

TEST(Loaders, SharedMapsLoad)
{
    EXPECT_EQ(loadStl(mapPath("complex_office.stl")).triangles.size(), 572u);
    EXPECT_EQ(loadStl(mapPath("octa_maze.stl")).triangles.size(), 1478u);
    EXPECT_EQ(loadPcd(mapPath("darpa_tunnel.pcd")).size(), 118200u);
}

TEST(Loaders, EpeeTransformPutsScenesZUp)
{
    struct Case
    {
        const char *stem;
        double half;  // README: x, y span +-half after the transform
    };
    for (const Case &c : {Case{"complex_office", 15.5}, Case{"octa_maze", 17.5}})
    {
        const TriangleMesh mesh = loadStl(mapPath(std::string(c.stem) + ".stl"));
        const SceneTransform tf = loadEpeeTransform(mapPath(std::string(c.stem) + ".yaml"));
        std::vector<Eigen::Vector3d> w;
        for (const auto &v : mesh.vertices)
            w.push_back(tf.toWorld(v));
        const Eigen::Vector3d a = lo(w), b = hi(w);
        SCOPED_TRACE(c.stem);
        EXPECT_NEAR(a.z(), -0.5, 0.02);  // the floor slab -0.5 .. 0
        EXPECT_NEAR(b.z(), 3.0, 0.02);   // walls up to 3 m
        for (int i = 0; i < 2; ++i)
        {
            EXPECT_NEAR(a[i], -c.half, 0.05);
            EXPECT_NEAR(b[i], c.half, 0.05);
        }
        // Horizontal faces: the slab bottom (z = -0.5) covers the whole plan; the floor top
        // (z = 0) covers it except the wall footprints, which reappear as the wall tops (z = 3).
        double bottom = 0.0, top = 0.0, walls = 0.0;
        for (const auto &t : mesh.triangles)
        {
            const Eigen::Vector3d p = w[t[0]], q = w[t[1]], r = w[t[2]];
            const double z = p.z(), area = 0.5 * (q - p).cross(r - p).norm();
            if (std::abs(q.z() - z) > 1e-6 || std::abs(r.z() - z) > 1e-6)
                continue;
            if (std::abs(z + 0.5) < 1e-3)
                bottom += area;
            else if (std::abs(z) < 1e-3)
                top += area;
            else if (std::abs(z - 3.0) < 1e-3)
                walls += area;
        }
        const double plan = 4 * c.half * c.half;
        EXPECT_NEAR(bottom, plan, 1e-3 * plan);
        EXPECT_GT(top, 0.8 * plan);
        EXPECT_NEAR(top + walls, plan, 0.03 * plan);  // octa_maze also has a 0.2 m step
    }
    const SceneTransform id = loadEpeeTransform(mapPath("darpa_tunnel.yaml"));
    EXPECT_TRUE(id.T_m_w.isIdentity());
    EXPECT_EQ(id.scale, 1.0);
}

TEST(Loaders, AsciiStl)
{
    const std::string p = tmpPath("two.stl");
    writeFile(p,
              "solid two\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
              "   vertex 1 1 0\n  endloop\n endfacet\n"
              " FACET NORMAL nan nan nan\n  outer loop\n   vertex 0 0 0\n   vertex 1 1 0\n"
              "   vertex 0 1 0.5e0\n  endloop\n endfacet\nendsolid two\n");
    const TriangleMesh m = loadStl(p);
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.vertices.size(), 4u);  // shared corners merged
    EXPECT_TRUE(m.vertices[m.triangles[1][2]].isApprox(Eigen::Vector3d(0, 1, 0.5)));
}

TEST(Loaders, BinaryStlWithSolidHeader)
{
    std::string s = "solid looks_like_ascii";
    s.resize(80, ' ');
    put<std::uint32_t>(s, 1);
    for (float f : {0.f, 0.f, 1.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f, 8.f, -9.5f})
        put(s, f);
    put<std::uint16_t>(s, 0);
    const std::string p = tmpPath("solid_header.stl");
    writeFile(p, s);
    const TriangleMesh m = loadStl(p);
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_TRUE(m.vertices[m.triangles[0][2]].isApprox(Eigen::Vector3d(7, 8, -9.5)));
}

TEST(Loaders, BadStl)
{
    const std::string office = readFile(mapPath("complex_office.stl"));
    ASSERT_GT(office.size(), 1000u);
    const std::string trunc = tmpPath("truncated.stl");
    writeFile(trunc, office.substr(0, office.size() - 7));
    expectInputError(
        trunc, [&] { loadStl(trunc); }, "truncated");

    std::string nan = office;
    const float q = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&nan[84 + 50 * 3 + 12 + 4], &q, 4);
    const std::string nanPath = tmpPath("nan.stl");
    writeFile(nanPath, nan);
    expectInputError(
        nanPath, [&] { loadStl(nanPath); }, "triangle 3");

    std::string empty = office.substr(0, 84);
    std::memset(&empty[80], 0, 4);
    const std::string emptyPath = tmpPath("empty.stl");
    writeFile(emptyPath, empty);
    expectInputError(
        emptyPath, [&] { loadStl(emptyPath); }, "no triangles");

    const std::string tok = tmpPath("badtoken.stl");
    writeFile(tok, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 zero\n");
    expectInputError(
        tok, [&] { loadStl(tok); }, "line 5");
    const std::string inf = tmpPath("inf.stl");
    writeFile(inf, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 inf\n");
    expectInputError(
        inf, [&] { loadStl(inf); }, "NaN or infinite");
    const std::string unterminated = tmpPath("unterminated.stl");
    writeFile(unterminated, "solid x\n");
    expectInputError(
        unterminated, [&] { loadStl(unterminated); }, "end of file");
    const std::string junk = tmpPath("junk.stl");
    writeFile(junk, "hello world\n");
    expectInputError(
        junk, [&] { loadStl(junk); }, "not an STL");
    const std::string missing = tmpPath("does_not_exist.stl");
    expectInputError(
        missing, [&] { loadStl(missing); }, "cannot open");
}

namespace
{
    const char *kPcdHead = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
}

TEST(Loaders, BinaryPcdSkipsOtherFields)
{
    // Fields around x y z of every size, one with COUNT 3, to check the record layout.
    std::string s = std::string(kPcdHead) +
                    "FIELDS intensity x normal y ring z\nSIZE 1 4 4 4 2 4\nTYPE U F F F U F\nCOUNT 1 1 3 1 1 1\n"
                    "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
    for (int i = 0; i < 2; ++i)
    {
        put<std::uint8_t>(s, 7);
        put<float>(s, 1.5f + i);
        for (int k = 0; k < 3; ++k)
            put<float>(s, std::numeric_limits<float>::quiet_NaN());  // NaN outside x y z is fine
        put<float>(s, -2.25f);
        put<std::uint16_t>(s, 3);
        put<float>(s, 0.1f * (i + 1));
    }
    const std::string p = tmpPath("cloud_binary.pcd");
    writeFile(p, s);
    const auto pts = loadPcd(p);
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[1], Eigen::Vector3d(2.5, -2.25, (double)0.2f));

    const std::string a = tmpPath("cloud_ascii.pcd");
    writeFile(a, std::string(kPcdHead) +
                     "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nWIDTH 2\nHEIGHT 1\n"
                     "POINTS 2\nDATA ascii\n1 2 3 99\n\n4.5 5 6e-1 nan\n");
    const auto ap = loadPcd(a);
    ASSERT_EQ(ap.size(), 2u);
    EXPECT_EQ(ap[1], Eigen::Vector3d(4.5, 5, (double)0.6f));
}

TEST(Loaders, BadPcd)
{
    const std::string head = std::string(kPcdHead) + "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
    struct Case
    {
        const char *name, *body, *fragment;
    };
    const Case cases[] = {
        {"nan.pcd", "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 nan 6\n", "y is not a finite"},
        {"short.pcd", "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n", "data ends after 2"},
        {"shortline.pcd", "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5\n", "line 12"},
        {"mismatch.pcd", "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n", "POINTS"},
        {"shortbin.pcd", "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n0123456789", "binary data holds 10 bytes"},
        {"compressed.pcd", "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n", "binary_compressed"},
        {"nodata.pcd", "WIDTH 1\nHEIGHT 1\nPOINTS 1\n", "DATA"},
        {"badkey.pcd", "WIDTH 1\nHEIGHT 1\nPOINTS 1\nCOLOUR blue\nDATA ascii\n1 2 3\n", "unknown PCD header keyword"},
    };
    for (const Case &c : cases)
    {
        const std::string p = tmpPath(c.name);
        writeFile(p, head + c.body);
        expectInputError(
            p, [&] { loadPcd(p); }, c.fragment);
    }
    const std::string noz = tmpPath("noz.pcd");
    writeFile(noz, std::string(kPcdHead) + "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n");
    expectInputError(
        noz, [&] { loadPcd(noz); }, "no 'z' field");
    const std::string dbl = tmpPath("double.pcd");
    writeFile(dbl,
              std::string(kPcdHead) + "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
    expectInputError(
        dbl, [&] { loadPcd(dbl); }, "SIZE 4");
    const std::string stl = mapPath("complex_office.stl");  // wrong header: not a PCD at all
    expectInputError(stl, [&] { loadPcd(stl); });
    const std::string missing = tmpPath("missing.pcd");
    expectInputError(
        missing, [&] { loadPcd(missing); }, "cannot open");
}

TEST(Loaders, EpeeTransformErrors)
{
    const std::string bad = tmpPath("bad_tf.yaml");
    writeFile(bad, "map_config:\n  T_m_w:\n  - [1, 0, 0]\n  - [0, 1, 0, 0]\n");
    expectInputError(
        bad, [&] { loadEpeeTransform(bad); }, "map_config.T_m_w");
    const std::string skew = tmpPath("skew_tf.yaml");
    writeFile(skew, "map_config:\n  T_m_w: [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n");
    expectInputError(
        skew, [&] { loadEpeeTransform(skew); }, "rotation");
    const std::string scale = tmpPath("bad_scale.yaml");
    writeFile(scale, "map_config:\n  scale: big\n");
    expectInputError(
        scale, [&] { loadEpeeTransform(scale); }, "map_config.scale");
    const std::string nocfg = tmpPath("no_cfg.yaml");
    writeFile(nocfg, "other: 1\n");
    expectInputError(
        nocfg, [&] { loadEpeeTransform(nocfg); }, "map_config");
    const std::string syntax = tmpPath("syntax.yaml");
    writeFile(syntax, "map_config: [unclosed\n");
    expectInputError(
        syntax, [&] { loadEpeeTransform(syntax); }, "invalid YAML");

    SceneTransform tf;  // p_world = R^T (scale p_mesh - t)
    tf.T_m_w << 0, -1, 0, 15.5, 0, 0, 1, 0.5, -1, 0, 0, 15.5, 0, 0, 0, 1;
    tf.scale = 2.0;
    const Eigen::Vector3d w(1, 2, 3);
    const Eigen::Vector3d m = (tf.T_m_w.topLeftCorner<3, 3>() * w + tf.T_m_w.topRightCorner<3, 1>()) / 2.0;
    EXPECT_TRUE(tf.toWorld(m).isApprox(w));
}

TEST(Loaders, Octomap)
{
    octomap::OcTree tree(0.2);
    tree.updateNode(octomap::point3d(1.0f, 2.0f, 3.0f), true);
    const std::string bt = tmpPath("tree.bt"), ot = tmpPath("tree.ot"), color = tmpPath("color.ot");
    ASSERT_TRUE(tree.writeBinary(bt));
    ASSERT_TRUE(tree.write(ot));
    for (const std::string &p : {bt, ot})
    {
        const auto t = loadOctomap(p);
        ASSERT_TRUE(t);
        EXPECT_DOUBLE_EQ(t->getResolution(), 0.2);
        const auto *n = t->search(1.0, 2.0, 3.0);
        ASSERT_NE(n, nullptr);
        EXPECT_TRUE(t->isNodeOccupied(n));
    }
    octomap::ColorOcTree ctree(0.1);
    ctree.updateNode(octomap::point3d(0, 0, 0), true);
    ASSERT_TRUE(ctree.write(color));
    expectInputError(
        color, [&] { loadOctomap(color); }, "expected OcTree");
    const std::string junk = tmpPath("junk.bt");
    writeFile(junk, "not an octree");
    expectInputError(junk, [&] { loadOctomap(junk); });
    const std::string missing = tmpPath("missing.ot");
    expectInputError(
        missing, [&] { loadOctomap(missing); }, "cannot open");
}
