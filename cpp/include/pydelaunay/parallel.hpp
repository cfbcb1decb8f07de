// A small pool for batch work: blocks of items on worker threads, polled from the caller's thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace pydelaunay {

// Called with the items in [begin, end); `stop` turns true when the batch is being abandoned,
// so long items can give up early.
using BlockWork = std::function<void(std::size_t begin, std::size_t end, const std::atomic<bool>& stop)>;
// Called with the number of items done so far; it may throw to stop the batch (a Ctrl-C).
using BatchPoll = std::function<void(std::size_t done)>;

// The number of threads for `requested` workers: every core for 0.
unsigned worker_count(unsigned requested);

// Runs work over [0, items) in blocks of block_size on `workers` threads, while the calling
// thread only waits, calling poll(done) every `interval` (when poll is set) and once at the end.
// If work or poll throws, the workers stop after their current block and are all joined before
// the first exception is rethrown.
void run_blocks(std::size_t items, std::size_t block_size, unsigned workers, const BlockWork& work,
                const BatchPoll& poll, std::chrono::milliseconds interval = std::chrono::milliseconds(50));

// Calls work(t, begin, end) on slices t = 0, 1, ... of [0, n): as many as `threads` allows with
// at least min_per_slice items each, slice 0 on the calling thread. For loops whose items are
// independent and cheap: no pool, no polling.
template <class Work>
void parallel_for(std::size_t n, std::size_t min_per_slice, unsigned threads, Work work) {
    const std::size_t slices =
        std::clamp<std::size_t>(n / std::max<std::size_t>(min_per_slice, 1), 1, std::max(1u, threads));
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < slices; ++t) pool.emplace_back(work, t, n * t / slices, n * (t + 1) / slices);
    work(std::size_t{0}, std::size_t{0}, n / slices);
    for (std::thread& thread : pool) thread.join();
}

// Frees `doomed` on a detached thread of its own (or here, if no thread can be had): after a
// Ctrl-C, the caller need not wait for the destructor of a mesh of millions of points (a
// quarter of a second at 6 million).
template <class T>
void free_in_background(std::unique_ptr<T> doomed) {
    try {
        std::thread([doomed = std::move(doomed)]() mutable { doomed.reset(); }).detach();
    } catch (const std::system_error&) {  // freed here, by the lambda's destructor
    }
}

// How often a Watch polls: a Ctrl-C stops the work within a few of these.
constexpr std::chrono::milliseconds kPollInterval{5};

// Watches a call's long loops, on any of its threads, for a reason to stop: `poll(done)` runs on
// the thread that made the Watch, every kPollInterval at most, with the number of items the
// loops have counted, and may throw (a Ctrl-C, a progress callback's exception); the other
// threads then see the stop at their next check, and the exception reaches the caller once they
// are joined (see parallel_for below). Without a poll it never stops anyone and costs a counter.
class Watch {
  public:
    struct Stopped {};  // thrown on the other threads, so that their loops unwind

    explicit Watch(BatchPoll poll = {})
        : poll_(std::move(poll)), owner_(std::this_thread::get_id()), next_(Clock::now() + kPollInterval) {}
    Watch(const Watch&) = delete;
    Watch& operator=(const Watch&) = delete;

    // Adds `items` done; polls when on the owner's thread and the interval has passed; throws
    // (the poll's exception, or Stopped on another thread) when the work is being abandoned.
    void check(std::size_t items) {
        if (!poll_) return;
        done_.fetch_add(items, std::memory_order_relaxed);
        if (std::this_thread::get_id() == owner_) {
            const Clock::time_point now = Clock::now();
            if (now < next_) return;
            next_ = now + kPollInterval;
            poll_now();
        } else if (stop_.load(std::memory_order_relaxed)) {
            throw Stopped{};
        }
    }

    // Polls now (the owner's thread only), keeping what it throws for rethrow() and rethrowing it.
    void poll_now() {
        if (!poll_) return;
        try {
            poll_(done_.load(std::memory_order_relaxed));
        } catch (...) {
            fail(std::current_exception());
            throw;
        }
    }

    // Keeps the first error and stops every thread.
    void fail(std::exception_ptr error) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = error;
        stop_.store(true);
    }
    bool stopping() const { return stop_.load(std::memory_order_relaxed); }
    bool polls() const { return static_cast<bool>(poll_); }
    void rethrow() {
        std::lock_guard lock(mutex_);
        if (error_) std::rethrow_exception(error_);
    }

  private:
    using Clock = std::chrono::steady_clock;
    BatchPoll poll_;
    std::thread::id owner_;
    Clock::time_point next_;
    std::atomic<std::size_t> done_{0};
    std::atomic<bool> stop_{false};
    std::mutex mutex_;
    std::exception_ptr error_;
};

// A loop's counter for a Watch: step() per item, and every `stride` steps the items counted go
// to watch.check() (choose the stride so that that is a few hundred microseconds of work).
class WatchTally {
  public:
    explicit WatchTally(Watch& watch, std::size_t stride = 4096) : watch_(watch), stride_(stride) {}
    void step(std::size_t items = 1) {
        items_ += items;
        if (++steps_ < stride_) return;
        steps_ = 0;
        const std::size_t items_done = items_;
        items_ = 0;
        watch_.check(items_done);
    }

  private:
    Watch& watch_;
    std::size_t stride_, steps_ = 0, items_ = 0;
};

// Calls poll() every `every` calls: for the passes over millions of vertices and faces, which
// take well under a microsecond each.
class Ticker {
  public:
    Ticker(const std::function<void()>& poll, std::size_t every) : poll_(poll), every_(every) {}
    void operator()() {
        if (poll_ && ++count_ % every_ == 0) poll_();
    }

  private:
    const std::function<void()>& poll_;
    std::size_t every_, count_ = 0;
};

// parallel_for whose slices are watched: slice 0 on the calling thread (the Watch's owner), and
// when it is through, that thread keeps polling until the others are. If the watch stops them
// (or any slice throws), every thread is joined before the first exception is rethrown.
template <class Work>
void parallel_for(std::size_t n, std::size_t min_per_slice, unsigned threads, Work work, Watch& watch) {
    const std::size_t slices =
        std::clamp<std::size_t>(n / std::max<std::size_t>(min_per_slice, 1), 1, std::max(1u, threads));
    std::atomic<std::size_t> finished{0};
    auto run = [&](std::size_t t, std::size_t begin, std::size_t end) {
        try {
            work(t, begin, end);
        } catch (const Watch::Stopped&) {
        } catch (...) {
            watch.fail(std::current_exception());
        }
        finished.fetch_add(1);
    };
    std::vector<std::thread> pool;
    try {
        for (std::size_t t = 1; t < slices; ++t)
            pool.emplace_back(run, t, n * t / slices, n * (t + 1) / slices);
        run(0, 0, n / slices);
        while (watch.polls() && !watch.stopping() && finished.load() < slices) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            watch.check(0);
        }
    } catch (...) {  // the poll threw, or no more threads
        watch.fail(std::current_exception());
    }
    for (std::thread& thread : pool) thread.join();
    watch.rethrow();
}

}  // namespace pydelaunay
