// Rostest of the whole loop in lockstep (graph_lockstep.test): sim_node, inference_node,
// policy_node. This node trains two tiny checkpoints with cemrl_train while the graph
// runs without one, announces them, watches every topic of the loop and checks that
// each transition gets exactly one belief and (unless nothing follows it) one action,
// that both are what the checkpoint computes, hot reload, refused checkpoints and bad
// input.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/SetBool.h>
#include <urdf/model.h>

#include "cemrl/model/cemrl_model.h"
#include "cemrl/model/task_inference.h"
#include "cemrl_ros/Action.h"
#include "cemrl_ros/CheckpointInfo.h"
#include "cemrl_ros/EncoderInfo.h"
#include "cemrl_ros/LoadCheckpoint.h"
#include "cemrl_ros/SetTask.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"
#include "graph_fixture.h"

namespace {

using cemrl_ros::Action;
using cemrl_ros::EncoderInfo;
using cemrl_ros::TaskBelief;
using cemrl_ros::Transition;
using diagnostic_msgs::DiagnosticStatus;

constexpr int kStateDim = 20;  // half-cheetah
constexpr int kActionDim = 6;
// graph_tiny.yaml's encoder.
constexpr int kClasses = 2;
constexpr int kLatent = 2;
constexpr int kContext = 5;
// How long anything the graph does promptly may take on a loaded machine.
constexpr double kPatience = 5.0;
// The test's own bad input has stamps in 1970; the sim's are the wall clock.
const ros::Time kBadInputBefore(100000, 0);

bool isFinal(const Transition& t) { return t.done || t.truncated; }

std::string describe(const Transition& t) {
  std::ostringstream out;
  out << "episode " << t.episode << " step " << t.step << (t.reset ? " (reset)" : "")
      << (isFinal(t) ? " (final)" : "") << " stamp " << t.header.stamp;
  return out.str();
}

// Everything this node has seen of the loop, in arrival order.
struct Log {
  std::vector<Transition::ConstPtr> transitions;
  std::vector<TaskBelief::ConstPtr> beliefs;
  std::vector<Action::ConstPtr> actions;
  std::vector<sensor_msgs::JointState::ConstPtr> efforts;
  std::vector<EncoderInfo::ConstPtr> infos;
  std::vector<std::string> bad_input_answers;           // anything answering the test's bad input
  std::map<std::string, DiagnosticStatus> diagnostics;  // latest status by name
  sensor_msgs::JointState::ConstPtr joint_state;        // latest

  // The latest status whose name ends with ": <task>" (diagnostic_updater names them
  // "<node>: <task>"); null if none came yet.
  const DiagnosticStatus* status(const std::string& task) const {
    const std::string suffix = ": " + task;
    for (const auto& [name, status] : diagnostics) {
      if (name.size() >= suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        return &status;
      }
    }
    return nullptr;
  }
  // A value of that status ("" if absent).
  std::string value(const std::string& task, const std::string& key) const {
    const DiagnosticStatus* s = status(task);
    if (!s) return "";
    for (const auto& kv : s->values) {
      if (kv.key == key) return kv.value;
    }
    return "";
  }
  // A counter of that status; -1 if absent.
  long long counter(const std::string& task, const std::string& key) const {
    const std::string v = value(task, key);
    return v.empty() ? -1 : std::stoll(v);
  }
  size_t indexOf(const ros::Time& stamp) const {
    for (size_t i = transitions.size(); i-- > 0;) {
      if (transitions[i]->header.stamp == stamp) return i;
    }
    return transitions.size();
  }
};

class Graph {
 public:
  explicit Graph(ros::NodeHandle nh) : nh_(nh) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    // Queues large enough that nothing is dropped while a test holds the lock.
    subs_.push_back(nh_.subscribe("transition", 10000, &Graph::onTransition, this, hints));
    subs_.push_back(nh_.subscribe("belief", 10000, &Graph::onBelief, this, hints));
    subs_.push_back(nh_.subscribe("action", 10000, &Graph::onAction, this, hints));
    subs_.push_back(nh_.subscribe("effort_command", 10000, &Graph::onEffort, this, hints));
    subs_.push_back(nh_.subscribe("encoder_info", 10, &Graph::onInfo, this));
    subs_.push_back(nh_.subscribe("/diagnostics", 100, &Graph::onDiagnostics, this));
    subs_.push_back(nh_.subscribe("joint_states", 1, &Graph::onJointState, this));
    checkpoint_pub_ = nh_.advertise<cemrl_ros::CheckpointInfo>("checkpoint", 1, true);
    transition_pub_ = nh_.advertise<Transition>("transition", 10);
    belief_pub_ = nh_.advertise<TaskBelief>("belief", 10);
  }

