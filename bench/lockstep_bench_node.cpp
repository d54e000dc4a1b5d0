// The sim node's lockstep loop rate with a trivial responder (this node answers every
// transition with zeros at once), next to the in-process Environment::step rate
// measured in the same run: the ratio is what the ROS round trip costs.
#include <chrono>
#include <cstdio>

#include <ros/ros.h>

#include "cemrl/env/environment.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/Transition.h"

namespace {

struct Responder {
  ros::Publisher pub;
  int received = 0;
  void onTransition(const cemrl_ros::Transition::ConstPtr& msg) {
    ++received;
    if (msg->truncated || msg->done) return;
    cemrl_ros::Action a;
    a.header = msg->header;
    a.episode = msg->episode;
    a.step = msg->step;
    a.action.assign(6, 0.0);
    pub.publish(a);
  }
};

double inProcessRate(int steps) {
  cemrl::Environment env{cemrl::EnvConfig{}};
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env.actionDim());
  env.reset(0);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    env.step(zero);
    if (env.episodeOver()) env.reset(k);
  }
  return steps / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "lockstep_bench");
  ros::NodeHandle nh, pnh("~");
  const int warmup = pnh.param("warmup", 200);
  const int count = pnh.param("count", 5000);
  Responder responder;
  responder.pub = nh.advertise<cemrl_ros::Action>("action", 10);
  ros::Subscriber sub = nh.subscribe("transition", 10, &Responder::onTransition, &responder,
                                     ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (ros::ok() && responder.received < warmup) ros::WallDuration(0.001).sleep();
  const int first = responder.received;
  const auto start = std::chrono::steady_clock::now();
  while (ros::ok() && responder.received < first + count) ros::WallDuration(0.0005).sleep();
  const double rate = (responder.received - first) /
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spinner.stop();
  const double in_process = inProcessRate(20000);
  std::printf("lockstep loop, sim_node + trivial responder: %.0f transitions/s (%d measured)\n",
              rate, count);
  std::printf("in-process Environment::step, same run:      %.0f steps/s\n", in_process);
  std::printf("ratio lockstep / in-process: %.4f\n", rate / in_process);
  ros::shutdown();
  return 0;
}
