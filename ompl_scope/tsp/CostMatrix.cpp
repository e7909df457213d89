#include "ompl_scope/tsp/CostMatrix.h"

#include <cmath>
#include <string>

#include "ompl_scope/util/Error.h"

namespace ompl_scope
{
    namespace tsp
    {
        CostMatrix::CostMatrix(int n, double fill)
        {
            if (n < 0)
                throw InputError("<api>", "CostMatrix", "size must be >= 0, got " + std::to_string(n));
            n_ = n;
            data_.assign((std::size_t)n * n, fill);
        }

        CostMatrix::CostMatrix(int n, std::vector<double> data)
        {
            if (n < 0 || data.size() != (std::size_t)n * n)
                throw InputError("<api>", "CostMatrix",
                                 "expected " + std::to_string(n) + "x" + std::to_string(n) + " entries, got " +
                                     std::to_string(data.size()));
            n_ = n;
            data_ = std::move(data);
        }

        CostMatrix CostMatrix::euclidean(const std::vector<std::array<double, 2>> &points)
        {
            const int n = (int)points.size();
            CostMatrix m(n);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j)
                    m(i, j) = std::hypot(points[i][0] - points[j][0], points[i][1] - points[j][1]);
            return m;
        }

        bool CostMatrix::isSymmetric(double tol) const
        {
            for (int i = 0; i < n_; ++i)
                for (int j = i + 1; j < n_; ++j)
                    if (!(std::abs((*this)(i, j) - (*this)(j, i)) <= tol))
                        return false;
            return true;
        }

        double sequenceCost(const CostMatrix &costs, const std::vector<int> &order, bool closed)
        {
            double sum = 0.0;
            for (std::size_t k = 1; k < order.size(); ++k)
                sum += costs(order[k - 1], order[k]);
            if (closed && order.size() > 1)
                sum += costs(order.back(), order.front());
            return sum;
        }
    }  // namespace tsp
}  // namespace ompl_scope
