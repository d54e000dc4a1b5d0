// cemrl_probe --config <name|yaml> [--policy zero|random|constant|sine] [--amplitude A]
//             [--period S] [--episodes N] [--seed S] [--task P] [--family F]
//             [--set key=value ...] [--pose joint=value ...] [--trace csv]
// Runs a config's environment (no learning, no checkpoint) under an open-loop action
// and prints, per episode, how long it lived, why it ended and the reward split into
// its terms: task (-|v - goal|, dir * v, ...), control cost, alive bonus, contact cost.
// For diagnosing a reward or a termination before spending compute on training
// (issue 42): does the robot fall at once under zero or random actions, what does
// standing still pay per step against moving. --set overrides env keys of the config,
// e.g. --set alive_bonus=1 --set 'healthy_z_range=[0.3, 10]'. --pose starts every episode
// from the reset state with those joints set (rad, m), lowered or raised onto the floor
// (planar robots: rootz): what a posture pays, e.g. the half-cheetah reared up for stand-up.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "guarded_main.h"

#include "cemrl/config/config_lookup.h"
#include "cemrl/env/environment.h"
#include "cemrl/env/robot.h"
#include "cemrl/io/config_reader.h"

namespace {

struct Terms {
  double task = 0, ctrl = 0, alive = 0, contact = 0, total = 0;
};

// Why the last state is unhealthy, in words; "" while it is healthy.
std::string unhealthyReason(cemrl::Environment& env) {
  const cemrl::Robot& robot = env.robot();
  const cemrl::MujocoSim& sim = env.sim();
  if (!robot.hasHealthCheck() || robot.healthy(sim)) return "";
  const mjData* d = sim.data();
  if (robot.name() == "ant") return "z=" + std::to_string(d->qpos[2]);
  const double z = d->qpos[sim.qposAddress("rootz")];
  const double angle = d->qpos[sim.qposAddress("rooty")];
  if (!(z > robot.healthyZLow() && z < robot.healthyZHigh())) return "z=" + std::to_string(z);
  // The angle limits are the robots' own (hopper 0.2 rad, walker2d 1 rad).
  const double max_angle = robot.name() == "hopper" ? 0.2 : 1.0;
  if (!(std::abs(angle) < max_angle)) return "angle=" + std::to_string(angle);
  return "state";  // the hopper's |s[2:]| < 100 or a non-finite value
}

// The torso's pitch (planar robots: the rooty angle) or, for the ant, the z component of
// its up axis (1 upright, < 0 turned over).
double attitude(const cemrl::Environment& env) {
  const mjData* d = env.sim().data();
  if (env.robot().name() == "ant") {
    const double qx = d->qpos[4], qy = d->qpos[5];
    return 1.0 - 2.0 * (qx * qx + qy * qy);
  }
  return d->qpos[env.sim().qposAddress("rooty")];
}

double torsoHeight(const cemrl::Environment& env) {
  const mjData* d = env.sim().data();
  if (env.robot().name() == "ant") return d->qpos[2];
  return d->qpos[env.sim().qposAddress("rootz")];
}

// Height of the lowest point of the robot's capsules and spheres above the floor (m).
double lowestPoint(const cemrl::MujocoSim& sim) {
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  double low = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;  // the floor and other world geoms
    const double z = d->geom_xpos[3 * g + 2], r = m->geom_size[3 * g];
    if (m->geom_type[g] == mjGEOM_SPHERE) low = std::min(low, z - r);
    // A capsule's axis is its local z: xmat's last row, third column, is its world z.
    if (m->geom_type[g] == mjGEOM_CAPSULE) {
      low = std::min(low, z - m->geom_size[3 * g + 1] * std::abs(d->geom_xmat[9 * g + 8]) - r);
    }
  }
  return low;
}

// Sets the --pose joints on the reset state and puts the robot on the floor by its
// height joint (rootz; the ant's free joint z).
void applyPose(cemrl::Environment& env, const std::vector<std::pair<std::string, double>>& pose) {
  cemrl::MujocoSim& sim = env.sim();
  mjData* d = sim.data();
  std::fill(d->qvel, d->qvel + sim.model()->nv, 0.0);
  for (const auto& [joint, value] : pose) d->qpos[sim.qposAddress(joint)] = value;
  const int zadr = env.robot().name() == "ant" ? 2 : sim.qposAddress("rootz");
  sim.forward();
  d->qpos[zadr] -= lowestPoint(sim);
  sim.forward();
}

