#pragma once

// Counters every node keeps for its diagnostics, without ROS (unit-tested in
// test/unit/ros/test_node_counters.cpp): rejected messages with a throttle for their
// log line, and per-message latency over a diagnostics period.

#include <algorithm>
#include <cstdint>
#include <string>

namespace cemrl_ros {

// Messages of one kind refused by a node. The node keeps running on its last good
// state; the count and the last reason go to the diagnostics, a log line at most once
// per `warn_period` (per counter, so that one kind of fault cannot hide another).
class RejectCounter {
 public:
  explicit RejectCounter(double warn_period = 5.0) : warn_period_(warn_period) {}

  // Counts a rejection at `now` (s, any monotonic clock). True when the caller should
  // log it: the first one, then the first after each warn_period.
  bool reject(std::string reason, double now) {
    ++total_;
    last_ = std::move(reason);
    if (warned_ && now - last_warning_ < warn_period_) return false;
    warned_ = true;
    last_warning_ = now;
    return true;
  }
  uint64_t total() const { return total_; }
  // The last reason, or "(none)".
  std::string last() const { return last_.empty() ? std::string("(none)") : last_; }
  // Rejections since the previous call (the diagnostics period's).
  uint64_t takePeriod() {
    const uint64_t n = total_ - at_report_;
    at_report_ = total_;
    return n;
  }

 private:
  double warn_period_;
  uint64_t total_ = 0, at_report_ = 0;
  std::string last_;
  bool warned_ = false;
  double last_warning_ = 0.0;
};

// Latency of the messages of one diagnostics period (mean, max), and the max since start.
class LatencyStats {
 public:
  void add(double seconds) {
    sum_ += seconds;
    ++count_;
    max_ = std::max(max_, seconds);
    max_ever_ = std::max(max_ever_, seconds);
  }
  double meanMs() const { return count_ > 0 ? 1e3 * sum_ / static_cast<double>(count_) : 0.0; }
  double maxMs() const { return 1e3 * max_; }
  double maxEverMs() const { return 1e3 * max_ever_; }
  uint64_t count() const { return count_; }
  // Starts the next period (after a report).
  void startPeriod() {
    sum_ = max_ = 0.0;
    count_ = 0;
  }

 private:
  double sum_ = 0.0, max_ = 0.0, max_ever_ = 0.0;
  uint64_t count_ = 0;
};

}  // namespace cemrl_ros
