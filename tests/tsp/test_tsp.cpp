/* Exact solvers, the open-path encoding and sequential ordering against brute force. */
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include "ompl_scope/tsp/Exact.h"
#include "ompl_scope/tsp/SequentialOrdering.h"
#include "ompl_scope/tsp/Solver.h"
#include "ompl_scope/util/Error.h"

using namespace ompl_scope::tsp;
using Pairs = std::vector<std::pair<int, int>>;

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

    CostMatrix randomAsymmetric(int n, std::mt19937 &gen)
    {
        std::uniform_int_distribution<int> u(1, 100);
        CostMatrix m(n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                m(i, j) = i == j ? 0 : u(gen);
        return m;
    }

    /** Random acyclic precedences consistent with a random ranking that puts start first. */
    Pairs randomPrecedence(int n, int start, int count, std::mt19937 &gen)
    {
        std::vector<int> rank(n);
        std::iota(rank.begin(), rank.end(), 0);
        std::shuffle(rank.begin(), rank.end(), gen);
        Pairs pairs;
        std::uniform_int_distribution<int> u(0, n - 1);
        while ((int)pairs.size() < count)
        {
            int a = u(gen), b = u(gen);
            if (a == b || a == start || b == start)
                continue;
            if (rank[a] > rank[b])
                std::swap(a, b);
            pairs.emplace_back(a, b);
        }
        return pairs;
    }

    /** Minimum over all orders that begin at start (closed: plus the return edge). */
    double bruteForce(const CostMatrix &c, int start, bool closed, const Pairs &prec = {})
    {
        const int n = c.size();
        std::vector<int> rest;
        for (int v = 0; v < n; ++v)
            if (v != start)
                rest.push_back(v);
        double best = std::numeric_limits<double>::infinity();
        do
        {
            std::vector<int> order{start};
            order.insert(order.end(), rest.begin(), rest.end());
            if (honoursPrecedence(order, n, start, prec))
                best = std::min(best, sequenceCost(c, order, closed));
        } while (std::next_permutation(rest.begin(), rest.end()));
        return best;
    }

    void expectPermutationFrom(const Tour &t, int n, int start)
    {
        ASSERT_EQ((int)t.order.size(), n);
        if (n > 0)
            EXPECT_EQ(t.order[0], start);
        std::vector<int> sorted = t.order;
        std::sort(sorted.begin(), sorted.end());
        for (int k = 0; k < n; ++k)
            ASSERT_EQ(sorted[k], k);
    }
}  // namespace

TEST(CostMatrix, SymmetryAndSize)
{
    CostMatrix m(3, 1.0);
    EXPECT_EQ(m.size(), 3);
    EXPECT_TRUE(m.isSymmetric());
    m(0, 2) = 5.0;
    EXPECT_FALSE(m.isSymmetric());
    EXPECT_THROW(CostMatrix(2, std::vector<double>(3)), ompl_scope::InputError);
}

TEST(HeldKarp, MatchesBruteForce)
{
    std::mt19937 gen(7);
    for (int n = 1; n <= 9; ++n)
        for (int rep = 0; rep < 6; ++rep)
        {
            const CostMatrix c = rep % 2 ? randomAsymmetric(n, gen) : randomEuclidean(n, gen);
            const Tour t = solveTour(c);
            expectPermutationFrom(t, n, 0);
            EXPECT_TRUE(t.optimal);
            EXPECT_NEAR(t.cost, sequenceCost(c, t.order, true), 1e-9);
            EXPECT_NEAR(t.cost, bruteForce(c, 0, true), 1e-9) << "n=" << n << " rep=" << rep;
        }
}

TEST(HeldKarp, AnyStartGivesSameCost)
{
    std::mt19937 gen(3);
    const CostMatrix c = randomAsymmetric(8, gen);
    const double ref = heldKarpTour(c, 0).cost;
    for (int s = 1; s < 8; ++s)
    {
        const Tour t = heldKarpTour(c, s);
        expectPermutationFrom(t, 8, s);
        EXPECT_NEAR(t.cost, ref, 1e-9);
    }
}

TEST(OpenPath, ZeroReturnEncodingMatchesBruteForce)
{
    std::mt19937 gen(11);
    for (int n = 1; n <= 9; ++n)
        for (int rep = 0; rep < 6; ++rep)
        {
            const CostMatrix c = rep % 2 ? randomAsymmetric(n, gen) : randomEuclidean(n, gen);
            const int start = (int)(gen() % n);
            const double ref = bruteForce(c, start, false);
            const Tour exact = solveOpenPath(c, start);
            expectPermutationFrom(exact, n, start);
            EXPECT_TRUE(exact.optimal);
            EXPECT_NEAR(exact.cost, sequenceCost(c, exact.order, false), 1e-9);
            EXPECT_NEAR(exact.cost, ref, 1e-9) << "n=" << n << " rep=" << rep;
            SolverOptions heuristic;
            heuristic.exactLimit = 0;
            const Tour h = solveOpenPath(c, start, heuristic);
            expectPermutationFrom(h, n, start);
            EXPECT_FALSE(h.optimal && n > 3);
            EXPECT_NEAR(h.cost, sequenceCost(c, h.order, false), 1e-9);
            EXPECT_LE(h.cost, ref * 1.03 + 1e-9) << "n=" << n << " rep=" << rep;
        }
}

