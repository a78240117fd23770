#include "flsim/util/stage_pipeline.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "flsim/util/error.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace flsim {
namespace {

// (stage, unit) states.
constexpr uint8_t kFree = 0, kClaimed = 1, kDone = 2;

void pause(int& spins) {
  // Spin briefly (the input is usually a few microseconds away), then give the core to whoever
  // else wants it: with more runnable threads than cores, the thread being waited on may be
  // the one that needs it.
  if (++spins < 64) {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  } else {
    std::this_thread::yield();
  }
}

std::atomic<bool> eager_schedule{false};

}  // namespace

void StagePipeline::setEagerScheduleForTesting(bool on) {
  eager_schedule.store(on);
}

StagePipeline::StagePipeline(int units, std::vector<std::vector<std::pair<int, int>>> reads)
    : units_(units), reads_(std::move(reads)) {
  if (units_ < 1) throw Error("stage pipeline: needs at least one unit");
  for (const auto& stage : reads_) {
    if (stage.size() != size_t(units_)) throw Error("stage pipeline: every stage needs the reads of every unit");
    for (auto& [lo, hi] : stage)
      if (lo <= hi && (lo < 0 || hi >= units_)) throw Error("stage pipeline: a unit reads outside the units");
  }
}

void StagePipeline::run(const std::function<void(int, int)>& stage, double* seconds) const {
  run(stage, tbb::this_task_arena::max_concurrency(), seconds);
}

