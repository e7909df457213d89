#include "ompl_scope/tsp/TourOptimizer.h"

#include <cmath>

#include "ompl_scope/tsp/Construction.h"

namespace ompl_scope
{
    namespace tsp
    {
        TourOptimizer::TourOptimizer(const CostMatrix &costs, int neighbours) : c_(costs), n_(costs.size())
        {
            double sum = 0.0;
            for (int i = 0; i < n_; ++i)
                for (int j = 0; j < n_; ++j)
                    if (i != j)
                        sum += std::abs(c_(i, j));
            // Improvements must beat rounding in the move deltas, relative to the cost scale.
            eps_ = 1e-9 * (n_ > 1 ? sum / ((double)n_ * (n_ - 1)) : 1.0) + 1e-12;
            symmetric_ = c_.isSymmetric(eps_);
            out_ = neighbourLists(c_, neighbours, false);
            in_ = symmetric_ ? out_ : neighbourLists(c_, neighbours, true);
        }

        double TourOptimizer::optimize(std::vector<int> &order, const std::vector<int> &active)
        {
            order_ = order;
            n_ = (int)order_.size();
            pos_.resize(n_);
            for (int k = 0; k < n_; ++k)
                pos_[order_[k]] = k;
            queued_.assign(n_, 0);
            queue_.clear();
            for (int v : active.empty() ? order_ : active)
                activate({v});
            while (!queue_.empty())
            {
                const int a = queue_.front();
                queue_.pop_front();
                queued_[a] = 0;
                improveFrom(a);  // an applied move re-queues a with the other endpoints
            }
            order = order_;
            return sequenceCost(c_, order_, true);
        }

        bool TourOptimizer::improveFrom(int a)
        {
            return or3optFrom(a) || (!symmetric_ && or3optBackFrom(a)) || orOptFrom(a) || twoOptFrom(a);
        }

        bool TourOptimizer::twoOptFrom(int a)
        {
            // Variant 1: remove (a,b),(c,d); add (a,c),(b,d); the walk b..c is reversed.
            // Variant 2: a is the head of the removed arc (p,a) and gets the new out-arc (a,d).
            const int b = succ(a), p = pred(a);
            for (int variant = 0; variant < 2; ++variant)
                for (int other : out_[a])
                {
                    // Gain criterion: exact for symmetric costs, a heuristic cut for ATSP.
                    if ((variant == 0 ? c_(a, b) : c_(p, a)) - c_(a, other) <= eps_)
                        break;
                    if (other == b)
                        continue;
                    const int first = variant == 0 ? b : a, last = variant == 0 ? other : pred(other);
                    const int before = pred(first), after = succ(last), len = offset(first, last) + 1;
                    if (!symmetric_ && len > kMaxAsymmetricReversal)
                        continue;
                    const double delta = c_(before, last) + c_(first, after) - c_(before, first) - c_(last, after) +
                                         (symmetric_ ? 0.0 : reversalDelta(first, len));
                    if (delta < -eps_)
                    {
                        // Symmetric costs: reversing the complement gives the same tour.
                        if (symmetric_ && len > n_ - len)
                            reversePositions(pos_[after], n_ - len);
                        else
                            reversePositions(pos_[first], len);
                        activate({before, first, last, after});
                        return true;
                    }
                }
            return false;
        }

        bool TourOptimizer::orOptFrom(int a)
        {
            // Segments s1..sL of 1-3 nodes that start (or end) at a.
            for (int len = 1; len <= 3 && len <= n_ - 2; ++len)
                for (int side = 0; side < (len == 1 ? 1 : 2); ++side)
                {
                    int s1 = a, sL = a;
                    for (int k = 1; k < len; ++k)
                    {
                        if (side == 0)
                            sL = succ(sL);
                        else
                            s1 = pred(s1);
                    }
                    const int p = pred(s1), nx = succ(sL);
                    const double removed = c_(p, s1) + c_(sL, nx) - c_(p, nx);
                    const double reversal = reversalDelta(s1, len);
                    if (removed <= eps_)
                        continue;  // taking the segment out gains nothing (triangle inequality)
                    auto attempt = [&](int x, int y, bool forward)
                    {
                        if (offset(s1, x) < len || offset(s1, y) < len)
                            return false;  // x or y inside the segment
                        const double added =
                            forward ? c_(x, s1) + c_(sL, y) - c_(x, y) : c_(x, sL) + c_(s1, y) - c_(x, y) + reversal;
                        if (added - removed >= -eps_)
                            return false;
                        // S A B -> A S B, with A = nx..x and B = y..p.
                        rotateBlocks(pos_[s1], len, pos_[nx], offset(nx, x) + 1);
                        if (!forward)
                            reversePositions(pos_[s1], len);
                        activate({p, s1, sL, nx, x, y});
                        return true;
                    };
                    // The new arc found in the neighbour list must be cheaper than the removal
                    // gain (LK gain criterion); the lists are sorted, so stop at the first miss.
                    for (int x : in_[s1])
                        if (c_(x, s1) >= removed)
                            break;
                        else if (attempt(x, succ(x), true))
                            return true;
                    for (int y : out_[sL])
                        if (c_(sL, y) >= removed)
                            break;
                        else if (attempt(pred(y), y, true))
                            return true;
                    for (int x : in_[sL])
                        if (c_(x, sL) >= removed)
                            break;
                        else if (attempt(x, succ(x), false))
                            return true;
                    for (int y : out_[s1])
                        if (c_(s1, y) >= removed)
                            break;
                        else if (attempt(pred(y), y, false))
                            return true;
                }
            return false;
        }