  // in_one_process: inference and policy are nodelets of one manager, which holds one
  // subscription per topic for both.
  bool connect(double timeout, bool in_one_process) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    for (const char* name :
         {"sim/set_task", "sim/pause", "inference/load_checkpoint", "policy/load_checkpoint"}) {
      const double left = (deadline - ros::WallTime::now()).toSec();
      if (left <= 0 || !ros::service::waitForService(name, ros::Duration(left))) {
        ROS_ERROR("graph_lockstep: no service %s", name);
        return false;
      }
    }
    // Publishers of the loop, and the nodes on this node's publishers (the counts
    // include this node's own subscriptions).
    auto connected = [&] {
      return subs_[0].getNumPublishers() >= 2 && subs_[1].getNumPublishers() >= 2 &&
             subs_[2].getNumPublishers() >= 1 && subs_[3].getNumPublishers() >= 1 &&
             checkpoint_pub_.getNumSubscribers() >= (in_one_process ? 1u : 2u) &&
             transition_pub_.getNumSubscribers() >= (in_one_process ? 2u : 3u) &&
             belief_pub_.getNumSubscribers() >= 2;
    };
    while (!connected()) {
      if (ros::WallTime::now() > deadline || !ros::ok()) {
        ROS_ERROR("graph_lockstep: topics not connected");
        return false;
      }
      ros::WallDuration(0.01).sleep();  // no event for a new connection: poll
    }
    set_task_ = nh_.serviceClient<cemrl_ros::SetTask>("sim/set_task", true);
    pause_ = nh_.serviceClient<std_srvs::SetBool>("sim/pause", true);
    return true;
  }

  Log log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_.transitions.size();
  }
  bool waitUntil(const std::function<bool(const Log&)>& done, double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout), [&] {
      return done(log_) || !ros::ok();
    }) && ros::ok();
  }
  bool waitForTransitions(size_t n, double timeout) {
    return waitUntil([&](const Log& l) { return l.transitions.size() >= n; }, timeout);
  }
  // Waits for a diagnostics status of `task` that arrived after this call and fulfils
  // `done`.
  bool waitForStatus(const std::string& task, const std::function<bool(const Log&)>& done,
                     double timeout) {
    uint64_t from;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      from = status_count_[task];
    }
    return waitUntil([&](const Log& l) { return status_count_[task] > from && done(l); }, timeout);
  }

  void announce(const std::string& path, uint32_t version) {
    cemrl_ros::CheckpointInfo info;
    info.header.stamp = ros::Time::now();
    info.path = path;
    info.version = version;
    checkpoint_pub_.publish(info);
  }
  cemrl_ros::LoadCheckpoint::Response load(const std::string& node, const std::string& path) {
    cemrl_ros::LoadCheckpoint srv;
    srv.request.path = path;
    EXPECT_TRUE(ros::service::call(node + "/load_checkpoint", srv)) << node << ": call failed";
    return srv.response;
  }
  bool pause(bool on) {
    std_srvs::SetBool srv;
    srv.request.data = on;
    return pause_.call(srv) && srv.response.success;
  }
  ros::ServiceClient& setTask() { return set_task_; }
  ros::Publisher& transitionPub() { return transition_pub_; }
  ros::Publisher& beliefPub() { return belief_pub_; }

 private:
  template <typename F>
  void record(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    f();
    cv_.notify_all();
  }
  void onTransition(const Transition::ConstPtr& m) {
    if (m->header.stamp < kBadInputBefore) return;  // this node's own bad input
    record([&] { log_.transitions.push_back(m); });
  }
  void onBelief(const TaskBelief::ConstPtr& m) {
    if (m->header.stamp < kBadInputBefore && m->header.frame_id == kOwnInput) return;
    record([&] {
      if (m->header.stamp < kBadInputBefore) {
        log_.bad_input_answers.push_back("belief for step " + std::to_string(m->step));
      } else {
        log_.beliefs.push_back(m);
      }
    });
  }
  void onAction(const Action::ConstPtr& m) {
    record([&] {
      if (m->header.stamp < kBadInputBefore) {
        log_.bad_input_answers.push_back("action for step " + std::to_string(m->step));
      } else {
        log_.actions.push_back(m);
      }
    });
  }
  void onEffort(const sensor_msgs::JointState::ConstPtr& m) {
    record([&] {
      if (m->header.stamp < kBadInputBefore) {
        log_.bad_input_answers.push_back("effort command");
      } else {
        log_.efforts.push_back(m);
      }
    });
  }
  void onInfo(const EncoderInfo::ConstPtr& m) {
    record([&] { log_.infos.push_back(m); });
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    record([&] {
      for (const DiagnosticStatus& s : m->status) {
        log_.diagnostics[s.name] = s;
        const size_t colon = s.name.find(": ");
        if (colon != std::string::npos) ++status_count_[s.name.substr(colon + 2)];
      }
    });
  }
  void onJointState(const sensor_msgs::JointState::ConstPtr& m) {
    record([&] { log_.joint_state = m; });
  }

 public:
  // Marks bad beliefs this node publishes itself (its own subscription hears them).
  static constexpr const char* kOwnInput = "graph_lockstep_bad_input";

 private:
  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher checkpoint_pub_, transition_pub_, belief_pub_;
  ros::ServiceClient set_task_, pause_;
  std::mutex mutex_;
  std::condition_variable cv_;
  Log log_;
  std::map<std::string, uint64_t> status_count_;  // statuses received, by task
};

