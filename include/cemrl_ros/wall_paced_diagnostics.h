#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

namespace cemrl_ros {

// diagnostic_updater::Updater paced by the wall clock: update() publishes at most once
// per ~diagnostic_period (s, default 1.0) of wall time. Updater::update() compares
// ros::Time, which under /use_sim_time in lockstep runs 100x faster than the wall clock
// (or stands still while a sim is paused), so the diagnostics would flood /diagnostics
// or stop; a person and an aggregator read them in wall time.
class WallPacedDiagnostics : public diagnostic_updater::Updater {
 public:
  using diagnostic_updater::Updater::Updater;

  // Hides Updater::update() (not virtual): call it on this type.
  void update() {
    const ros::WallTime now = ros::WallTime::now();
    if (now < next_) return;
    force_update();  // re-reads ~diagnostic_period
    next_ = now + ros::WallDuration(getPeriod());
  }

 private:
  ros::WallTime next_;
};

}  // namespace cemrl_ros
