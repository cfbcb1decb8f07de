#include "pydelaunay/parallel.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pydelaunay {

unsigned worker_count(unsigned requested) {
    return requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

namespace {

// What the workers and the waiting thread share.
class Batch {
  public:
    Batch(std::size_t items, std::size_t block_size) : items_(items), block_size_(block_size) {}

    void work_loop(const BlockWork& work) {
        try {
            for (;;) {
                if (stop_.load(std::memory_order_relaxed)) break;
                const std::size_t begin = next_.fetch_add(block_size_, std::memory_order_relaxed);
                if (begin >= items_) break;
                const std::size_t end = std::min(items_, begin + block_size_);
                work(begin, end, stop_);
                done_.fetch_add(end - begin, std::memory_order_relaxed);
            }
        } catch (...) {
            fail(std::current_exception());
        }
        std::lock_guard lock(mutex_);
        ++finished_workers_;
        cv_.notify_one();
    }

    // Waits until all workers have finished, or `interval` has passed; returns whether all have.
    bool wait(unsigned workers, std::chrono::milliseconds interval) {
        std::unique_lock lock(mutex_);
        return cv_.wait_for(lock, interval, [&] { return finished_workers_ == workers; });
    }

    void fail(std::exception_ptr error) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = error;
        stop_.store(true);
    }

    bool stopping() const { return stop_.load(); }
    std::size_t done() const { return done_.load(std::memory_order_relaxed); }
    std::exception_ptr error() {
        std::lock_guard lock(mutex_);
        return error_;
    }

  private:
    const std::size_t items_, block_size_;
    std::atomic<std::size_t> next_{0}, done_{0};
    std::atomic<bool> stop_{false};
    std::mutex mutex_;
    std::condition_variable cv_;
    unsigned finished_workers_ = 0;
    std::exception_ptr error_;
};

}  // namespace

void run_blocks(std::size_t items, std::size_t block_size, unsigned workers, const BlockWork& work,
                const BatchPoll& poll, std::chrono::milliseconds interval) {
    if (items == 0) return;
    block_size = std::max<std::size_t>(block_size, 1);
    workers = static_cast<unsigned>(std::min<std::size_t>(workers, (items + block_size - 1) / block_size));
    Batch batch(items, block_size);
    std::vector<std::thread> pool;
    pool.reserve(workers);
    try {
        for (unsigned t = 0; t < workers; ++t) pool.emplace_back([&] { batch.work_loop(work); });
    } catch (...) {  // no more threads: stop the ones started
        batch.fail(std::current_exception());
    }
    const auto started = static_cast<unsigned>(pool.size());
    while (!batch.wait(started, interval)) {
        if (!poll || batch.stopping()) continue;
        try {
            poll(batch.done());
        } catch (...) {
            batch.fail(std::current_exception());
        }
    }
    for (std::thread& t : pool) t.join();
    if (std::exception_ptr error = batch.error()) std::rethrow_exception(error);
    if (poll) poll(batch.done());
}

}  // namespace pydelaunay
