// sim, inference and policy as nodelets (launch/graph.launch nodelets:=true). In one
// manager the lockstep loop's three hops per tick are handed over in memory instead of
// over loopback TCP, each through one queue wake-up instead of a socket, a poll thread
// and a queue. The node classes are the same ones the *_node executables run.
#include <atomic>
#include <exception>
#include <memory>
#include <thread>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "cemrl_ros/inference_node.h"
#include "cemrl_ros/node_loop.h"
#include "cemrl_ros/policy_node.h"
#include "cemrl_ros/sim_node.h"

namespace cemrl_ros {

template <typename Node>
class NodeNodelet : public nodelet::Nodelet {
 public:
  ~NodeNodelet() override {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    // Each node serves its own queues on its own loop, which runs here in a thread of
    // its own: onInit has to return, and the manager's worker threads stay free for
    // whatever the node puts on the handles' default queue.
    NODELET_DEBUG("%s: constructing the node in manager %s", getName().c_str(),
                  ros::this_node::getName().c_str());
    try {
      node_ = std::make_unique<Node>(getMTNodeHandle(), getMTPrivateNodeHandle());
    } catch (const std::exception& e) {
      fail(e);
      return;
    }
    thread_ = std::thread([this] {
      NodeLoop loop;
      loop.stop = &stop_;
      loop.spin_global_queue = false;  // the manager spins it
      try {
        node_->run(loop);
        NODELET_DEBUG("%s: stopped", getName().c_str());
      } catch (const std::exception& e) {
        fail(e);
      }
    });
  }

  // What kills the standalone node ends the manager: the same "fail loudly" under
  // roslaunch, where the manager is required.
  void fail(const std::exception& e) {
    NODELET_FATAL("%s: %s", getName().c_str(), e.what());
    ros::requestShutdown();
  }

  std::atomic<bool> stop_{false};
  std::unique_ptr<Node> node_;
  std::thread thread_;
};

using SimNodelet = NodeNodelet<SimNode>;
using InferenceNodelet = NodeNodelet<InferenceNode>;
using PolicyNodelet = NodeNodelet<PolicyNode>;

}  // namespace cemrl_ros

PLUGINLIB_EXPORT_CLASS(cemrl_ros::SimNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(cemrl_ros::InferenceNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(cemrl_ros::PolicyNodelet, nodelet::Nodelet)
