// The layered-DAG shortest path of the viewpoint refinements, against every path enumerated.
#include "ompl_scope/tsp/LayeredPath.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace ompl_scope;

namespace
{
    double pathCost(const tsp::LayeredGraph &g, const std::vector<std::size_t> &pick)
    {
        double c = g.first(pick[0]);
        for (std::size_t l = 1; l < pick.size(); ++l)
            c += g.edge(l, pick[l - 1], pick[l]);
        return c + (g.end ? g.end(pick.back()) : 0.0);
    }

    // Every path by odometer order; the cheapest (the first of equal ones).
    double bruteForce(const tsp::LayeredGraph &g)
    {
        std::vector<std::size_t> pick(g.sizes.size(), 0);
        double best = std::numeric_limits<double>::infinity();
        while (true)
        {
            best = std::min(best, pathCost(g, pick));
            std::size_t l = pick.size();
            while (l > 0 && ++pick[l - 1] == g.sizes[l - 1])
                pick[--l] = 0;
            if (l == 0)
                return best;
        }
    }
}  // namespace

TEST(LayeredPath, CheapestOfEveryPathOnRandomGraphs)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    for (int trial = 0; trial < 200; ++trial)
    {
        tsp::LayeredGraph g;
        const std::size_t L = 1 + rng() % 5;
        for (std::size_t l = 0; l < L; ++l)
            g.sizes.push_back(1 + rng() % 4);
        std::vector<double> first(8), end(8), w(5 * 8 * 8);
        for (double &x : first)
            x = u(rng);
        for (double &x : end)
            x = u(rng);
        for (double &x : w)
            x = u(rng);
        g.first = [&](std::size_t j) { return first[j]; };
        g.edge = [&](std::size_t l, std::size_t i, std::size_t j) { return w[(l * 8 + i) * 8 + j]; };
        if (trial % 2)
            g.end = [&](std::size_t j) { return end[j]; };
        const std::vector<std::size_t> pick = tsp::layeredShortestPath(g);
        ASSERT_EQ(pick.size(), L);
        for (std::size_t l = 0; l < L; ++l)
            ASSERT_LT(pick[l], g.sizes[l]);
        EXPECT_NEAR(pathCost(g, pick), bruteForce(g), 1e-9) << "trial " << trial;
        // A lower bound (half the edge) prunes without changing the answer.
        g.bound = [&](std::size_t l, std::size_t i, std::size_t j) { return 0.5 * w[(l * 8 + i) * 8 + j]; };
        EXPECT_EQ(tsp::layeredShortestPath(g), pick) << "trial " << trial;
    }
}

TEST(LayeredPath, EndCostDecidesTheLastLayerAndTiesGoToTheLowerIndex)
{
    tsp::LayeredGraph g;
    g.sizes = {2, 2};
    g.first = [](std::size_t j) { return j == 0 ? 1.0 : 2.0; };
    g.edge = [](std::size_t, std::size_t i, std::size_t j) { return i == j ? 1.0 : 3.0; };
    EXPECT_EQ(tsp::layeredShortestPath(g), (std::vector<std::size_t>{0, 0}));
    // Node 1 of the last layer is cheap to end at: the path goes through it (via 1: 2 + 1 + 0).
    g.end = [](std::size_t j) { return j == 0 ? 5.0 : 0.0; };
    EXPECT_EQ(tsp::layeredShortestPath(g), (std::vector<std::size_t>{1, 1}));
    // Equal paths: the lower index.
    g.first = [](std::size_t) { return 1.0; };
    g.edge = [](std::size_t, std::size_t, std::size_t) { return 1.0; };
    g.end = nullptr;
    EXPECT_EQ(tsp::layeredShortestPath(g), (std::vector<std::size_t>{0, 0}));
    EXPECT_TRUE(tsp::layeredShortestPath(tsp::LayeredGraph{}).empty());
}
