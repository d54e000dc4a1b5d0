#include "cemrl/env/env_config.h"

#include <dlfcn.h>  // dladdr: where packageDir() itself was loaded from

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "cemrl/env/task_set.h"
#include "cemrl/io/config_reader.h"

namespace cemrl {

std::string toString(TriggerMode mode) {
  switch (mode) {
    case TriggerMode::None: return "none";
    case TriggerMode::Time: return "time";
    case TriggerMode::Location: return "location";
    case TriggerMode::Command: return "command";
  }
  throw std::logic_error("unhandled TriggerMode");
}

TriggerMode triggerModeFromString(const std::string& name) {
  if (name == "none") return TriggerMode::None;
  if (name == "time") return TriggerMode::Time;
  if (name == "location") return TriggerMode::Location;
  if (name == "command") return TriggerMode::Command;
  throw std::invalid_argument("unknown trigger mode '" + name +
                              "' (known: none, time, location, command)");
}

std::string toString(LandmarkSide side) {
  switch (side) {
    case LandmarkSide::Either: return "either";
    case LandmarkSide::Positive: return "positive";
    case LandmarkSide::Negative: return "negative";
  }
  throw std::logic_error("unhandled LandmarkSide");
}

LandmarkSide landmarkSideFromString(const std::string& name) {
  if (name == "either") return LandmarkSide::Either;
  if (name == "positive") return LandmarkSide::Positive;
  if (name == "negative") return LandmarkSide::Negative;
  throw std::invalid_argument("unknown landmark side '" + name +
                              "' (known: either, positive, negative)");
}

std::vector<TaskFamily> TaskSetConfig::baseTasks() const {
  return base_tasks.empty() ? std::vector<TaskFamily>{family} : base_tasks;
}

int TaskSetConfig::baseTaskIndex(TaskFamily f) const {
  const auto all = baseTasks();
  const auto it = std::find(all.begin(), all.end(), f);
  return it == all.end() ? -1 : static_cast<int>(it - all.begin());
}

bool TaskSetConfig::includes(TaskFamily f) const {
  const auto all = baseTasks();
  return std::find(all.begin(), all.end(), f) != all.end();
}

std::string toString(NoiseDistribution distribution) {
  switch (distribution) {
    case NoiseDistribution::Normal: return "normal";
    case NoiseDistribution::Uniform: return "uniform";
  }
  throw std::logic_error("unhandled NoiseDistribution");
}

NoiseDistribution noiseDistributionFromString(const std::string& name) {
  if (name == "normal") return NoiseDistribution::Normal;
  if (name == "uniform") return NoiseDistribution::Uniform;
  throw std::invalid_argument("unknown noise distribution '" + name +
                              "' (known: normal, uniform)");
}

TriggerConfig TriggerConfig::fromYaml(const YAML::Node& node, const std::string& where,
                                      const TriggerConfig& defaults) {
  TriggerConfig c = defaults;
  ConfigReader r(node, where);
  c.mode = triggerModeFromString(r.get("mode", toString(c.mode)));
  c.min_interval_steps = r.get("min_interval_steps", c.min_interval_steps);
  c.max_interval_steps = r.get("max_interval_steps", c.max_interval_steps);
  c.landmark_spacing = r.get("landmark_spacing", c.landmark_spacing);
  c.landmark_jitter = r.get("landmark_jitter", c.landmark_jitter);
  try {
    c.first_landmark =
        landmarkSideFromString(r.get("first_landmark", toString(c.first_landmark)));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("config " + where + ".first_landmark: " + e.what());
  }
  r.finish();
  return c;
}

void TriggerConfig::validate() const {
  if (min_interval_steps < 1 || max_interval_steps < min_interval_steps) {
    throw std::invalid_argument(
        "trigger needs 1 <= min_interval_steps <= max_interval_steps (got " +
        std::to_string(min_interval_steps) + " and " + std::to_string(max_interval_steps) + ")");
  }
  if (!(landmark_spacing > 0) || !(landmark_jitter >= 0) || !std::isfinite(landmark_spacing) ||
      !std::isfinite(landmark_jitter)) {
    throw std::invalid_argument(
        "trigger needs finite landmark_spacing > 0 and landmark_jitter >= 0 (got " +
        std::to_string(landmark_spacing) + " m and " + std::to_string(landmark_jitter) + " m)");
  }
}

bool operator==(const TriggerConfig& a, const TriggerConfig& b) {
  return a.mode == b.mode && a.min_interval_steps == b.min_interval_steps &&
         a.max_interval_steps == b.max_interval_steps &&
         a.landmark_spacing == b.landmark_spacing && a.landmark_jitter == b.landmark_jitter &&
         a.first_landmark == b.first_landmark;
}

std::string TriggerConfig::describe() const {
  // %g: 10 rather than 10.000000.
  auto number = [](double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return std::string(buffer);
  };
  switch (mode) {
    case TriggerMode::Time:
      return "time, every " + std::to_string(min_interval_steps) + "-" +
             std::to_string(max_interval_steps) + " steps";
    case TriggerMode::Location:
      return "location, every " + number(landmark_spacing) + " + U[0, " +
             number(landmark_jitter) + "] m";
    case TriggerMode::None:
    case TriggerMode::Command:
      return toString(mode);
  }
  return toString(mode);
}

EnvConfig EnvConfig::fromYaml(const YAML::Node& env) {
  EnvConfig c;
  ConfigReader r(env, "env");
  c.robot = r.get("robot", c.robot);
  c.model_file = r.get("model_file", c.model_file);
  c.episode_length = r.get("episode_length", c.episode_length);
  c.frame_skip = r.get("frame_skip", c.frame_skip);
  c.ctrl_cost_weight = r.get("ctrl_cost_weight", c.ctrl_cost_weight);
  c.direction_reward_weight = r.get("direction_reward_weight", c.direction_reward_weight);
  c.alive_bonus = r.get("alive_bonus", c.alive_bonus);
  c.contact_cost_weight = r.get("contact_cost_weight", c.contact_cost_weight);
  c.healthy_z_range = r.get("healthy_z_range", c.healthy_z_range);
  c.terminate_when_unhealthy = r.get("terminate_when_unhealthy", c.terminate_when_unhealthy);
  c.observe_forward_position = r.get("observe_forward_position", c.observe_forward_position);

  ConfigReader noise(r.child("reset_noise"), "env.reset_noise");
  c.reset_noise_qpos = noise.get("qpos", c.reset_noise_qpos);
  c.reset_noise_qvel = noise.get("qvel", c.reset_noise_qvel);
  try {
    c.reset_noise_qvel_distribution = noiseDistributionFromString(
        noise.get("qvel_distribution", toString(c.reset_noise_qvel_distribution)));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("config env.reset_noise.qvel_distribution: ") +
                                e.what());
  }
  noise.finish();

