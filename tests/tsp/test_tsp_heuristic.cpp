/* Heuristic quality against Held-Karp, determinism and speed of the TSP stage. */
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include "ompl_scope/tsp/Solver.h"

using namespace ompl_scope::tsp;

namespace
{
    CostMatrix randomEuclidean(int n, std::mt19937 &gen)
    {
        std::uniform_real_distribution<double> u(0.0, 100.0);
        std::vector<std::array<double, 2>> pts(n);
        for (auto &p : pts)
            p = {u(gen), u(gen)};
        return CostMatrix::euclidean(pts);
    }

    /** Asymmetric but roughly metric: Euclidean distance plus a random one-way surcharge, as
        when travel time depends on direction (climbing, wind). */
    CostMatrix randomAsymmetric(int n, std::mt19937 &gen)
    {
        CostMatrix m = randomEuclidean(n, gen);
        std::uniform_real_distribution<double> u(0.0, 40.0);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                if (i != j)
                    m(i, j) += u(gen);
        return m;
    }

    /** Uniform random integer arcs: no metric structure at all (the hard case for local search). */
    CostMatrix randomArcs(int n, std::mt19937 &gen)
    {
        std::uniform_int_distribution<int> u(1, 1000);
        CostMatrix m(n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                m(i, j) = i == j ? 0 : u(gen);
        return m;
    }

    bool isPermutation(std::vector<int> order, int n)
    {
        std::sort(order.begin(), order.end());
        for (int k = 0; k < (int)order.size(); ++k)
            if (order[k] != k)
                return false;
        return (int)order.size() == n;
    }

    struct GapStats
    {
        double sum{0}, worst{0};
        int count{0}, optimal{0};
        void add(double heuristic, double exact)
        {
            const double gap = (heuristic - exact) / exact;
            sum += gap, worst = std::max(worst, gap), ++count;
            optimal += gap < 1e-9;
        }
        double mean() const { return sum / count; }
    };

    void report(const char *what, const GapStats &s)
    {
        std::printf("[ gaps     ] %-24s instances %3d  optimal %3d  mean %.4f%%  worst %.4f%%\n", what, s.count,
                    s.optimal, 100 * s.mean(), 100 * s.worst);
        EXPECT_LE(s.mean(), 0.005) << what;
        EXPECT_LE(s.worst, 0.03) << what;
    }
}  // namespace

TEST(Heuristic, GapToOptimumOver200Instances)
{
    SolverOptions heuristic;
    heuristic.exactLimit = 0;  // force local search even though Held-Karp would apply
    std::mt19937 gen(2024);
    GapStats euclid, asym, arcs, open;
    for (int i = 0; i < 200; ++i)
    {
        const int n = 5 + i % 9;  // 5..13
        const CostMatrix c = i % 2 == 0 ? randomEuclidean(n, gen) : randomAsymmetric(n, gen);
        const Tour exact = solveTour(c), h = solveTour(c, heuristic);
        ASSERT_TRUE(exact.optimal);
        ASSERT_TRUE(isPermutation(h.order, n));
        ASSERT_EQ(h.order[0], 0);
        ASSERT_NEAR(h.cost, sequenceCost(c, h.order, true), 1e-9);
        (i % 2 == 0 ? euclid : asym).add(h.cost, exact.cost);
        // The open-path encoding yields ATSP instances even from symmetric costs.
        const int start = i % n;
        open.add(solveOpenPath(c, start, heuristic).cost, solveOpenPath(c, start).cost);
        const CostMatrix r = randomArcs(n, gen);
        arcs.add(solveTour(r, heuristic).cost, solveTour(r).cost);
    }
    report("euclidean", euclid);
    report("asymmetric (metric+)", asym);
    report("open path", open);
    report("random arcs", arcs);
}

TEST(Heuristic, DeterministicForSeed)
{
    std::mt19937 gen(99);
    for (const CostMatrix &c : {randomEuclidean(80, gen), randomAsymmetric(80, gen), randomArcs(80, gen)})
    {
        SolverOptions a;
        const Tour t1 = solveTour(c, a), t2 = solveTour(c, a);
        EXPECT_EQ(t1.order, t2.order);
        EXPECT_EQ(t1.cost, t2.cost);
        a.seed = 12345;
        const Tour t3 = solveTour(c, a);
        EXPECT_TRUE(isPermutation(t3.order, 80));
        EXPECT_EQ(t3.order, solveTour(c, a).order);
    }
}

TEST(Heuristic, ValidAtN200)
{
    // Its speed is benchmarks/micro/bench_tsp.cpp's.
    std::mt19937 gen(1);
    for (const CostMatrix &c : {randomEuclidean(200, gen), randomAsymmetric(200, gen)})
    {
        const Tour t = solveTour(c);
        EXPECT_TRUE(isPermutation(t.order, 200));
        EXPECT_NEAR(t.cost, sequenceCost(c, t.order, true), 1e-6);
    }
}

TEST(Heuristic, TimeLimitIsHonoured)
{
    std::mt19937 gen(4);
    const CostMatrix c = randomEuclidean(400, gen);
    SolverOptions o;
    o.restarts = 1000;
    o.timeLimit = 0.05;
    const auto t0 = std::chrono::steady_clock::now();
    const Tour t = solveTour(c, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(isPermutation(t.order, 400));
    EXPECT_LT(s, 1.0);
}
