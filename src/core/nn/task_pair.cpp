#include "cemrl/nn/task_pair.h"

#include <stdexcept>
#include <string>

namespace cemrl::nn {

TaskPair::TaskPair(int threads) { reset(threads); }

TaskPair::~TaskPair() { stopWorker(); }

void TaskPair::reset(int threads) {
  if (threads != 1 && threads != 2)
    throw std::invalid_argument("TaskPair: threads must be 1 or 2, not " +
                                std::to_string(threads));
  if (threads == this->threads()) return;
  stopWorker();
  if (threads == 2) worker_ = std::thread([this] { loop(); });
}

void TaskPair::stopWorker() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  worker_.join();
  stop_ = false;
}

void TaskPair::post(void* work, void (*call)(void*), Precision precision) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    work_ = work;
    call_ = call;
    precision_ = precision;
    error_ = nullptr;
    pending_ = true;
  }
  wake_.notify_one();
}

std::exception_ptr TaskPair::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !pending_; });
  return error_;
}

void TaskPair::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return pending_ || stop_; });
    if (stop_) return;
    // Set on every piece (not once): the caller's precision may change between runs.
    setGemmPrecision(precision_);
    lock.unlock();
    std::exception_ptr error;
    try {
      call_(work_);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    error_ = error;
    pending_ = false;
    done_.notify_one();
  }
}

}  // namespace cemrl::nn
