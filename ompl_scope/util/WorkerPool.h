/* ompl_scope: a fixed set of worker threads for the data-parallel loops of the perception core. */
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ompl_scope
{
    /** \brief size() threads (the caller's and size() - 1 workers that live as long as the pool)
        that split a loop into size() contiguous parts. Results never depend on the thread count:
        a caller gives each part its own output and joins the parts in part order. Workers sleep
        on a condition variable between calls, so a pool on a busy machine costs nothing idle. */
    class WorkerPool
    {
    public:
        /** \brief Pool of threads threads; 0 takes std::thread::hardware_concurrency(). */
        explicit WorkerPool(unsigned threads = 1);
        /** \brief Joins the workers. */
        ~WorkerPool();
        WorkerPool(const WorkerPool &) = delete;
        WorkerPool &operator=(const WorkerPool &) = delete;

        /** \brief Number of parts a loop is split into (threads, including the caller's). */
        unsigned size() const { return (unsigned)workers_.size() + 1; }

        /** \brief Calls f(part, begin, end) for the size() contiguous parts of [0, n), part p on its
            own thread (part 0 on the caller's), and returns when all are done; an exception thrown
            by a part is rethrown here (the first by part order). */
        void parallelFor(std::size_t n, const std::function<void(unsigned, std::size_t, std::size_t)> &f);

    private:
        void workerLoop(unsigned part);
        void runPart(unsigned part);

        std::vector<std::thread> workers_;
        std::mutex mutex_;
        std::condition_variable wake_, done_;
        const std::function<void(unsigned, std::size_t, std::size_t)> *job_{nullptr};
        std::size_t n_{0};
        unsigned long generation_{0};  // bumped per call: a worker runs each generation once
        unsigned pending_{0};          // workers still running the current call
        bool stop_{false};
        std::vector<std::exception_ptr> errors_;  // per part
    };

    /** \brief Calls f(worker, q) for every q in [0, n): on self alone without workers (or for n < 2),
        else on the workers' threads, part p taking q = p, p + size(), ... (interleaved, as the cost
        of a q varies) with its own copy of self. Returns the copies (empty when none were made) so
        that the caller can fold their counters back into self; f must write each q's result to
        its own slot. */
    template <typename T, typename F>
    std::vector<T> forEachInterleaved(WorkerPool *workers, std::size_t n, T &self, F &&f)
    {
        std::vector<T> copies;
        if (workers == nullptr || workers->size() < 2 || n < 2)
        {
            for (std::size_t q = 0; q < n; ++q)
                f(self, q);
            return copies;
        }
        const unsigned parts = workers->size();
        copies.reserve(parts);
        for (unsigned p = 0; p < parts; ++p)
            copies.push_back(self);
        workers->parallelFor(parts,
                             [&](unsigned p, std::size_t, std::size_t)
                             {
                                 for (std::size_t q = p; q < n; q += parts)
                                     f(copies[p], q);
                             });
        return copies;
    }
}  // namespace ompl_scope