  ConfigReader tasks(r.child("tasks"), "env.tasks");
  const std::string family = tasks.get("family", std::string());
  const YAML::Node base_tasks = tasks.child("base_tasks");
  if (base_tasks && !base_tasks.IsNull()) {
    if (!family.empty()) {
      throw std::invalid_argument("config env.tasks: give either family or base_tasks");
    }
    if (!base_tasks.IsSequence() || base_tasks.size() == 0) {
      throw std::invalid_argument("config env.tasks.base_tasks must be a non-empty list of "
                                  "task families");
    }
    for (const auto& name : tasks.get("base_tasks", std::vector<std::string>())) {
      try {
        c.tasks.base_tasks.push_back(taskFamilyFromString(name));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("config env.tasks.base_tasks: ") + e.what());
      }
    }
    c.tasks.family = c.tasks.base_tasks.front();
    // One base task is just that family.
    if (c.tasks.base_tasks.size() == 1) c.tasks.base_tasks.clear();
  } else if (!family.empty()) {
    try {
      c.tasks.family = taskFamilyFromString(family);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("config env.tasks.family: ") + e.what());
    }
  }
  c.tasks.low = tasks.get("low", c.tasks.low);
  c.tasks.high = tasks.get("high", c.tasks.high);
  c.tasks.num_train = tasks.get("num_train", c.tasks.num_train);
  c.tasks.num_test = tasks.get("num_test", c.tasks.num_test);
  c.tasks.seed = tasks.get("seed", c.tasks.seed);
  c.tasks.start_task = tasks.get("start_task", c.tasks.start_task);
  tasks.finish();

  c.trigger = TriggerConfig::fromYaml(r.child("trigger"), "env.trigger", c.trigger);

  r.finish();
  c.validate();
  return c;
}

