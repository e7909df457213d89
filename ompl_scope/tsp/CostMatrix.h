/* ompl_scope: dense travel-cost matrix shared by every TSP-stage solver. */
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace ompl_scope
{
    namespace tsp
    {
        /** \brief Dense n x n matrix of travel costs, row-major; entry (i,j) is the cost of going
            from node i to node j. Diagonal entries are never read by the solvers. */
        class CostMatrix
        {
        public:
            /** \brief Empty (0 x 0) matrix. */
            CostMatrix() = default;

            /** \brief n x n matrix with every entry set to fill. */
            explicit CostMatrix(int n, double fill = 0.0);

            /** \brief n x n matrix from row-major data; throws InputError if data.size() != n*n. */
            CostMatrix(int n, std::vector<double> data);

            /** \brief Symmetric matrix of Euclidean distances between 2-D points. */
            static CostMatrix euclidean(const std::vector<std::array<double, 2>> &points);

            /** \brief Number of nodes. */
            int size() const { return n_; }

            /** \brief Cost from i to j (no bounds check: hot path of every solver). */
            double operator()(int i, int j) const { return data_[(std::size_t)i * n_ + j]; }

            /** \brief Mutable cost from i to j. */
            double &operator()(int i, int j) { return data_[(std::size_t)i * n_ + j]; }

            /** \brief True when |c(i,j) - c(j,i)| <= tol for all i != j. */
            bool isSymmetric(double tol = 1e-9) const;

            /** \brief Row-major entries. */
            const std::vector<double> &data() const { return data_; }

        private:
            int n_{0};
            std::vector<double> data_;
        };

        /** \brief Cost of visiting order in sequence; closed adds the edge back to order.front(). */
        double sequenceCost(const CostMatrix &costs, const std::vector<int> &order, bool closed);
    }  // namespace tsp
}  // namespace ompl_scope