TEST(OpenPath, TinyAndInvalid)
{
    CostMatrix c(2);
    c(0, 1) = 3;
    c(1, 0) = 5;
    EXPECT_EQ(solveOpenPath(c, 1).order, (std::vector<int>{1, 0}));
    EXPECT_DOUBLE_EQ(solveOpenPath(c, 1).cost, 5.0);
    EXPECT_DOUBLE_EQ(solveTour(c).cost, 8.0);
    EXPECT_TRUE(solveTour(CostMatrix()).order.empty());
    EXPECT_THROW(solveOpenPath(c, 2), ompl_scope::InputError);
    EXPECT_THROW(solveOpenPath(c, -1), ompl_scope::InputError);
}

TEST(SequentialOrdering, ExactMatchesBruteForceAndHonoursPrecedence)
{
    std::mt19937 gen(5);
    for (int n = 2; n <= 9; ++n)
        for (int rep = 0; rep < 8; ++rep)
        {
            const CostMatrix c = rep % 2 ? randomAsymmetric(n, gen) : randomEuclidean(n, gen);
            const int start = (int)(gen() % n);
            const Pairs prec = n > 2 ? randomPrecedence(n, start, (int)(gen() % (2 * n)), gen) : Pairs{};
            const double ref = bruteForce(c, start, false, prec);
            const Tour t = solveSequentialOrdering(c, start, prec);
            EXPECT_TRUE(t.optimal);
            expectPermutationFrom(t, n, start);
            EXPECT_TRUE(honoursPrecedence(t.order, n, start, prec));
            EXPECT_NEAR(t.cost, ref, 1e-9) << "n=" << n << " rep=" << rep;
            SolverOptions heuristic;
            heuristic.sopExactLimit = 0;
            const Tour h = solveSequentialOrdering(c, start, prec, heuristic);
            EXPECT_TRUE(honoursPrecedence(h.order, n, start, prec));
            EXPECT_NEAR(h.cost, sequenceCost(c, h.order, false), 1e-9);
            EXPECT_LE(h.cost, ref * 1.10 + 1e-9) << "n=" << n << " rep=" << rep;
        }
}

TEST(SequentialOrdering, WithoutPrecedenceEqualsOpenPath)
{
    std::mt19937 gen(9);
    const CostMatrix c = randomAsymmetric(12, gen);
    EXPECT_NEAR(solveSequentialOrdering(c, 4, {}).cost, solveOpenPath(c, 4).cost, 1e-9);
}

TEST(SequentialOrdering, ChainForcesOrder)
{
    std::mt19937 gen(2);
    const CostMatrix c = randomEuclidean(6, gen);
    const Pairs chain{{5, 4}, {4, 3}, {3, 2}, {2, 1}};
    EXPECT_EQ(solveSequentialOrdering(c, 0, chain).order, (std::vector<int>{0, 5, 4, 3, 2, 1}));
}

TEST(SequentialOrdering, LargeHeuristicIsFeasible)
{
    std::mt19937 gen(13);
    for (int n : {17, 30, 60})
    {
        const CostMatrix c = randomAsymmetric(n, gen);
        const Pairs prec = randomPrecedence(n, 0, 2 * n, gen);
        const Tour t = solveSequentialOrdering(c, 0, prec);
        EXPECT_FALSE(t.optimal);
        expectPermutationFrom(t, n, 0);
        EXPECT_TRUE(honoursPrecedence(t.order, n, 0, prec));
        EXPECT_NEAR(t.cost, sequenceCost(c, t.order, false), 1e-6);
    }
}

TEST(SequentialOrdering, RejectsBadPrecedence)
{
    const CostMatrix c(5, 1.0);
    EXPECT_THROW(solveSequentialOrdering(c, 0, {{1, 2}, {2, 3}, {3, 1}}), ompl_scope::InputError);
    EXPECT_THROW(solveSequentialOrdering(c, 0, {{1, 0}}), ompl_scope::InputError);
    EXPECT_THROW(solveSequentialOrdering(c, 0, {{1, 7}}), ompl_scope::InputError);
    EXPECT_THROW(solveSequentialOrdering(c, 0, {{2, 2}}), ompl_scope::InputError);
    EXPECT_THROW(solveSequentialOrdering(c, 9, {}), ompl_scope::InputError);
    try
    {
        solveSequentialOrdering(c, 0, {{1, 2}, {2, 1}});
        FAIL();
    }
    catch (const ompl_scope::InputError &e)
    {
        EXPECT_EQ(e.field(), "precedence");
        EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos);
    }
}
