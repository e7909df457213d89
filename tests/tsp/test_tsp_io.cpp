/* TSPLIB reader and the ompl_scope_tsp executable. */
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ompl_scope/tsp/Solver.h"
#include "ompl_scope/tsp/Tsplib.h"
#include "ompl_scope/util/Error.h"

using namespace ompl_scope::tsp;
namespace fs = std::filesystem;

namespace
{
    /** Per-process scratch directory, removed at the end. */
    class TsplibTest : public ::testing::Test
    {
    protected:
        void SetUp() override
        {
            dir_ = fs::temp_directory_path() / ("ompl_scope_tsp_test_" + std::to_string(::getpid()));
            fs::create_directories(dir_);
        }
        void TearDown() override { fs::remove_all(dir_); }
        std::string write(const std::string &name, const std::string &text)
        {
            const std::string path = (dir_ / name).string();
            std::ofstream(path) << text;
            return path;
        }
        /** Runs the executable; returns its exit status and fills out/err. */
        int run(const std::string &args, std::string &out, std::string &err)
        {
            const std::string o = (dir_ / "stdout").string(), e = (dir_ / "stderr").string();
            const std::string cmd =
                std::string(OMPL_SCOPE_BINARY_DIR "/bin/ompl_scope_tsp ") + args + " >" + o + " 2>" + e;
            const int status = std::system(cmd.c_str());
            std::stringstream so, se;
            so << std::ifstream(o).rdbuf();
            se << std::ifstream(e).rdbuf();
            out = so.str(), err = se.str();
            return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        }
        fs::path dir_;
    };

    // Unit square plus a far point; nint rounding: sqrt(2) -> 1, 3-4-5 -> 5.
    const char *kEuc =
        "NAME : square5\nCOMMENT : test\nTYPE : TSP\nDIMENSION : 5\nEDGE_WEIGHT_TYPE : EUC_2D\n"
        "NODE_COORD_SECTION\n1 0 0\n2 0 10\n3 10 10\n4 10 0\n5 3 4\nEOF\n";
    const char *kAtsp =
        "NAME: tiny\nTYPE: ATSP\nDIMENSION: 4\nEDGE_WEIGHT_TYPE: EXPLICIT\n"
        "EDGE_WEIGHT_FORMAT: FULL_MATRIX\nEDGE_WEIGHT_SECTION\n"
        "9999 1 9 9\n9 9999 1 9\n9 9 9999 1\n1 9 9 9999\nEOF\n";

    void expectInputError(const std::string &path, const std::string &field, const std::string &text)
    {
        try
        {
            readTsplib(path);
            ADD_FAILURE() << "no InputError for " << path;
        }
        catch (const ompl_scope::InputError &e)
        {
            EXPECT_EQ(e.file(), path);
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
            EXPECT_EQ(e.field(), field) << e.what();
            EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
        }
    }
}  // namespace

TEST_F(TsplibTest, Euc2dUsesNintRounding)
{
    const TsplibInstance inst = readTsplib(write("a.tsp", kEuc));
    EXPECT_EQ(inst.name, "square5");
    EXPECT_EQ(inst.type, "TSP");
    ASSERT_EQ(inst.costs.size(), 5);
    EXPECT_EQ(inst.costs(0, 2), 14.0);  // 14.142 -> 14
    EXPECT_EQ(inst.costs(0, 4), 5.0);
    EXPECT_EQ(inst.costs(2, 4), 9.0);  // sqrt(49+36) = 9.22 -> 9
    EXPECT_EQ(inst.costs(1, 4), 7.0);  // sqrt(9+36) = 6.708 -> 7
    EXPECT_TRUE(inst.costs.isSymmetric(0.0));
}

TEST_F(TsplibTest, ExplicitFormats)
{
    const TsplibInstance a = readTsplib(write("a.atsp", kAtsp));
    EXPECT_EQ(a.type, "ATSP");
    EXPECT_EQ(a.costs(0, 1), 1.0);
    EXPECT_EQ(a.costs(1, 0), 9.0);
    EXPECT_EQ(a.costs(0, 0), 0.0);
    EXPECT_DOUBLE_EQ(solveTour(a.costs).cost, 4.0);
    const std::string head = "TYPE: TSP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EXPLICIT\n";
    const TsplibInstance up =
        readTsplib(write("u.tsp", head + "EDGE_WEIGHT_FORMAT: UPPER_ROW\nEDGE_WEIGHT_SECTION\n1 2\n3\n"));
    const TsplibInstance lo = readTsplib(
        write("l.tsp", head + "EDGE_WEIGHT_FORMAT: LOWER_DIAG_ROW\nEDGE_WEIGHT_SECTION\n0 1 0\n2 3 0\nEOF\n"));
    const TsplibInstance full =
        readTsplib(write("f.tsp", head + "EDGE_WEIGHT_FORMAT: FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 1 2 1 0 3 2 3 0\n"));
    for (const TsplibInstance *t : {&up, &lo, &full})
    {
        EXPECT_EQ(t->costs(0, 1), 1.0);
        EXPECT_EQ(t->costs(2, 0), 2.0);
        EXPECT_EQ(t->costs(1, 2), 3.0);
    }
}