// Fixture state, prepared in main().
Graph* g_graph = nullptr;
bool g_fixture_ok = false;
std::string g_fixture_error;
std::string g_dir, g_ckpt_a, g_ckpt_b;
std::unique_ptr<cemrl::CemrlModel> g_model_a, g_model_b;
std::map<std::string, double> g_effort_limits;  // from robot_description
size_t g_loaded_from = 0;                       // first transition answered with a model
bool g_policy_constant_z = false;  // the policy runs ~ablation constant (its actions: the model at z = 0)
// Counters once both nodes had the first model: they must not grow after that. (Which
// node loads first is a race; if the policy wins, its first answers may come from the
// prior, and the sim may time out once: that is startup, not a fault.)
std::map<std::string, long long> g_counters_at_load;
const std::vector<std::pair<std::string, std::string>> kQuietCounters = {
    {"simulation", "missing actions (timeout / stale)"},
    {"simulation", "late actions"},
    {"policy", "actions on the last belief (stale or missing)"},
    {"policy", "actions on the prior (no belief)"},
    {"policy", "late beliefs"},
};

std::multimap<ros::Time, const TaskBelief*> beliefsByStamp(const Log& log) {
  std::multimap<ros::Time, const TaskBelief*> m;
  for (const auto& b : log.beliefs) m.emplace(b->header.stamp, b.get());
  return m;
}
std::multimap<ros::Time, const Action*> actionsByStamp(const Log& log) {
  std::multimap<ros::Time, const Action*> m;
  for (const auto& a : log.actions) m.emplace(a->header.stamp, a.get());
  return m;
}

testing::AssertionResult wellFormedBelief(const TaskBelief& b) {
  auto fail = [&] {
    return testing::AssertionFailure()
           << "belief episode " << b.episode << " step " << b.step << ": ";
  };
  if (b.class_probs.size() != kClasses) return fail() << "class_probs " << b.class_probs.size();
  if (b.z.size() != kLatent || b.z_variance.size() != kLatent) {
    return fail() << "z / z_variance " << b.z.size() << "/" << b.z_variance.size();
  }
  if (b.class_means.size() != kClasses * kLatent ||
      b.class_variances.size() != kClasses * kLatent) {
    return fail() << "class_means / class_variances " << b.class_means.size() << "/"
                  << b.class_variances.size();
  }
  float sum = 0;
  for (float p : b.class_probs) sum += p;
  if (std::abs(sum - 1.0f) > 1e-4f) return fail() << "class_probs sum to " << sum;
  const auto best = std::max_element(b.class_probs.begin(), b.class_probs.end());
  if (b.class_probs[b.most_likely_class] != *best) return fail() << "most_likely_class";
  const uint32_t k = b.most_likely_class;
  for (int d = 0; d < kLatent; ++d) {
    if (b.z[d] != b.class_means[k * kLatent + d] ||
        b.z_variance[d] != b.class_variances[k * kLatent + d]) {
      return fail() << "z is not the mean of class k*";
    }
    if (!(b.z_variance[d] > 0)) return fail() << "variance " << b.z_variance[d];
  }
  if (b.context_length > kContext) return fail() << "context " << b.context_length;
  return testing::AssertionSuccess();
}

