// Gathering per-set results that workers produce block by block into one flat ragged array.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <new>
#include <stdexcept>
#include <vector>

#include "pydelaunay/batch.hpp"
#include "pydelaunay/parallel.hpp"

namespace pydelaunay {

// One block's outputs belong to one worker at a time, and its sets arrive in order, so no
// locking is needed; gather() concatenates the blocks once the batch is done.
template <class T>
class RaggedBuilder {
  public:
    RaggedBuilder(std::size_t sets, std::size_t block_size, std::size_t width)
        : block_size_(block_size),
          width_(width),
          rows_(sets, 0),
          blocks_((sets + block_size - 1) / block_size) {}

    std::vector<T>& block_of(std::size_t set) { return blocks_[set / block_size_]; }

    template <class Values>
    void add(std::size_t set, const Values& values) {
        std::vector<T>& block = block_of(set);
        // Room for the block's sets, guessed from its first (growing by doubling copies it all),
        // within bounds: the first set may be far larger than the others.
        constexpr std::size_t kMostReserved = std::size_t{1} << 20;
        if (block.empty())
            block.reserve(std::min(values.size() * (block_size_ + block_size_ / 4), kMostReserved));
        block.insert(block.end(), values.begin(), values.end());
        rows_[set] = static_cast<Offset>(values.size() / width_);
    }

    RaggedRows<T> gather() {
        RaggedRows<T> out;
        out.offsets.resize(rows_.size() + 1);
        out.offsets[0] = 0;
        for (std::size_t k = 0; k < rows_.size(); ++k) out.offsets[k + 1] = out.offsets[k] + rows_[k];
        out.values.reserve(static_cast<std::size_t>(out.offsets.back()) * width_);
        for (std::vector<T>& block : blocks_) {
            out.values.insert(out.values.end(), block.begin(), block.end());
            std::vector<T>().swap(block);  // freed as soon as copied
        }
        return out;
    }

    std::vector<T> gather_values() { return std::move(gather().values); }

  private:
    std::size_t block_size_, width_;
    std::vector<Offset> rows_;
    std::vector<std::vector<T>> blocks_;
};

// Thrown into a set's work when the batch is being abandoned; not an error of that set.
struct BatchStopped {};

// Sets per block: enough blocks per worker to even out unequal sets, and at most about 2^16
// points per block, so that a stopping batch waits for little more than one block per worker.
inline std::size_t block_size_for(const RaggedSets& sets, unsigned workers) {
    const std::size_t per_set = std::max<std::size_t>(1, sets.total() / std::max<std::size_t>(1, sets.count));
    const std::size_t by_balance = std::max<std::size_t>(1, sets.count / (16 * std::size_t{workers}));
    return std::min(by_balance, std::max<std::size_t>(1, (std::size_t{1} << 16) / per_set));
}

// Whether e is a CGAL::Failure_exception (told apart where CGAL's headers are included).
bool is_cgal_failure(const std::exception& e);

// Marks the points of the failed sets as no vertex (-1): they have no result.
void clear_failed_sets(const RaggedSets& sets, const std::vector<SetError>& errors,
                       std::vector<Index>& vertex_of_point);

// Runs do_set(k, stop) for every set that is not skipped, recording what it throws as that set's
// error: a SetError as it is, std exceptions by their type. Returns the errors in set order.
template <class DoSet>
std::vector<SetError> for_each_set(const RaggedSets& sets, std::size_t block_size, unsigned workers,
                                   const BatchPoll& poll, DoSet do_set) {
    std::vector<std::vector<SetError>> errors((sets.count + block_size - 1) / block_size);
    auto record = [&](std::size_t k, ErrorKind kind, const char* what) {
        SetError e;
        e.set = k;
        e.kind = kind;
        e.message = what;
        errors[k / block_size].push_back(std::move(e));
    };
    run_blocks(
        sets.count, block_size, workers,
        [&](std::size_t begin, std::size_t end, const std::atomic<bool>& stop) {
            for (std::size_t k = begin; k < end && !stop; ++k) {
                if (sets.skipped(k)) continue;
                try {
                    do_set(k, stop);
                } catch (const BatchStopped&) {
                    return;
                } catch (SetError& e) {
                    e.set = k;
                    errors[k / block_size].push_back(std::move(e));
                } catch (const std::invalid_argument& e) {
                    record(k, ErrorKind::value, e.what());
                } catch (const std::bad_alloc& e) {
                    record(k, ErrorKind::memory, e.what());
                } catch (const std::exception& e) {
                    record(k, is_cgal_failure(e) ? ErrorKind::cgal : ErrorKind::other, e.what());
                }
            }
        },
        poll);
    std::vector<SetError> out;
    for (std::vector<SetError>& block : errors)
        for (SetError& e : block) out.push_back(std::move(e));
    return out;
}

}  // namespace pydelaunay