TEST_F(TsplibTest, BadFilesThrowInputErrorNamingTheFile)
{
    const std::string base = "TYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n";
    expectInputError((dir_ / "missing.tsp").string(), "file", "cannot open");
    expectInputError(write("b1.tsp", "TYPE : TSP\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n"), "DIMENSION",
                     "missing");
    expectInputError(write("b2.tsp", "TYPE : TSP\nDIMENSION : -4\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n"),
                     "DIMENSION", "expected an integer");
    expectInputError(write("b3.tsp", base + "NODE_COORD_SECTION\n1 0 0\n2 x 1\n3 1 1\n"), "line 6",
                     "expected an x coordinate, got 'x'");
    expectInputError(write("b4.tsp", base + "NODE_COORD_SECTION\n1 0 0\n2 1 1\n"), "line 6", "unexpected end of file");
    expectInputError(write("b5.tsp", base + "NODE_COORD_SECTION\n1 0 0\n1 1 1\n3 1 1\n"), "line 6", "new node id");
    expectInputError(write("b6.tsp", "TYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n"),
                     "TYPE", "expected TSP or ATSP");
    expectInputError(write("b7.tsp", "TYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : GEO\nNODE_COORD_SECTION\n"),
                     "EDGE_WEIGHT_TYPE", "EUC_2D");
    expectInputError(write("b8.tsp", base + "this is not tsplib\n"), "line 4", "KEYWORD");
    expectInputError(write("b9.tsp", base + "EOF\n"), "NODE_COORD_SECTION", "missing");
    expectInputError(write("b10.tsp", base + "NODE_COORD_SECTION\n1 0 0 7\n"), "line 5", "end of record");
    expectInputError(write("b11.tsp",
                           "TYPE: TSP\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\n"
                           "EDGE_WEIGHT_SECTION\n0 1\n2 0\n"),
                     "EDGE_WEIGHT_SECTION", "not symmetric");
    expectInputError(write("b12.tsp",
                           "TYPE: ATSP\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: UPPER_ROW\n"
                           "EDGE_WEIGHT_SECTION\n1\n"),
                     "EDGE_WEIGHT_FORMAT", "FULL_MATRIX");
}

TEST_F(TsplibTest, ExecutablePrintsCostAndTour)
{
    const std::string path = write("a.tsp", kEuc);
    std::string out, err;
    ASSERT_EQ(run(path, out, err), 0) << err;
    std::istringstream lines(out);
    double cost = 0;
    lines >> cost;
    EXPECT_DOUBLE_EQ(cost, solveTour(readTsplib(path).costs).cost);
    std::vector<int> tour;
    for (int v; lines >> v;)
        tour.push_back(v);
    ASSERT_EQ(tour.size(), 5u);
    EXPECT_EQ(tour[0], 1);
    std::sort(tour.begin(), tour.end());
    EXPECT_EQ(tour, (std::vector<int>{1, 2, 3, 4, 5}));
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2);

    ASSERT_EQ(run(path + " --open-from 5 --seed 7", out, err), 0) << err;
    std::istringstream open(out);
    open >> cost;
    EXPECT_DOUBLE_EQ(cost, solveOpenPath(readTsplib(path).costs, 4).cost);
    int first = 0;
    open >> first;
    EXPECT_EQ(first, 5);

    ASSERT_EQ(run(write("b.atsp", kAtsp), out, err), 0) << err;
    EXPECT_EQ(out, "4\n1 2 3 4\n");
}

TEST_F(TsplibTest, ExecutableRejectsBadInputWithStatus2)
{
    const std::string good = write("a.tsp", kEuc);
    const std::string bad =
        write("bad.tsp", "TYPE : TSP\nDIMENSION : 2\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 q 0\n");
    std::string out, err;
    EXPECT_EQ(run(bad, out, err), 2);
    EXPECT_EQ(err, "ompl_scope_tsp: " + bad + ": line 6: expected an x coordinate, got 'q'\n");
    EXPECT_TRUE(out.empty());
    EXPECT_EQ(run(good + " --open-from 6", out, err), 2);
    EXPECT_EQ(err.rfind("ompl_scope_tsp: " + good + ": --open-from: ", 0), 0u) << err;
    EXPECT_EQ(run(good + " --seed abc", out, err), 2);
    EXPECT_NE(err.find("--seed"), std::string::npos);
    EXPECT_EQ(run(good + " --frobnicate", out, err), 2);
    EXPECT_EQ(run("", out, err), 2);
    EXPECT_NE(err.find("usage"), std::string::npos);
    EXPECT_EQ(run((dir_ / "nope.tsp").string(), out, err), 2);
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
}
