#include "pydelaunay/insertion.hpp"

#include <chrono>

namespace pydelaunay {

RoundPipeline::RoundPipeline(std::size_t rounds, bool pipelined, std::function<void(std::size_t)> prepare)
    : rounds_(rounds), prepare_(std::move(prepare)) {
    if (pipelined) worker_ = std::thread([this] { run(); });
}

RoundPipeline::~RoundPipeline() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    if (worker_.joinable()) worker_.join();
}

void RoundPipeline::wait_for(std::size_t round, const std::function<void()>& poll) {
    if (!worker_.joinable()) return prepare_(round);
    std::unique_lock lock(mutex_);
    const auto ready = [&] { return ready_ > round || error_; };
    while (!ready_cv_.wait_for(lock, std::chrono::milliseconds(5), ready)) {
        if (!poll) continue;
        lock.unlock();
        poll();  // may throw: the destructor then stops and joins the worker
        lock.lock();
    }
    if (error_) std::rethrow_exception(error_);
}

void RoundPipeline::run() {
    try {
        for (std::size_t r = 0; r < rounds_; ++r) {
            {
                std::lock_guard lock(mutex_);
                if (stop_) return;
            }
            prepare_(r);
            std::lock_guard lock(mutex_);
            ready_ = r + 1;
            ready_cv_.notify_one();
        }
    } catch (...) {
        std::lock_guard lock(mutex_);
        error_ = std::current_exception();
        ready_cv_.notify_one();
    }
}

}  // namespace pydelaunay