// Transitions [from, to): exactly one well-formed belief each, with its stamp, episode
// and step; exactly one action each unless nothing follows (done / truncated: none),
// which the sim applied in the next step; one effort command per action.
testing::AssertionResult answeredOnce(const Log& log, size_t from, size_t to) {
  const auto beliefs = beliefsByStamp(log);
  const auto actions = actionsByStamp(log);
  std::multimap<ros::Time, const sensor_msgs::JointState*> efforts;
  for (const auto& e : log.efforts) efforts.emplace(e->header.stamp, e.get());
  if (to > log.transitions.size() || from >= to) {
    return testing::AssertionFailure()
           << "bad range " << from << ".." << to << " of " << log.transitions.size();
  }
  for (size_t i = from; i < to; ++i) {
    const Transition& t = *log.transitions[i];
    auto fail = [&] { return testing::AssertionFailure() << describe(t) << " (#" << i << "): "; };
    if (beliefs.count(t.header.stamp) != 1) {
      return fail() << beliefs.count(t.header.stamp) << " beliefs";
    }
    const TaskBelief& b = *beliefs.find(t.header.stamp)->second;
    if (b.episode != t.episode || b.step != t.step || b.header.frame_id != t.header.frame_id) {
      return fail() << "belief of episode " << b.episode << " step " << b.step;
    }
    if (testing::AssertionResult ok = wellFormedBelief(b); !ok) return ok;
    if (t.reset && b.context_length != 0) return fail() << "reset with context";
    const size_t n = actions.count(t.header.stamp);
    if (isFinal(t)) {
      if (n != 0) return fail() << n << " actions for a final transition";
      if (i + 1 < log.transitions.size() && !log.transitions[i + 1]->reset) {
        return fail() << "no reset after the final transition";
      }
      continue;
    }
    if (n != 1) return fail() << n << " actions";
    const Action& a = *actions.find(t.header.stamp)->second;
    if (a.episode != t.episode || a.step != t.step) return fail() << "action's episode/step";
    if (a.action.size() != kActionDim) return fail() << "action size " << a.action.size();
    for (double v : a.action) {
      if (!(std::abs(v) <= 1.0)) return fail() << "action entry " << v;
    }
    if (a.model_version != 1 && a.model_version != 2) return fail() << "model_version";
    if (i + 1 < log.transitions.size()) {
      const Transition& next = *log.transitions[i + 1];
      if (next.reset || next.episode != t.episode || next.step != t.step + 1) {
        return fail() << "followed by " << describe(next);
      }
      if (next.action != a.action) return fail() << "the sim did not apply the action";
    }
    if (efforts.count(t.header.stamp) != 1) {
      return fail() << efforts.count(t.header.stamp) << " effort commands";
    }
    const sensor_msgs::JointState& e = *efforts.find(t.header.stamp)->second;
    if (e.name.size() != kActionDim || e.effort.size() != kActionDim) {
      return fail() << "effort command sizes";
    }
    if (log.joint_state && e.name != log.joint_state->name) {
      return fail() << "effort joint names differ from the sim's joint_states";
    }
    for (int j = 0; j < kActionDim; ++j) {
      const auto limit = g_effort_limits.find(e.name[j]);
      if (limit == g_effort_limits.end()) return fail() << "unknown joint " << e.name[j];
      if (std::abs(e.effort[j] - a.action[j] * limit->second) > 1e-9) {
        return fail() << "effort " << e.name[j] << " " << e.effort[j] << " != " << a.action[j]
                      << " x " << limit->second << " N m";
      }
    }
  }
  return testing::AssertionSuccess();
}

// Replays the episodes that start in [from, to) through `model` in this process: the
// published beliefs must be the encoder's on exactly the window semantics (push, then
// infer; cleared at reset markers), and the actions the deterministic policy's on
// (next_state, belief z). Returns the count of transitions compared in `compared`.
testing::AssertionResult replay(const Log& log, size_t from, size_t to, cemrl::CemrlModel& model,
                                int& compared) {
  compared = 0;
  const auto beliefs = beliefsByStamp(log);
  const auto actions = actionsByStamp(log);
  cemrl::TaskInference inference(model.encoder(), model.normalizer(), kStateDim, kActionDim);
  std::mt19937_64 rng(0);  // unused by deterministic actions
  Eigen::MatrixXf obs_z(kStateDim + kLatent, 1);
  size_t i = from;
  while (i < to && !log.transitions[i]->reset) ++i;
  for (; i < to; ++i) {
    const Transition& t = *log.transitions[i];
    auto fail = [&] { return testing::AssertionFailure() << describe(t) << " (#" << i << "): "; };
    const auto b_it = beliefs.find(t.header.stamp);
    if (b_it == beliefs.end()) return fail() << "no belief";
    const TaskBelief& b = *b_it->second;
    if (b.model_version != model.version) {
      return fail() << "belief of version " << b.model_version << ", expected " << model.version;
    }
    auto f = [](const std::vector<double>& v) {
      return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()))
          .cast<float>()
          .eval();
    };
    if (t.reset) {
      inference.reset();
    } else if (!t.diverged) {
      inference.observe(f(t.state), f(t.action), static_cast<float>(t.reward), f(t.next_state));
    }
    const cemrl::Belief& ref = inference.infer();
    if (static_cast<int>(b.context_length) != ref.context_length) {
      return fail() << "context " << b.context_length << ", expected " << ref.context_length;
    }
    if (static_cast<int>(b.most_likely_class) != ref.most_likely_class) {
      return fail() << "most likely class " << b.most_likely_class;
    }
    for (int k = 0; k < kClasses * kLatent; ++k) {
      if (std::abs(b.class_means[k] - ref.means[k]) > 1e-5f ||
          std::abs(b.class_variances[k] - ref.variances[k]) > 1e-5f * (1 + ref.variances[k])) {
        return fail() << "class mean/variance " << k << ": " << b.class_means[k] << "/"
                      << b.class_variances[k] << " vs " << ref.means[k] << "/" << ref.variances[k];
      }
    }
    for (int k = 0; k < kClasses; ++k) {
      if (std::abs(b.class_probs[k] - ref.class_probs[k]) > 1e-5f) {
        return fail() << "class prob " << k << ": " << b.class_probs[k] << " vs "
                      << ref.class_probs[k];
      }
    }
    const auto a_it = actions.find(t.header.stamp);
    if (!isFinal(t)) {
      if (a_it == actions.end()) return fail() << "no action";
      const Action& a = *a_it->second;
      if (a.model_version != model.version)
        return fail() << "action of version " << a.model_version;
      obs_z.topRows(kStateDim) = f(t.next_state);
      for (int d = 0; d < kLatent; ++d) obs_z(kStateDim + d, 0) = g_policy_constant_z ? 0.0f : b.z[d];
      const Eigen::MatrixXf& expected = model.sac().act(obs_z, true, rng);
      for (int j = 0; j < kActionDim; ++j) {
        if (std::abs(a.action[j] - expected(j, 0)) > 1e-5) {
          return fail() << "action " << j << ": " << a.action[j] << " vs " << expected(j, 0);
        }
      }
    }
    ++compared;
  }
  return testing::AssertionSuccess();
}