int run(int argc, char** argv) {
  CLI::App app{"Run an environment under open-loop actions; print lifetimes and reward terms."};
  std::string config_path, policy = "zero", trace_path, family;
  std::vector<std::string> sets;
  int episodes = 5;
  uint64_t seed = 1;
  double amplitude = 1.0, period = 0.5, task_param = std::nan("");
  app.add_option("--config", config_path,
                 "config name (config/NAME.yaml) or YAML file; its env mapping is used")
      ->required();
  app.add_option("--policy", policy,
                 "zero; random: U(-A, A) per joint and step; constant: A on every joint; "
                 "sine: A sin(2 pi t / period + phase_i), phases spread over the joints")
      ->check(CLI::IsMember({"zero", "random", "constant", "sine"}));
  app.add_option("--amplitude", amplitude, "A, in [-1, 1] action units");
  app.add_option("--period", period, "sine period, s")->check(CLI::PositiveNumber);
  app.add_option("--episodes", episodes, "episodes")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the first episode (then +1 per episode)");
  app.add_option("--task", task_param,
                 "task parameter (goal velocity, direction +1/-1, rollover +1/-1, stand-up 0); "
                 "default: drawn from the training tasks");
  app.add_option("--family", family,
                 "task family of --task (default: the config's first base task)");
  app.add_option("--set", sets, "override an env key: key=value (YAML value)");
  std::vector<std::string> pose_args;
  app.add_option("--pose", pose_args, "start posture: joint=value (rad or m), on the floor");
  app.add_option("--trace", trace_path, "write every step's terms to this CSV");
  CLI11_PARSE(app, argc, argv);

  config_path = cemrl::configPath(config_path);
  YAML::Node root = cemrl::loadYamlFile(config_path);
  YAML::Node env_node = root["env"] ? root["env"] : root;
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--set wants key=value, got " + s);
    env_node[s.substr(0, eq)] = YAML::Load(s.substr(eq + 1));
  }
  const cemrl::EnvConfig config = cemrl::EnvConfig::fromYaml(env_node);
  cemrl::Environment env(config);
  std::vector<std::pair<std::string, double>> pose;
  for (const std::string& s : pose_args) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--pose wants joint=value, got " + s);
    pose.emplace_back(s.substr(0, eq), std::stod(s.substr(eq + 1)));
  }

  std::optional<cemrl::Task> task;
  if (!std::isnan(task_param)) {
    const cemrl::TaskFamily f =
        family.empty() ? config.tasks.baseTasks().front() : cemrl::taskFamilyFromString(family);
    task = cemrl::Task{f, -1, {task_param}};
  }
  std::ofstream trace;
  if (!trace_path.empty()) {
    trace.open(trace_path);
    if (!trace) throw std::runtime_error("cannot write '" + trace_path + "'");
    trace.precision(10);  // the terms add up to the reward to 1e-9, not 1e-6
    trace << "episode,step,task_param,forward_velocity,height,attitude,reward,task,ctrl,"
             "alive,contact,healthy,done\n";
  }

  const int nu = env.actionDim();
  std::printf("%s (%s), %d actions, dt %.3f s, %d steps per episode, policy %s (A %.2f",
              config_path.c_str(), config.robot.c_str(), nu, env.dt(), config.episode_length,
              policy.c_str(), amplitude);
  if (policy == "sine") std::printf(", period %.2f s", period);
  std::printf(")\nreward weights: ctrl %g, alive %g, contact %g, direction %g; terminate %s\n",
              config.ctrl_cost_weight, config.alive_bonus, config.contact_cost_weight,
              config.direction_reward_weight, config.terminate_when_unhealthy ? "yes" : "no");
  std::printf("%4s %-22s %5s %-18s %7s %8s | per step: %7s %7s %6s %8s %7s | %11s %8s\n", "ep",
              "task", "steps", "end", "mean_v", "return", "task", "ctrl", "alive", "contact",
              "total", "height", "attitude");

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double sum_steps = 0, sum_return = 0, sum_v = 0;
  // The ant's steps upside down (up axis below the horizontal) and how many of them the
  // health check still calls healthy: a turned-over ant that earns the alive bonus.
  long upside_down = 0, upside_down_healthy = 0;
  Terms all;
  long all_steps = 0;
  Eigen::VectorXd action(nu);
  for (int e = 0; e < episodes; ++e) {
    const cemrl::Transition* t = &env.reset(seed + e, task);
    const cemrl::Task episode_task = t->task;
    if (!pose.empty()) {
      applyPose(env, pose);
      std::printf("     pose: torso height %.3f m, attitude %+.3f, healthy %s\n", torsoHeight(env),
                  attitude(env), env.robot().healthy(env.sim()) ? "yes" : "no");
    }
    Terms sum;
    double x0 = env.robot().forwardPosition(env.sim()), h_min = torsoHeight(env), h_max = h_min;
    double att_min = attitude(env), att_max = att_min;
    std::string end = "truncated";
    int steps = 0;
    while (!env.episodeOver()) {
      const double time = steps * env.dt();
      for (int i = 0; i < nu; ++i) {
        if (policy == "zero") action[i] = 0.0;
        else if (policy == "random") action[i] = amplitude * uniform(rng);
        else if (policy == "constant") action[i] = amplitude;
        else action[i] = amplitude * std::sin(2 * M_PI * time / period + 2 * M_PI * i / nu);
      }
      const cemrl::Task acting = env.currentTask();
      t = &env.step(action);
      ++steps;
      const bool healthy = env.robot().healthy(env.sim());
      // The same terms as Environment::reward, each on its own; task = the rest, so
      // the four add up to the reward the learner sees.
      Terms s;
      s.ctrl = config.ctrl_cost_weight * t->action.squaredNorm();
      s.alive = config.alive_bonus != 0.0 && (healthy || config.terminate_when_unhealthy)
                    ? config.alive_bonus : 0.0;
      s.contact = config.contact_cost_weight != 0.0
                      ? config.contact_cost_weight * cemrl::clippedContactForceSquares(env.sim())
                      : 0.0;
      s.total = t->reward;
      s.task = s.total + s.ctrl - s.alive + s.contact;
      sum.task += s.task; sum.ctrl += s.ctrl; sum.alive += s.alive; sum.contact += s.contact;
      sum.total += s.total;
      const double h = torsoHeight(env), att = attitude(env);
      h_min = std::min(h_min, h); h_max = std::max(h_max, h);
      att_min = std::min(att_min, att); att_max = std::max(att_max, att);
      if (env.robot().name() == "ant" && att < 0) {
        ++upside_down;
        upside_down_healthy += healthy;
      }
      if (trace.is_open()) {
        trace << e << ',' << steps << ',' << acting.params[0] << ',' << t->forward_velocity << ','
              << h << ',' << att << ',' << s.total << ',' << s.task << ',' << s.ctrl << ','
              << s.alive << ',' << s.contact << ',' << healthy << ',' << t->done << '\n';
      }
      if (t->diverged) end = "diverged";
      else if (t->done) end = "unhealthy " + unhealthyReason(env);
    }
    const double mean_v = (t->forward_position - x0) / (steps * env.dt());
    const double n = std::max(steps, 1);
    std::printf("%4d %-22s %5d %-18s %7.3f %8.1f | %18.3f %7.3f %6.2f %8.4f %7.3f | %5.2f-%5.2f "
                "%+.2f..%+.2f\n",
                e, episode_task.describe().c_str(), steps, end.c_str(), mean_v, sum.total,
                sum.task / n, -sum.ctrl / n, sum.alive / n, -sum.contact / n, sum.total / n,
                h_min, h_max, att_min, att_max);
    sum_steps += steps; sum_return += sum.total; sum_v += mean_v;
    all.task += sum.task; all.ctrl += sum.ctrl; all.alive += sum.alive;
    all.contact += sum.contact; all.total += sum.total;
    all_steps += steps;
  }
  const double n = std::max<long>(all_steps, 1);
  std::printf("mean of %d: %.1f steps, mean_v %.3f m/s, return %.1f; per step: task %.3f, "
              "ctrl %.3f, alive %.2f, contact %.4f, total %.3f\n",
              episodes, sum_steps / episodes, sum_v / episodes, sum_return / episodes,
              all.task / n, -all.ctrl / n, all.alive / n, -all.contact / n, all.total / n);
  if (env.robot().name() == "ant") {
    std::printf("upside down (torso's up axis below the horizontal): %ld of %ld steps, %ld of "
                "them healthy\n", upside_down, all_steps, upside_down_healthy);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cemrl::tools::guardedMain("cemrl_probe", run, argc, argv); }