void EnvConfig::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("config env: " + what);
  };
  if (episode_length < 1) fail("episode_length must be >= 1");
  if (frame_skip < 1) fail("frame_skip must be >= 1");
  if (!(ctrl_cost_weight >= 0)) fail("ctrl_cost_weight must be >= 0");
  if (!std::isfinite(ctrl_cost_weight)) fail("ctrl_cost_weight must be finite");
  if (!std::isfinite(direction_reward_weight) || !(direction_reward_weight > 0)) {
    fail("direction_reward_weight must be finite and > 0");
  }
  if (!std::isfinite(alive_bonus)) fail("alive_bonus must be finite");
  if (!std::isfinite(contact_cost_weight) || !(contact_cost_weight >= 0)) {
    fail("contact_cost_weight must be finite and >= 0");
  }
  if (!healthy_z_range.empty() &&
      (healthy_z_range.size() != 2 || std::isnan(healthy_z_range[0]) ||
       std::isnan(healthy_z_range[1]) || !(healthy_z_range[0] < healthy_z_range[1]))) {
    fail("healthy_z_range must be [low, high] with low < high (or absent)");
  }
  if (!(reset_noise_qpos >= 0) || !(reset_noise_qvel >= 0)) fail("reset_noise must be >= 0");
  if (tasks.includes(TaskFamily::GoalVelocity) && !(tasks.low <= tasks.high)) {
    fail("tasks.low must be <= tasks.high");
  }
  if (!tasks.base_tasks.empty()) {
    if (tasks.base_tasks.front() != tasks.family) {
      fail("tasks.family must be the first of tasks.base_tasks");
    }
    for (size_t i = 0; i < tasks.base_tasks.size(); ++i) {
      for (size_t j = 0; j < i; ++j) {
        if (tasks.base_tasks[i] == tasks.base_tasks[j]) {
          fail("tasks.base_tasks lists " + toString(tasks.base_tasks[i]) + " twice");
        }
      }
    }
  }
  if (tasks.start_task < -1) fail("tasks.start_task must be -1 (drawn) or a task index");
  if (tasks.start_task >= 0) {
    int in_both = 0;
    for (TaskFamily f : tasks.baseTasks()) in_both += TaskSet::fixedTaskCount(f);
    if (tasks.includes(TaskFamily::GoalVelocity)) {
      in_both += std::min(tasks.num_train, tasks.num_test);
    }
    if (tasks.start_task >= in_both) {
      fail("tasks.start_task " + std::to_string(tasks.start_task) + " is not a task of both "
           "splits (" + std::to_string(in_both) + " tasks)");
    }
  }
  // Every task of both sets is drawn when the environment is built.
  constexpr int kMaxTasks = 1000000;
  if (tasks.num_train < 1 || tasks.num_test < 1 || tasks.num_train > kMaxTasks ||
      tasks.num_test > kMaxTasks) {
    fail("tasks.num_train/num_test must be in [1, " + std::to_string(kMaxTasks) + "]");
  }
  try {
    trigger.validate();
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

std::string EnvConfig::resolvedModelFile() const {
  if (!model_file.empty() && model_file.front() == '/') return model_file;
  if (!model_file.empty()) return packageDir() + "/" + model_file;
  return packageDir() + "/models/" + robot + ".xml";
}

namespace {

// A package root holds both models/ (every Environment) and config/ (configPath());
// devel/share/cemrl_ros exists too but holds only catkin's cmake files, so existence
// alone would pick it.
bool isPackageRoot(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir / "models", ec) &&
         std::filesystem::is_directory(dir / "config", ec);
}

}  // namespace

std::string packageDir() {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("CEMRL_PACKAGE_DIR")) {
    // An explicit choice is never second-guessed by a fallback, but a typo must not
    // surface later as a model that "cannot be loaded" from a path nobody chose.
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      throw std::runtime_error(std::string("CEMRL_PACKAGE_DIR='") + dir +
                               "' is not a directory (unset it to use the installed or "
                               "source package)");
    }
    return dir;
  }
  // The install space (catkin_make install, a Debian package): the binaries carry no
  // path of it (it may be copied or relocated), so find share/cemrl_ros from where the
  // code runs. Two anchors: the shared library holding this function (dladdr: right
  // for nodes, tools and nodelets alike, whose executable is nodelet's own), and the
  // executable (/proc/self/exe: right when the core is linked statically). A library
  // sits in PREFIX/lib, an executable in PREFIX/lib/cemrl_ros; the core stays ROS-free,
  // so this is catkin's layout rather than ros::package.
  std::vector<fs::path> binaries;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&packageDir), &info) != 0 && info.dli_fname != nullptr &&
      info.dli_fname[0] != '\0') {
    std::error_code ec;
    const fs::path lib = fs::absolute(info.dli_fname, ec);
    if (!ec) binaries.push_back(lib);
  }
  {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) binaries.push_back(exe);
  }
  std::vector<fs::path> tried;
  for (const fs::path& binary : binaries) {
    for (const char* up : {"..", "../.."}) {
      const fs::path share = (binary.parent_path() / up / "share" / "cemrl_ros").lexically_normal();
      if (std::find(tried.begin(), tried.end(), share) != tried.end()) continue;
      tried.push_back(share);
      if (isPackageRoot(share)) return share.string();
    }
  }
  // Last, the source tree this was built from: the devel space and the unit tests.
  const fs::path source = CEMRL_PACKAGE_DIR;
  tried.push_back(source);
  if (isPackageRoot(source)) return source.string();
  std::string where;
  for (const fs::path& dir : tried) where += (where.empty() ? "" : ", ") + dir.string();
  throw std::runtime_error(
      "cemrl_ros package directory (models/ and config/) not found: CEMRL_PACKAGE_DIR is "
      "unset and none of these holds both: " + where +
      "; install the package (catkin_make install) or set CEMRL_PACKAGE_DIR");
}

}  // namespace cemrl
