// A small pool for batch work: blocks of items on worker threads, polled from the caller's thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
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

}  // namespace pydelaunay
