#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "cemrl/env/task.h"

namespace cemrl {

// How the training and test task sets are drawn (docs/training.md, Environments).
struct TaskSetConfig {
  TaskFamily family = TaskFamily::GoalVelocity;
  // More than one base task (cheetah-mixed-tasks): all of them, `family` first. Empty:
  // `family` alone. YAML takes either `family` or `base_tasks`.
  std::vector<TaskFamily> base_tasks;
  double low = 0.5;   // goal velocity range, m/s (unused for directions)
  double high = 3.0;
  int num_train = 100;  // goal velocities per split (the other families' tasks are fixed)
  int num_test = 30;
  uint64_t seed = 1;  // task sets are a function of this seed alone
  // Index (in both splits) of the task every episode starts with; -1: drawn. Commands
  // and triggers still change it (cheetah-continual-dir: 0, forward).
  int start_task = -1;

  std::vector<TaskFamily> baseTasks() const;
  // The family's place in baseTasks() (a task's base task, the class it is supervised
  // with), or -1.
  int baseTaskIndex(TaskFamily f) const;
  bool mixed() const { return base_tasks.size() > 1; }
  bool includes(TaskFamily f) const;
};

enum class TriggerMode { None, Time, Location, Command };
std::string toString(TriggerMode mode);
TriggerMode triggerModeFromString(const std::string& name);

// Which landmark may make the first change of an episode (location trigger); after
// it, both sides count. Positive: the backward landmark is dead until the robot has
// reached the one ahead (cheetah-continual-dir).
enum class LandmarkSide { Either, Positive, Negative };
std::string toString(LandmarkSide side);
LandmarkSide landmarkSideFromString(const std::string& name);

// When the task changes inside an episode. Randomised per episode from the episode seed.
struct TriggerConfig {
  TriggerMode mode = TriggerMode::Location;
  int min_interval_steps = 100;  // time trigger: steps between changes, uniform
  int max_interval_steps = 300;
  double landmark_spacing = 10.0;  // location trigger: m between landmarks
  double landmark_jitter = 5.0;    // m, U[0, jitter] added to each spacing
  LandmarkSide first_landmark = LandmarkSide::Either;

  // Keys of a trigger mapping; missing ones keep the values of `defaults`.
  static TriggerConfig fromYaml(const YAML::Node& node, const std::string& where,
                                const TriggerConfig& defaults);
  // Throws std::invalid_argument, naming the field and its value, for intervals outside
  // 1 <= min_interval_steps <= max_interval_steps or landmark_spacing <= 0,
  // landmark_jitter < 0 (or NaN).
  void validate() const;
  // "time, 100-300 steps", "location, every 10 + U[0, 5] m", "none", "command".
  std::string describe() const;
};

// Field by field (a live reconfiguration sets only a trigger that changed).
bool operator==(const TriggerConfig& a, const TriggerConfig& b);

// How the reset noise on qvel is drawn.
enum class NoiseDistribution { Normal, Uniform };
std::string toString(NoiseDistribution distribution);
NoiseDistribution noiseDistributionFromString(const std::string& name);

struct EnvConfig {
  std::string robot = "half_cheetah";
  // MJCF path, relative ones against the package root; empty: models/<robot>.xml.
  std::string model_file;
  int episode_length = 800;  // steps, then the episode is truncated
  int frame_skip = 5;        // physics steps per env step
  double ctrl_cost_weight = 0.05;
  // Reward terms on top of the task's and the control cost (docs/training.md, Environments). The
  // defaults add nothing (half_cheetah); walker2d, hopper and ant set them.
  double direction_reward_weight = 1.0;  // direction tasks: weight * dir * v_x (ant: 10)
  double alive_bonus = 0.0;              // added every step (walker2d, hopper, ant: 1)
  double contact_cost_weight = 0.0;      // times clippedContactForceSquares (ant: 5e-4)
  // Torso height range (m) of the robot's healthy-state check, [low, high]; empty: the
  // robot's own (model_facts.md). Only for robots with a check (not half_cheetah).
  std::vector<double> healthy_z_range;
  // false: an unhealthy state does not end the episode (the released env classes'
  // default, termination_possible False), and the alive bonus is paid on healthy steps
  // only (as gym's v3 envs), so that lying on the floor does not earn it.
  bool terminate_when_unhealthy = true;
  // false: leave the torso's forward position (x, which grows without bound as the
  // robot runs) out of the observation. The released layout has it; a policy then
  // meets ever larger, unseen inputs exactly when it gets faster.
  bool observe_forward_position = true;
  double reset_noise_qpos = 0.1;  // qpos += U(-c, c)
  double reset_noise_qvel = 0.1;  // qvel += c * N(0, 1), or U(-c, c) with Uniform
  NoiseDistribution reset_noise_qvel_distribution = NoiseDistribution::Normal;
  TaskSetConfig tasks;
  TriggerConfig trigger;

  // Reads the `env` mapping of a config file. Unknown keys and bad values throw
  // std::invalid_argument naming the key; missing keys keep the defaults above.
  static EnvConfig fromYaml(const YAML::Node& env);
  // Throws std::invalid_argument on inconsistent values.
  void validate() const;
  std::string resolvedModelFile() const;
};

// Package root (models/, config/, weights/), the first of: $CEMRL_PACKAGE_DIR (must be a
// directory); PREFIX/share/cemrl_ros of the install space this code runs from (found from
// libcemrl_core's or the executable's location: PREFIX/lib, PREFIX/lib/cemrl_ros) if it
// holds models/ and config/; the source dir of the build (devel space, tests). Throws,
// naming every place it looked, when none holds them.
std::string packageDir();

}  // namespace cemrl
