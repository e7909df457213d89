/* Unit tests of util/WorkerPool: the parts cover the range in order, on distinct threads, and
   errors come back to the caller. */
#include "ompl_scope/util/WorkerPool.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

using namespace ompl_scope;

TEST(WorkerPool, PartsAreContiguousInOrderAndCoverTheRange)
{
    for (unsigned threads : {1u, 2u, 3u})
    {
        WorkerPool pool(threads);
        ASSERT_EQ(pool.size(), threads);
        for (std::size_t n : {0ul, 1ul, 2ul, 5ul, 1000ul})
        {
            std::vector<std::pair<std::size_t, std::size_t>> parts(threads, {0, 0});
            std::vector<int> hits(n, 0);
            pool.parallelFor(n,
                             [&](unsigned p, std::size_t b, std::size_t e)
                             {
                                 parts[p] = {b, e};
                                 for (std::size_t i = b; i < e; ++i)
                                     ++hits[i];  // each part owns its slice: no two parts write the same slot
                             });
            for (std::size_t i = 0; i < n; ++i)
                EXPECT_EQ(hits[i], 1) << "n " << n << " i " << i;
            std::size_t next = 0;
            for (const auto &pe : parts)
                if (pe.second > pe.first)
                {
                    EXPECT_EQ(pe.first, next) << "parts out of order, n " << n;
                    next = pe.second;
                }
            EXPECT_EQ(next, n);
        }
    }
}

TEST(WorkerPool, PartsRunOnTheirOwnThreads)
{
    WorkerPool pool(2);
    std::vector<std::thread::id> ids(2);
    for (int call = 0; call < 50; ++call)  // many calls: the workers wake every time
        pool.parallelFor(2, [&](unsigned p, std::size_t, std::size_t) { ids[p] = std::this_thread::get_id(); });
    EXPECT_EQ(ids[0], std::this_thread::get_id());
    EXPECT_NE(ids[1], ids[0]);
}

TEST(WorkerPool, AnErrorInAPartReachesTheCaller)
{
    WorkerPool pool(2);
    EXPECT_THROW(pool.parallelFor(10,
                                  [](unsigned p, std::size_t, std::size_t)
                                  {
                                      if (p == 1)
                                          throw std::runtime_error("part 1");
                                  }),
                 std::runtime_error);
    // And the pool still works afterwards.
    int sum = 0;
    pool.parallelFor(2,
                     [&](unsigned p, std::size_t, std::size_t)
                     {
                         if (p == 0)
                             sum += 1;
                     });
    EXPECT_EQ(sum, 1);
}
