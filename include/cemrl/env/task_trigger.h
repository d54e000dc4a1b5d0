#pragma once

#include <random>

#include "cemrl/env/env_config.h"

namespace cemrl {

// Decides when the task changes inside an episode (paper section 6: trigger by time or
// by location, randomised per episode so the changes cannot be memorised). Commands
// are handled by Environment::setTask, on top of any mode.
class TaskTrigger {
 public:
  explicit TaskTrigger(const TriggerConfig& config) : config_(config) {}

  // New episode: draws the first interval or the first landmarks.
  void reset(std::mt19937_64& rng);
  // After each step, with the torso's forward position x (m). True when the task must
  // change before the next step; the next interval or landmark is drawn then. Until the
  // first change, a landmark on the side config.first_landmark excludes does not count.
  bool update(double x, std::mt19937_64& rng);
  // A new mode, intervals or landmark spacing while an episode runs (a live
  // reconfiguration): validated first (std::invalid_argument, the old config kept), then
  // the next change is drawn under it from where the robot is: a time trigger counts its
  // new interval from this step, a location trigger puts its landmarks one new spacing
  // ahead of and behind the torso's forward position x (m). The episode's change count
  // stays, so config.first_landmark still only rules the episode's first change.
  void setConfig(const TriggerConfig& config, double x, std::mt19937_64& rng);

  double nextPositiveLandmark() const { return positive_landmark_; }
  double nextNegativeLandmark() const { return negative_landmark_; }
  int stepsUntilChange() const { return interval_ - steps_since_change_; }
  const TriggerConfig& config() const { return config_; }

 private:
  double landmarkStep(std::mt19937_64& rng) const;
  int drawInterval(std::mt19937_64& rng) const;

  TriggerConfig config_;
  int interval_ = 0;
  int steps_since_change_ = 0;
  int changes_ = 0;  // this episode's
  double positive_landmark_ = 0.0;
  double negative_landmark_ = 0.0;
};

}  // namespace cemrl