class GraphLockstep : public testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(g_fixture_ok) << "fixture: " << g_fixture_error;
    ASSERT_TRUE(g_graph) << "no connection to the graph";
  }
  Graph& graph() { return *g_graph; }

  // Waits until `n` more transitions came, and a moment longer for their answers.
  Log runFor(size_t n) {
    const size_t from = graph().size();
    EXPECT_TRUE(graph().waitForTransitions(from + n + 1, kPatience))
        << "the loop stopped at " << graph().size() << " transitions";
    ros::WallDuration(0.2).sleep();
    return graph().log();
  }

  // Both nodes' version once every answer uses it.
  void expectVersion(uint32_t version, const std::string& path) {
    EXPECT_TRUE(graph().waitUntil(
        [&](const Log& l) {
          return !l.infos.empty() && l.infos.back()->model_version == version &&
                 l.infos.back()->checkpoint_path == path;
        },
        kPatience))
        << "encoder_info did not report version " << version;
    EXPECT_TRUE(graph().waitUntil(
        [&](const Log& l) {
          return !l.actions.empty() && l.actions.back()->model_version == version &&
                 !l.beliefs.empty() && l.beliefs.back()->model_version == version;
        },
        kPatience))
        << "the nodes did not answer with version " << version;
    // Everything stamped after both first answers carries the version. The answers
    // can overtake transitions still queued to this test, so the cut is by stamp,
    // not by the count of transitions received.
    ros::Time since;
    {
      const Log l = graph().log();
      if (!l.actions.empty()) since = std::max(since, l.actions.back()->header.stamp);
      if (!l.beliefs.empty()) since = std::max(since, l.beliefs.back()->header.stamp);
    }
    const Log log = runFor(20);
    const auto beliefs = beliefsByStamp(log);
    const auto actions = actionsByStamp(log);
    int checked = 0;
    for (size_t i = 0; i < log.transitions.size() && checked < 10; ++i) {
      const ros::Time& stamp = log.transitions[i]->header.stamp;
      if (stamp <= since) continue;
      ++checked;
      const auto b = beliefs.find(stamp);
      ASSERT_NE(b, beliefs.end()) << describe(*log.transitions[i]);
      EXPECT_EQ(b->second->model_version, version);
      const auto a = actions.find(stamp);
      if (a != actions.end()) {
        EXPECT_EQ(a->second->model_version, version);
      }
    }
    EXPECT_EQ(checked, 10) << "too few transitions after the switch to version " << version;
  }
};

TEST_F(GraphLockstep, PublishesNothingBeforeACheckpoint) {
  // The nodes have run without a checkpoint while the fixture trained: the sim stepped
  // on its timeouts, and nobody answered.
  ASSERT_TRUE(graph().waitForTransitions(2, kPatience)) << "the sim does not step";
  ASSERT_TRUE(graph().waitForStatus(
      "task inference",
      [](const Log& l) {
        return l.status("task inference")->level == DiagnosticStatus::WARN &&
               l.status("task inference")->message.find("no checkpoint") != std::string::npos;
      },
      kPatience))
      << "inference diagnostics do not say that there is no checkpoint";
  ASSERT_TRUE(graph().waitForStatus(
      "policy",
      [](const Log& l) {
        return l.status("policy")->message.find("no checkpoint") != std::string::npos;
      },
      kPatience))
      << "policy diagnostics do not say that there is no checkpoint";
  const Log log = graph().log();
  EXPECT_TRUE(log.beliefs.empty()) << log.beliefs.size() << " beliefs without a model";
  EXPECT_TRUE(log.actions.empty()) << log.actions.size() << " actions without a model";
  EXPECT_TRUE(log.efforts.empty());
  EXPECT_TRUE(log.infos.empty()) << "encoder_info without a model";
  EXPECT_GT(log.counter("task inference", "transitions without a model"), 0);
}

