// A small pool for batch work: blocks of items on worker threads, polled from the caller's thread.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>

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

}  // namespace pydelaunay
