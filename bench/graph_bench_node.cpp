// The full lockstep loop (sim -> inference -> policy -> sim) in ticks/s and the
// transition-to-action latency p50/p99, observed from outside the graph, next to the
// in-process loop (Environment + TaskInference + Sac::act) on the same checkpoint in the
// same run. Started by bench/graph_bench.launch.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <vector>

#include <ros/ros.h>
#include <std_srvs/SetBool.h>

#include "cemrl/env/environment.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/model/task_inference.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/Transition.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Observer {
  std::mutex mutex;
  std::map<ros::Time, Clock::time_point> sent;  // transition stamp -> when it was seen
  std::vector<double> latency_us;
  int transitions = 0;
  bool measuring = false;

  void onTransition(const cemrl_ros::Transition::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    ++transitions;
    if (measuring && !msg->done && !msg->truncated) sent[msg->header.stamp] = Clock::now();
  }
  void onAction(const cemrl_ros::Action::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = sent.find(msg->header.stamp);
    if (it == sent.end()) return;
    latency_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - it->second).count());
    sent.erase(it);
  }
};

double inProcessRate(const std::string& checkpoint, int steps) {
  auto model = cemrl::CemrlModel::load(checkpoint);
  cemrl::Environment env(model->config().env);
  cemrl::TaskInference inference(model->encoder(), model->normalizer(), env.observationDim(),
                                 env.actionDim());
  const int O = env.observationDim(), D = model->config().encoder.latent_dim;
  Eigen::MatrixXf obs_z(O + D, 1);
  std::mt19937_64 rng(0);
  const cemrl::Transition* t = &env.reset(0);
  const auto start = Clock::now();
  for (int k = 0; k < steps; ++k) {
    obs_z.topRows(O) = t->next_state.cast<float>();
    obs_z.bottomRows(D) = inference.infer().z;
    const Eigen::VectorXd a = model->sac().act(obs_z, true, rng).cast<double>();
    t = &env.step(a);
    inference.observe(t->state.cast<float>(), t->action.cast<float>(),
                      static_cast<float>(t->reward), t->next_state.cast<float>());
    if (env.episodeOver()) {
      t = &env.reset(k);
      inference.reset();
    }
  }
  return steps / std::chrono::duration<double>(Clock::now() - start).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "graph_bench");
  ros::NodeHandle nh, pnh("~");
  const int warmup = pnh.param("warmup", 500);
  const int count = pnh.param("count", 5000);
  const std::string checkpoint = pnh.param<std::string>("checkpoint", "");
  Observer observer;
  ros::Subscriber ts = nh.subscribe("transition", 100, &Observer::onTransition, &observer,
                                    ros::TransportHints().tcpNoDelay());
  ros::Subscriber as = nh.subscribe("action", 100, &Observer::onAction, &observer,
                                    ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();
  auto received = [&] {
    std::lock_guard<std::mutex> lock(observer.mutex);
    return observer.transitions;
  };
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(120);
  while (ros::ok() && received() < warmup && ros::WallTime::now() < give_up) {
    ros::WallDuration(0.01).sleep();
  }
  {
    std::lock_guard<std::mutex> lock(observer.mutex);
    observer.measuring = true;
  }
  const int first = received();
  const auto start = Clock::now();
  while (ros::ok() && received() < first + count && ros::WallTime::now() < give_up) {
    ros::WallDuration(0.001).sleep();
  }
  const double rate = (received() - first) / std::chrono::duration<double>(Clock::now() - start).count();
  spinner.stop();
  // The baseline gets the CPU to itself: with the graph still stepping beside it, it
  // measured half its speed.
  std_srvs::SetBool pause;
  pause.request.data = true;
  if (!ros::service::call("sim/pause", pause)) ROS_WARN("could not pause sim: the in-process rate shares the CPU");
  ros::WallDuration(0.2).sleep();
  std::vector<double> latency;
  {
    std::lock_guard<std::mutex> lock(observer.mutex);
    latency = observer.latency_us;
  }
  const double in_process = inProcessRate(checkpoint, 20000);
  std::printf("full lockstep loop (sim -> inference -> policy -> sim): %.0f ticks/s (%d ticks)\n",
              rate, received() - first);
  std::printf("transition -> action latency, seen from outside: p50 %.0f us, p99 %.0f us (%zu)\n",
              percentile(latency, 0.5), percentile(latency, 0.99), latency.size());
  std::printf("in-process loop, same checkpoint, same run:           %.0f ticks/s\n", in_process);
  std::printf("ratio graph / in-process: %.3f\n", rate / in_process);
  ros::shutdown();
  return 0;
}