TEST_F(GraphLockstep, LoadsTheAnnouncedCheckpoint) {
  graph().announce(g_ckpt_a, 1);
  ASSERT_TRUE(graph().waitUntil([](const Log& l) { return !l.infos.empty(); }, kPatience))
      << "no encoder_info";
  const Log log = graph().log();
  const EncoderInfo& info = *log.infos.back();
  EXPECT_EQ(info.num_classes, static_cast<uint32_t>(kClasses));
  EXPECT_EQ(info.latent_dim, static_cast<uint32_t>(kLatent));
  EXPECT_EQ(info.context_length, static_cast<uint32_t>(kContext));
  EXPECT_EQ(info.obs_dim, static_cast<uint32_t>(kStateDim));
  EXPECT_EQ(info.action_dim, static_cast<uint32_t>(kActionDim));
  EXPECT_EQ(info.model_version, 1u);
  EXPECT_EQ(info.checkpoint_path, g_ckpt_a);
  EXPECT_GT(info.env_steps, 0u);
  ASSERT_NO_FATAL_FAILURE(expectVersion(1, g_ckpt_a));

  const Log now = graph().log();
  ASSERT_FALSE(now.beliefs.empty());
  g_loaded_from = now.indexOf(now.beliefs.front()->header.stamp);
  ASSERT_LT(g_loaded_from, now.transitions.size());
  // The inference node may have loaded a tick before the policy: start at the first
  // transition that has an action too.
  const auto actions = actionsByStamp(now);
  while (g_loaded_from < now.transitions.size() &&
         (isFinal(*now.transitions[g_loaded_from]) ||
          !actions.count(now.transitions[g_loaded_from]->header.stamp))) {
    ++g_loaded_from;
  }
  // The counters of trouble so far, all from before both nodes had the model.
  ASSERT_TRUE(graph().waitForStatus(
      "simulation", [](const Log&) { return true; }, kPatience));
  ASSERT_TRUE(graph().waitForStatus(
      "policy", [](const Log&) { return true; }, kPatience));
  const Log after = graph().log();
  for (const auto& [task, key] : kQuietCounters) {
    g_counters_at_load[task + "/" + key] = after.counter(task, key);
    EXPECT_GE(after.counter(task, key), 0) << task << ": no '" << key << "' in the diagnostics";
  }
}

TEST_F(GraphLockstep, AnswersEveryTransitionOnceWithTheCheckpointsOutput) {
  // Two whole episodes (40 steps each) and a bit.
  const size_t from = graph().size();
  const Log log = runFor(100);
  EXPECT_TRUE(answeredOnce(log, from, from + 100));
  int compared = 0;
  EXPECT_TRUE(replay(log, from, from + 100, *g_model_a, compared));
  EXPECT_GE(compared, 50) << "too few transitions after an episode start";
}