        bool TourOptimizer::or3optFrom(int a)
        {
            // Tour a b..c d..e f..(a) becomes a d..e b..c f..(a): removes (a,b),(c,d),(e,f), adds
            // (a,d),(e,b),(c,f). Every cyclic rotation of the move is tried from its own first node,
            // so requiring positive partial gains loses no improving move.
            const int b = succ(a);
            for (int d : out_[a])
            {
                const double g1 = c_(a, b) - c_(a, d);
                if (g1 <= eps_)
                    break;
                if (d == b)
                    continue;
                const int c = pred(d);
                const double g2 = g1 + c_(c, d);
                const int span = offset(d, a);
                for (int f : out_[c])
                {
                    const double g3 = g2 - c_(c, f);
                    if (g3 <= eps_)
                        break;
                    const int off = offset(d, f);
                    if (off < 1 || off > span)
                        continue;  // f must lie after d, up to and including a
                    const int e = pred(f);
                    if (g3 + c_(e, f) - c_(e, b) > eps_)
                    {
                        rotateBlocks(pos_[b], offset(b, c) + 1, pos_[d], offset(d, e) + 1);
                        activate({a, b, c, d, e, f});
                        return true;
                    }
                }
            }
            return false;
        }

        bool TourOptimizer::or3optBackFrom(int f)
        {
            // The same move searched backwards through in-neighbour lists: remove (e,f), add
            // (c,f); remove (c,d), add (a,d); remove (a,b), add (e,b). With asymmetric costs the
            // in- and out-lists differ, so this reaches moves the forward search cannot.
            const int e = pred(f);
            for (int c : in_[f])
            {
                const double g1 = c_(e, f) - c_(c, f);
                if (g1 <= eps_)
                    break;
                if (c == e)
                    continue;
                const int d = succ(c);
                const double g2 = g1 + c_(c, d);
                const int span = offset(f, c);
                for (int a : in_[d])
                {
                    const double g3 = g2 - c_(a, d);
                    if (g3 <= eps_)
                        break;
                    if (offset(f, a) >= span)
                        continue;  // a must lie in f .. pred(c), so that b..c is non-empty
                    const int b = succ(a);
                    if (g3 + c_(a, b) - c_(e, b) > eps_)
                    {
                        rotateBlocks(pos_[b], offset(b, c) + 1, pos_[d], offset(d, e) + 1);
                        activate({a, b, c, d, e, f});
                        return true;
                    }
                }
            }
            return false;
        }

        void TourOptimizer::reversePositions(int i, int len)
        {
            for (int lo = i, hi = i + len - 1; lo < hi; ++lo, --hi)
            {
                const int u = at(lo), v = at(hi);
                order_[pos_[u]] = v, order_[pos_[v]] = u;
                std::swap(pos_[u], pos_[v]);
            }
        }

        void TourOptimizer::rotateBlocks(int x0, int lx, int y0, int ly)
        {
            // X Y Z, Y Z X and Z X Y are the same cycle; swapping the first two blocks of any of
            // them yields Y X Z. Pick the rotation whose swapped blocks are shortest.
            const int lz = n_ - lx - ly, z0 = (y0 + ly) % n_;
            int start = x0, l1 = lx, l2 = ly;
            if (ly + lz < l1 + l2)
                start = y0, l1 = ly, l2 = lz;
            if (lz + lx < l1 + l2)
                start = z0, l1 = lz, l2 = lx;
            // AB -> BA by three reversals.
            reversePositions(start, l1);
            reversePositions(start + l1 >= n_ ? start + l1 - n_ : start + l1, l2);
            reversePositions(start, l1 + l2);
        }

        double TourOptimizer::reversalDelta(int u, int len) const
        {
            double delta = 0.0;
            for (int k = 0, p = pos_[u]; k + 1 < len; ++k, ++p)
            {
                const int v = at(p), w = at(p + 1 >= n_ ? p + 1 - n_ : p + 1);
                delta += c_(w, v) - c_(v, w);
            }
            return delta;
        }

        void TourOptimizer::activate(std::initializer_list<int> nodes)
        {
            for (int v : nodes)
                if (!queued_[v])
                {
                    queued_[v] = 1;
                    queue_.push_back(v);
                }
        }
    }  // namespace tsp
}  // namespace ompl_scope
