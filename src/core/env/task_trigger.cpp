#include "cemrl/env/task_trigger.h"

namespace cemrl {

void TaskTrigger::reset(std::mt19937_64& rng) {
  steps_since_change_ = 0;
  changes_ = 0;
  interval_ = drawInterval(rng);
  positive_landmark_ = landmarkStep(rng);
  negative_landmark_ = -landmarkStep(rng);
}

void TaskTrigger::setConfig(const TriggerConfig& config, double x, std::mt19937_64& rng) {
  config.validate();
  config_ = config;
  steps_since_change_ = 0;
  interval_ = drawInterval(rng);
  positive_landmark_ = x + landmarkStep(rng);
  negative_landmark_ = x - landmarkStep(rng);
}

bool TaskTrigger::update(double x, std::mt19937_64& rng) {
  ++steps_since_change_;
  switch (config_.mode) {
    case TriggerMode::None:
    case TriggerMode::Command:
      return false;
    case TriggerMode::Time:
      if (steps_since_change_ < interval_) return false;
      steps_since_change_ = 0;
      interval_ = drawInterval(rng);
      ++changes_;
      return true;
    case TriggerMode::Location: {
      // Landmarks march outward on both sides: passing one moves it further out.
      const bool first = changes_ == 0;
      if (x > positive_landmark_ &&
          !(first && config_.first_landmark == LandmarkSide::Negative)) {
        positive_landmark_ += landmarkStep(rng);
        ++changes_;
        return true;
      }
      if (x < negative_landmark_ &&
          !(first && config_.first_landmark == LandmarkSide::Positive)) {
        negative_landmark_ -= landmarkStep(rng);
        ++changes_;
        return true;
      }
      return false;
    }
  }
  return false;
}

double TaskTrigger::landmarkStep(std::mt19937_64& rng) const {
  return config_.landmark_spacing +
         std::uniform_real_distribution<double>(0.0, config_.landmark_jitter)(rng);
}

int TaskTrigger::drawInterval(std::mt19937_64& rng) const {
  return std::uniform_int_distribution<int>(config_.min_interval_steps,
                                            config_.max_interval_steps)(rng);
}

}  // namespace cemrl
