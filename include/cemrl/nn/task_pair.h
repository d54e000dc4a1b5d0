#pragma once

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>

#include "cemrl/nn/gemm_bf16.h"

namespace cemrl::nn {

// Runs two independent pieces of work at once: the second on one persistent worker
// thread, the first on the caller; run() returns when both are done. With threads = 1
// there is no worker and run() does the two one after the other, so code written as
// pairs computes the same bits either way (each piece must only write its own state).
// Why a hand-made pair and not a pool or OpenMP: the splits that pay on two cores are
// in pairs (SAC's critics, the encoder's two column halves, the decoder's two MLPs), and
// a wake-up per piece (~1 ms of work) keeps the worker off the CPU between updates,
// where a spinning pool would take it from the sim.
// run() neither allocates nor copies the callables. An exception in either piece is
// rethrown by run() after both have finished (the worker's first).
// A copy has the same thread count and a worker of its own (a worker is never shared).
// The worker runs second() under the caller's gemmPrecision() (read at each run()): the
// flag is per thread and the worker's own would stay at its Fp32 default, so without it
// a bf16 update would do half its products (one critic, one column half) in fp32, and
// the result would depend on the thread count.
class TaskPair {
 public:
  explicit TaskPair(int threads = 1);
  ~TaskPair();
  TaskPair(const TaskPair& other) : TaskPair(other.threads()) {}
  TaskPair& operator=(const TaskPair& other) {
    if (this != &other) reset(other.threads());
    return *this;
  }
  // 1 or 2 threads from now on (not while run() is in progress).
  void reset(int threads);

  int threads() const { return worker_.joinable() ? 2 : 1; }

  template <typename First, typename Second>
  void run(First&& first, Second&& second) {
    using S = std::remove_reference_t<Second>;
    const bool parallel = worker_.joinable();
    if (parallel) post(&second, [](void* f) { (*static_cast<S*>(f))(); }, gemmPrecision());
    std::exception_ptr mine, theirs;
    try {
      first();
    } catch (...) {
      mine = std::current_exception();
    }
    if (parallel) {
      theirs = wait();
    } else {
      try {
        second();
      } catch (...) {
        theirs = std::current_exception();
      }
    }
    if (theirs) std::rethrow_exception(theirs);
    if (mine) std::rethrow_exception(mine);
  }

 private:
  void stopWorker();
  void post(void* work, void (*call)(void*), Precision precision);
  std::exception_ptr wait();
  void loop();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  void* work_ = nullptr;
  void (*call_)(void*) = nullptr;
  Precision precision_ = Precision::Fp32;  // the posting caller's, for the worker
  bool pending_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread worker_;  // last: started after the state above exists
};

}  // namespace cemrl::nn
