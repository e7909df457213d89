/* ompl_scope: implicit unknown-region analysis (paper III-B, Algorithm 1). */
#pragma once

#include "ompl_scope/regions/Probes.h"

#include <cstdint>
#include <functional>
#include <map>
#include <vector>

namespace ompl_scope
{
    /** \brief Settings (the paper's D_prox, N_thr, T_size, alpha, beta; probes: d_init, D_max). */
    struct RegionConfig
    {
        /** \brief Nodes join only when d_skel between them is below this (m). */
        double D_prox{6.0};
        /** \brief ... and at least this many of their probes intersect. */
        int N_thr{2};
        /** \brief Regions with more nodes are split by k-means. */
        int T_size{8};
        /** \brief Weight of the external connections in S_iso. */
        double alpha{0.5};
        /** \brief Weight of the average unknown depth in S_iso (1/m). */
        double beta{0.1};
        /** \brief Probe settings. */
        ProbeConfig probe;
    };

    /** \brief One activated node as the analysis sees it. */
    struct RegionInput
    {
        /** \brief Skeleton node id (non-negative). */
        int node{-1};
        /** \brief Centroid of its frontier (probe origin, k-means point). */
        Eigen::Vector3d centroid{0, 0, 0};
        /** \brief Its probes. */
        std::vector<Probe> probes;
        /** \brief True when the probes were recast in this iteration (cached pair counts of a node
            whose probes did not change are reused). */
        bool fresh{true};
    };

    /** \brief What analyzeRegions keeps between calls: the node ids of its input and C_ij of every
        pair whose probe boxes overlapped, keyed by the node-id pair. A pair of nodes that are not
        fresh and were in the last input keeps both its overlap and its C_ij, so only the pairs of
        fresh nodes are looked for and counted again. */
    struct IntersectionCache
    {
        /** \brief Node ids of the last input, ascending. */
        std::vector<int> nodes;
        /** \brief 2-D box (min x, min y, max x, max y) of the valid probes of each of nodes. */
        std::vector<Eigen::Vector4d> boxes;
        /** \brief (node-id pair key, C_ij) of its overlapping pairs, ascending by key. */
        std::vector<std::pair<std::uint64_t, int>> pairs;
        /** \brief True when nothing is kept. */
        bool empty() const { return nodes.empty() && pairs.empty(); }
        /** \brief Forgets everything. */
        void clear()
        {
            nodes.clear();
            boxes.clear();
            pairs.clear();
        }
    };

    /** \brief One region. */
    struct Region
    {
        /** \brief Skeleton node ids, ascending. */
        std::vector<int> nodes;
        /** \brief N_ext: node pairs (one inside, one outside) whose probes intersect. */
        int n_ext{0};
        /** \brief ||D_avg||_2: norm of the per-direction mean depths of the valid probes (m). */
        double d_avg{0.0};
        /** \brief Isolation score. */
        double s_iso{0.0};
    };

    /** \brief Output of Algorithm 1. */
    struct RegionResult
    {
        /** \brief Regions. */
        std::vector<Region> regions;
        /** \brief Region index per skeleton node id (absent: not activated). */
        std::map<int, int> regionOf;
    };

    /** \brief Union-find with path halving and union by size. */
    class UnionFind
    {
    public:
        /** \brief n singletons. */
        explicit UnionFind(int n);
        /** \brief Root of x. */
        int find(int x);
        /** \brief Joins the sets of a and b. */
        void unite(int a, int b);

    private:
        std::vector<int> parent_, size_;
    };

    /** \brief S_iso = 1 / (1 + alpha N_ext + beta ||D_avg||). */
    inline double isolationScore(double alpha, double beta, int nExt, double dAvgNorm)
    {
        return 1.0 / (1.0 + alpha * nExt + beta * dAvgNorm);
    }

    /** \brief Deterministic k-means (farthest-point seeding from point 0, Lloyd iterations):
        cluster label per point. */
    std::vector<int> kMeans(const std::vector<Eigen::Vector3d> &points, int k, int iterations = 10);

    /** \brief Algorithm 1 on the activated nodes: C_ij, strong connections (C_ij >= N_thr and
        dskel(i, j) < D_prox), union-find, k-means of regions larger than T_size, S_iso. dskel(a, b)
        takes skeleton node ids. Pairs whose probes cannot meet (centroids farther apart than
        2 (d_init + D_max)) are skipped. With a cache, the pairs of two nodes that are not fresh
        and were in the cache's input are taken from it (their probes, hence their boxes and C_ij,
        are the same): the result equals an analysis without the cache. */
    RegionResult analyzeRegions(const std::vector<RegionInput> &inputs, const std::function<double(int, int)> &dskel,
                                const RegionConfig &config, IntersectionCache *cache = nullptr);
}  // namespace ompl_scope