TEST_F(GraphLockstep, LiveTaskChangeShowsUpInTheGroundTruth) {
  // Paused, so that the change lands inside the running episode (a reset would drop it).
  ASSERT_TRUE(graph().pause(true));
  // Answers and transitions in flight arrive: wait until nothing came for 0.3 s.
  size_t n = graph().size();
  for (const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kPatience);
       ros::WallTime::now() < deadline;) {
    ros::WallDuration(0.3).sleep();
    const size_t now = graph().size();
    if (now == n) break;
    n = now;
  }
  ASSERT_GT(n, 0u);
  EXPECT_NE(graph().log().transitions.back()->task.params, std::vector<double>{2.25})
      << "the test needs another task to start with";
  cemrl_ros::SetTask srv;
  srv.request.task.name = "goal_velocity";
  srv.request.task.params = {2.25};
  EXPECT_TRUE(graph().setTask().call(srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  ASSERT_TRUE(graph().pause(false));

  const Log log = runFor(10);
  ASSERT_GT(log.transitions.size(), n + 5);
  const Transition& first = *log.transitions[n];
  EXPECT_FALSE(first.reset) << describe(first);
  // From the first step after the change to the episode's end.
  for (size_t i = n; i < n + 5 && !log.transitions[i]->reset; ++i) {
    EXPECT_EQ(log.transitions[i]->task.name, "goal_velocity") << describe(*log.transitions[i]);
    EXPECT_EQ(log.transitions[i]->task.params, std::vector<double>{2.25})
        << describe(*log.transitions[i]);
  }
  // And the loop goes on answering (beliefs never read the ground truth).
  EXPECT_TRUE(answeredOnce(log, n > 0 ? n - 1 : 0, n + 5));
}

TEST_F(GraphLockstep, HotReloadsAnAnnouncedCheckpoint) {
  graph().announce(g_ckpt_b, 2);
  ASSERT_NO_FATAL_FAILURE(expectVersion(2, g_ckpt_b));
  // Both nodes now compute with B's weights.
  const size_t from = graph().size();
  const Log log = runFor(60);
  int compared = 0;
  EXPECT_TRUE(replay(log, from, from + 60, *g_model_b, compared));
  EXPECT_GE(compared, 15);
  EXPECT_TRUE(answeredOnce(log, from, from + 60));
}

TEST_F(GraphLockstep, RefusesBadCheckpointsAndKeepsItsModel) {
  const size_t infos_before = graph().log().infos.size();
  const std::string corrupt = g_dir + "/corrupt.ckpt";
  graph().announce(corrupt, 3);
  for (const char* task : {"task inference", "policy"}) {
    EXPECT_TRUE(graph().waitForStatus(
        task,
        [&](const Log& l) {
          return l.counter(task, "checkpoints refused") >= 1 &&
                 l.value(task, "last refusal").find("corrupt.ckpt") != std::string::npos;
        },
        kPatience))
        << task << ": no refusal of the corrupted checkpoint in the diagnostics";
  }
  // The service says why, and what stays in use.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {g_dir + "/missing.ckpt", "missing"},
      {g_dir + "/truncated.ckpt", "truncated"},
      {corrupt, "corrupted"},
      {g_dir + "/other_dims.ckpt", "other dimensions"},
      {"", "empty path"},
  };
  for (const char* node : {"inference", "policy"}) {
    for (const auto& [path, what] : bad) {
      const cemrl_ros::LoadCheckpoint::Response res = graph().load(node, path);
      EXPECT_FALSE(res.success) << node << " accepted a " << what << " checkpoint";
      EXPECT_FALSE(res.message.empty()) << node << ": refusal without a reason";
      EXPECT_EQ(res.version, 2u) << node << ": " << what;
      if (what == "other dimensions") {
        EXPECT_NE(res.message.find("dimensions"), std::string::npos) << res.message;
      }
    }
  }
  EXPECT_EQ(graph().log().infos.size(), infos_before) << "encoder_info changed on a refusal";
  ASSERT_NO_FATAL_FAILURE(expectVersion(2, g_ckpt_b));
  for (const char* task : {"task inference", "policy"}) {
    EXPECT_TRUE(graph().waitForStatus(
        task,
        [&](const Log& l) {
          return l.counter(task, "checkpoints refused") >= 1 + static_cast<long long>(bad.size());
        },
        kPatience))
        << task << ": refusals not counted";
  }

  // A good file by service: back to A, then B again.
  for (const auto& [path, version] :
       std::vector<std::pair<std::string, uint32_t>>{{g_ckpt_a, 1}, {g_ckpt_b, 2}}) {
    for (const char* node : {"inference", "policy"}) {
      const cemrl_ros::LoadCheckpoint::Response res = graph().load(node, path);
      EXPECT_TRUE(res.success) << node << ": " << res.message;
      EXPECT_EQ(res.version, version) << node;
    }
    ASSERT_NO_FATAL_FAILURE(expectVersion(version, path));
  }
}

TEST_F(GraphLockstep, RejectsBadInputAndKeepsAnswering) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto transition = [&](int k) {
    Transition t;
    t.header.stamp = ros::Time(1000 + k, 0);
    t.header.frame_id = "world";
    t.episode = 1;
    t.step = 3;
    t.state.assign(kStateDim, 0.1);
    t.action.assign(kActionDim, 0.1);
    t.next_state.assign(kStateDim, 0.1);
    return t;
  };
  std::vector<Transition> bad_transitions(5);
  for (int k = 0; k < 5; ++k) bad_transitions[k] = transition(k);
  bad_transitions[0].state.resize(3);  // wrong size
  bad_transitions[1].next_state.push_back(0.0);
  bad_transitions[2].action.resize(kActionDim + 1);
  bad_transitions[3].next_state[4] = nan;  // not finite
  bad_transitions[4].reward = 1e39;        // finite double, infinite float
  for (const Transition& t : bad_transitions) graph().transitionPub().publish(t);

  auto belief = [&](int k) {
    TaskBelief b;
    b.header.stamp = ros::Time(2000 + k, 0);
    b.header.frame_id = Graph::kOwnInput;
    b.class_probs.assign(kClasses, 0.5f);
    b.z.assign(kLatent, 0.0f);
    b.z_variance.assign(kLatent, 1.0f);
    b.class_means.assign(kClasses * kLatent, 0.0f);
    b.class_variances.assign(kClasses * kLatent, 1.0f);
    return b;
  };
  std::vector<TaskBelief> bad_beliefs(4);
  for (int k = 0; k < 4; ++k) bad_beliefs[k] = belief(k);
  bad_beliefs[0].z.resize(5);
  bad_beliefs[1].class_probs.resize(1);
  bad_beliefs[2].class_means.resize(3);
  bad_beliefs[3].z[1] = std::numeric_limits<float>::quiet_NaN();
  for (const TaskBelief& b : bad_beliefs) graph().beliefPub().publish(b);

  EXPECT_TRUE(graph().waitForStatus(
      "task inference",
      [](const Log& l) { return l.counter("task inference", "transitions rejected") >= 5; },
      kPatience))
      << "inference: rejected transitions not counted";
  EXPECT_TRUE(graph().waitForStatus(
      "policy",
      [](const Log& l) {
        return l.counter("policy", "transitions rejected") >= 5 &&
               l.counter("policy", "beliefs rejected") >= 4;
      },
      kPatience))
      << "policy: rejected transitions / beliefs not counted";
  // Still alive and answering.
  const size_t from = graph().size();
  const Log log = runFor(30);
  EXPECT_TRUE(answeredOnce(log, from, from + 30));
  EXPECT_TRUE(log.bad_input_answers.empty()) << "answered bad input: " << log.bad_input_answers[0];
}

