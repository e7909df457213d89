#include "ompl_scope/util/WorkerPool.h"

#include <algorithm>

namespace ompl_scope
{
    WorkerPool::WorkerPool(unsigned threads)
    {
        if (threads == 0)
            threads = std::max(1u, std::thread::hardware_concurrency());
        errors_.resize(threads);
        for (unsigned p = 1; p < threads; ++p)
            workers_.emplace_back([this, p] { workerLoop(p); });
    }

    WorkerPool::~WorkerPool()
    {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        for (std::thread &t : workers_)
            t.join();
    }

    void WorkerPool::runPart(unsigned part)
    {
        // Part p of size() covers [n p / size, n (p + 1) / size): contiguous, in order, all of [0, n).
        const std::size_t parts = size();
        const std::size_t b = n_ * part / parts, e = n_ * (part + 1) / parts;
        try
        {
            if (b < e)
                (*job_)(part, b, e);
        }
        catch (...)
        {
            errors_[part] = std::current_exception();
        }
    }

    void WorkerPool::workerLoop(unsigned part)
    {
        unsigned long seen = 0;
        while (true)
        {
            {
                std::unique_lock<std::mutex> lock(mutex_);
                wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
                if (stop_)
                    return;
                seen = generation_;
            }
            runPart(part);
            std::lock_guard<std::mutex> lock(mutex_);
            if (--pending_ == 0)
                done_.notify_one();
        }
    }

    void WorkerPool::parallelFor(std::size_t n, const std::function<void(unsigned, std::size_t, std::size_t)> &f)
    {
        if (workers_.empty())
        {
            if (n > 0)
                f(0, 0, n);
            return;
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            job_ = &f;
            n_ = n;
            pending_ = (unsigned)workers_.size();
            std::fill(errors_.begin(), errors_.end(), nullptr);
            ++generation_;
        }
        wake_.notify_all();
        runPart(0);
        {
            std::unique_lock<std::mutex> lock(mutex_);
            done_.wait(lock, [&] { return pending_ == 0; });
            job_ = nullptr;
        }
        for (const std::exception_ptr &e : errors_)
            if (e)
                std::rethrow_exception(e);
    }
}  // namespace ompl_scope
