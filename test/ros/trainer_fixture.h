#pragma once

// Helpers of the trainer rostests (trainer_live, trainer_bag): the trainer's latched
// checkpoint announcements, its ~save_checkpoint service and its diagnostics.

#include <stdlib.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>

#include "cemrl_ros/CheckpointInfo.h"
#include "cemrl_ros/SaveCheckpoint.h"

namespace trainer_test {

using cemrl_ros::CheckpointInfo;

// A fresh directory <tmp>/<prefix>XXXXXX.
inline std::string makeTempDir(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (!mkdtemp(buffer.data())) throw std::runtime_error("mkdtemp " + pattern + " failed");
  return buffer.data();
}

// Every CheckpointInfo announced on one trainer's latched `checkpoint` topic, in order.
class Checkpoints {
 public:
  Checkpoints(ros::NodeHandle nh, const std::string& topic) {
    sub_ = nh.subscribe(topic, 100, &Checkpoints::onInfo, this);
  }

  // The first announcement (from now back to the latched one) that satisfies `accept`.
  std::optional<CheckpointInfo> waitFor(const std::function<bool(const CheckpointInfo&)>& accept,
                                        double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<CheckpointInfo> found;
    cv_.wait_for(lock, std::chrono::duration<double>(timeout), [&] {
      for (const CheckpointInfo& info : log_) {
        if (accept(info)) {
          found = info;
          return true;
        }
      }
      return !ros::ok();
    });
    return found;
  }
  std::optional<CheckpointInfo> withVersion(uint32_t version, double timeout) {
    return waitFor([&](const CheckpointInfo& i) { return i.version == version; }, timeout);
  }

  std::optional<CheckpointInfo> latest() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (log_.empty()) return std::nullopt;
    return log_.back();
  }
  std::vector<CheckpointInfo> log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }

 private:
  void onInfo(const CheckpointInfo::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    log_.push_back(*msg);
    cv_.notify_all();
  }

  ros::Subscriber sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<CheckpointInfo> log_;
};

// The trainer's counters from its diagnostics (hardware id cemrl_trainer). `seq` counts
// the publications seen, so that a caller can wait for a fresh one.
struct TrainerDiag {
  uint64_t seq = 0;
  uint64_t received = 0, rejected = 0, skipped = 0, env_steps = 0, updates = 0;
};

class Diagnostics {
 public:
  // `node` is the trainer's node name without the leading slash (e.g. "trainer").
  Diagnostics(ros::NodeHandle nh, const std::string& node) : prefix_(node + ": ") {
    sub_ = nh.subscribe("/diagnostics", 100, &Diagnostics::onArray, this);
  }

  // The first publication after `after` (a seq), or nothing on timeout.
  std::optional<TrainerDiag> next(uint64_t after, double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                      [&] { return last_.seq > after || !ros::ok(); }) ||
        last_.seq <= after) {
      return std::nullopt;
    }
    return last_;
  }
  std::optional<TrainerDiag> next(double timeout) { return next(seq(), timeout); }

  // Waits until two successive publications agree on the received count: the trainer
  // has taken everything that was in flight. Returns the second one.
  std::optional<TrainerDiag> settled(double timeout) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    std::optional<TrainerDiag> before = next(timeout);
    while (before && ros::WallTime::now() < deadline) {
      std::optional<TrainerDiag> after = next(before->seq, (deadline - ros::WallTime::now()).toSec());
      if (after && after->received == before->received) return after;
      before = after;
    }
    return std::nullopt;
  }

  // Waits for a publication that satisfies `accept`.
  std::optional<TrainerDiag> waitFor(const std::function<bool(const TrainerDiag&)>& accept,
                                     double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                      [&] { return (last_.seq > 0 && accept(last_)) || !ros::ok(); })) {
      return std::nullopt;
    }
    return last_;
  }

  uint64_t seq() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_.seq;
  }
  // Keys expected but missing in a publication (empty when all were there).
  std::string missingKeys() {
    std::lock_guard<std::mutex> lock(mutex_);
    return missing_;
  }

 private:
  void onArray(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
    for (const auto& status : msg->status) {
      if (status.hardware_id != "cemrl_trainer" || status.name.rfind(prefix_, 0) != 0) continue;
      TrainerDiag d;
      std::string missing;
      auto read = [&](const char* key, uint64_t& out) {
        for (const auto& kv : status.values) {
          if (kv.key == key) {
            out = std::stoull(kv.value);
            return;
          }
        }
        missing += std::string(missing.empty() ? "" : ", ") + key;
      };
      read("received transitions", d.received);
      read("rejected transitions", d.rejected);
      read("skipped (reset markers, diverged)", d.skipped);
      read("env steps", d.env_steps);
      read("updates", d.updates);
      std::lock_guard<std::mutex> lock(mutex_);
      d.seq = last_.seq + 1;
      last_ = d;
      missing_ = missing;
      cv_.notify_all();
    }
  }

  std::string prefix_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  TrainerDiag last_;
  std::string missing_;
};

// Calls `service` (a cemrl_ros/SaveCheckpoint) once it exists; false if it never came or
// the call failed at the transport level.
inline bool callSave(const std::string& service, const std::string& path,
                     cemrl_ros::SaveCheckpoint::Response& res, double timeout) {
  if (!ros::service::waitForService(service, ros::Duration(timeout))) return false;
  cemrl_ros::SaveCheckpoint srv;
  srv.request.path = path;
  if (!ros::service::call(service, srv)) return false;
  res = srv.response;
  return true;
}

}  // namespace trainer_test