void StagePipeline::run(const std::function<void(int, int)>& stage, int threads, double* seconds) const {
  const int n = units_, K = stages();
  if (n == 0) return;
  const int T = std::max(1, std::min(threads, n));
  // Value-initialised: every state kFree, every block unowned.
  const std::unique_ptr<std::atomic<uint8_t>[]> state(new std::atomic<uint8_t>[size_t(K) * size_t(n)]());
  const std::unique_ptr<std::atomic<bool>[]> owned(new std::atomic<bool>[size_t(T)]());
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::vector<double> spent(size_t(T) * size_t(K), 0.0);
  std::vector<char> took_part(size_t(T), 0);

  const auto ready = [&](int k, int u) {
    if (k == 0) return true;
    const auto [lo, hi] = reads_[size_t(k - 1)][size_t(u)];
    for (int v = lo; v <= hi; ++v)
      if (state[size_t(k - 1) * size_t(n) + size_t(v)].load(std::memory_order_acquire) != kDone) return false;
    return true;
  };

  const auto work = [&] {
    // The block of this arena slot if no other task has it (a task that runs after another on
    // the same thread takes a free one).
    const int slot = std::max(0, tbb::this_task_arena::current_thread_index()) % T;
    int block = -1;
    for (int i = 0; i < T && block < 0; ++i) {
      const int b = (slot + i) % T;
      bool expected = false;
      if (owned[size_t(b)].compare_exchange_strong(expected, true)) block = b;
    }
    if (block < 0) return;
    const auto blockBegin = [&](int b) { return int(long(b) * n / T); };
    // This block ascending (or descending), then the other blocks, nearest first, each from the
    // end its owner comes to last.
    const auto unitOrder = [&](bool ascending) {
      std::vector<int> order;
      order.reserve(size_t(n));
      for (int d = 0; d < T; ++d) {
        for (int side = 0; side < (d == 0 ? 1 : 2); ++side) {
          const int b = side == 0 ? block + d : block - d;
          if (b < 0 || b >= T) continue;
          const int lo = blockBegin(b), hi = blockBegin(b + 1);
          const bool up = (b == block) == ascending;
          for (int i = 0; i < hi - lo; ++i) order.push_back(up ? lo + i : hi - 1 - i);
        }
      }
      return order;
    };
    using Clock = std::chrono::steady_clock;
    // Runs stages [k_first, k_last] of the units in `order`, whose first `own` are this block's:
    // each time the first free and ready unit of the latest stage that has one, in this block
    // if it can (and only then in the others), until every unit is claimed. The time up to each
    // unit (running it, and waiting for it) counts to its stage, the wait at the end to the last
    // stage run.
    const auto runStages = [&](int k_first, int k_last, const std::vector<int>& order, size_t own) {
      // Per stage and part of `order` (this block, the others), the first entry not all claimed.
      std::vector<size_t> first_open;
      for (int k = 0; k < K; ++k) first_open.insert(first_open.end(), {0, own});
      Clock::time_point mark = Clock::now();
      int last_run = k_last, spins = 0;
      for (;;) {
        bool waiting = false, ran = false;
        for (int part = 0; part < 2 && !ran; ++part) {
          const size_t end = part == 0 ? own : order.size();
          for (int k = k_last; k >= k_first && !ran; --k) {
            size_t& open = first_open[2 * size_t(k) + size_t(part)];
            for (size_t i = open; i < end && !ran; ++i) {
              const int u = order[i];
              std::atomic<uint8_t>& s = state[size_t(k) * size_t(n) + size_t(u)];
              if (s.load(std::memory_order_relaxed) != kFree) {
                if (i == open) ++open;
                continue;
              }
              if (!ready(k, u)) {
                waiting = true;
                continue;
              }
              uint8_t expected = kFree;
              if (!s.compare_exchange_strong(expected, kClaimed, std::memory_order_acq_rel)) {
                if (i == open) ++open;
                continue;
              }
              try {
                stage(k, u);
                s.store(kDone, std::memory_order_release);
              } catch (...) {  // the unit stays claimed: nothing that reads it runs
                const std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
                failed.store(true, std::memory_order_relaxed);
              }
              const Clock::time_point now = Clock::now();
              spent[size_t(block) * size_t(K) + size_t(k)] += std::chrono::duration<double>(now - mark).count();
              mark = now;
              took_part[size_t(block)] = 1;
              last_run = k;
              ran = true;
              spins = 0;
            }
          }
        }
        if (failed.load(std::memory_order_relaxed) || (!ran && !waiting)) break;
        if (!ran) pause(spins);
      }
      spent[size_t(block) * size_t(K) + size_t(last_run)] += std::chrono::duration<double>(Clock::now() - mark).count();
    };
    const size_t own = size_t(blockBegin(block + 1) - blockBegin(block));
    runStages(0, 0, unitOrder(true), own);
    if (K > 1 && !failed.load(std::memory_order_relaxed)) runStages(1, K - 1, unitOrder(false), own);
  };
  if (eager_schedule.load()) {
    // Latest stage first: after every unit, the first ready unit of the highest stage that has
    // one; stage 0 only when no later stage can go on.
    for (;;) {
      int next_k = -1, next_u = -1;
      for (int k = K - 1; k >= 0 && next_k < 0; --k)
        for (int u = 0; u < n && next_k < 0; ++u)
          if (state[size_t(k) * size_t(n) + size_t(u)].load() == kFree && ready(k, u)) next_k = k, next_u = u;
      if (next_k < 0) break;
      stage(next_k, next_u);
      state[size_t(next_k) * size_t(n) + size_t(next_u)].store(kDone);
    }
    return;
  }
  if (T == 1) {
    work();
  } else {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, T, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int t = r.begin(); t != r.end(); ++t) work();  // each task takes a block of its own
        },
        tbb::simple_partitioner());
  }
  if (error) std::rethrow_exception(error);
  if (seconds) {
    int taking_part = 0;
    for (int t = 0; t < T; ++t) taking_part += took_part[size_t(t)];
    for (int k = 0; k < K; ++k) {
      double sum = 0.0;
      for (int t = 0; t < T; ++t)
        if (took_part[size_t(t)]) sum += spent[size_t(t) * size_t(K) + size_t(k)];
      seconds[k] += taking_part > 0 ? sum / taking_part : 0.0;
    }
  }
}

}  // namespace flsim