// Everything since the first checkpoint, across all the tests.
TEST_F(GraphLockstep, WholeRunIsConsistent) {
  ASSERT_GT(g_loaded_from, 0u);
  const Log log = runFor(5);
  // Each topic arrives in order, but the topics race each other (at 3,000 ticks/s with
  // nodelets, more than a couple of answers can be in flight): stop where the slowest of
  // beliefs, actions and effort commands has got to.
  ASSERT_FALSE(log.beliefs.empty() || log.actions.empty() || log.efforts.empty());
  const ros::Time cut = std::min({log.beliefs.back()->header.stamp, log.actions.back()->header.stamp,
                                  log.efforts.back()->header.stamp});
  size_t to = log.transitions.size();
  while (to > g_loaded_from && log.transitions[to - 1]->header.stamp > cut) --to;
  EXPECT_TRUE(answeredOnce(log, g_loaded_from, to));
  std::cout << "[ graph ] " << to - g_loaded_from << " transitions, " << log.beliefs.size()
            << " beliefs, " << log.actions.size() << " actions" << std::endl;
  // With a model in both nodes, the sim never waited in vain, and the policy never had
  // to act without the belief of the same stamp.
  ASSERT_TRUE(graph().waitForStatus(
      "policy", [](const Log&) { return true; }, kPatience));
  ASSERT_TRUE(graph().waitForStatus(
      "simulation", [](const Log&) { return true; }, kPatience));
  const Log last = graph().log();
  for (const auto& [task, key] : kQuietCounters) {
    EXPECT_EQ(last.counter(task, key), g_counters_at_load[task + "/" + key]) << task << ": " << key;
  }
  std::cout << "[ graph ] inference tick latency mean "
            << last.value("task inference", "tick latency mean (ms)") << " ms, max since start "
            << last.value("task inference", "tick latency max since start (ms)")
            << " ms; policy latency mean " << last.value("policy", "latency mean (ms)") << " ms"
            << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "graph_lockstep_test");
  ros::NodeHandle nh, pnh("~");
  ros::AsyncSpinner spinner(2);  // the loop's messages arrive while the tests wait
  spinner.start();
  Graph graph(nh);

  const ros::WallTime start = ros::WallTime::now();
  try {
    std::string config;
    if (!pnh.getParam("train_config", config)) throw std::runtime_error("~train_config not set");
    std::string urdf_xml;
    urdf::Model urdf;
    if (!nh.getParam("robot_description", urdf_xml) || !urdf.initString(urdf_xml)) {
      throw std::runtime_error("no valid robot_description");
    }
    for (const auto& [name, joint] : urdf.joints_) {
      if (joint->limits) g_effort_limits[name] = joint->limits->effort;
    }
    g_dir = graph_test::makeTempDir("graph_lockstep_");
    g_ckpt_a = graph_test::train(config, g_dir + "/a", 1);
    g_model_a = cemrl::CemrlModel::load(g_ckpt_a);
    g_ckpt_b = graph_test::train(config, g_dir + "/b", 2);
    g_model_b = cemrl::CemrlModel::load(g_ckpt_b);
    if (g_model_a->version != 1 || g_model_b->version != 2) {
      throw std::runtime_error("trained versions " + std::to_string(g_model_a->version) + ", " +
                               std::to_string(g_model_b->version) + " (expected 1, 2)");
    }
    graph_test::writeCorrupted(g_ckpt_b, g_dir + "/corrupt.ckpt");
    graph_test::writeTruncated(g_ckpt_b, g_dir + "/truncated.ckpt");
    graph_test::writeOtherDims(config, 1, g_dir + "/other_dims.ckpt");
    g_fixture_ok = true;
  } catch (const std::exception& e) {
    g_fixture_error = e.what();
    ROS_ERROR("graph_lockstep: fixture: %s", e.what());
  }
  ROS_INFO("graph_lockstep: fixture took %.1f s", (ros::WallTime::now() - start).toSec());
  g_policy_constant_z = pnh.param("policy_constant_z", false);
  if (graph.connect(30.0, pnh.param("nodelets", false))) {
    g_graph = &graph;
  }
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  g_graph = nullptr;
  if (!g_dir.empty()) std::filesystem::remove_all(g_dir);
  return rc;
}
