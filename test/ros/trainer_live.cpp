// Rostest of trainer_node on live topics (trainer_live.test): two robots (sim_node in
// lockstep + gait_node, in robot_1 and robot_2) feed one trainer. This node counts what
// each robot publishes, pauses both sims to compare the counts with the trainer's env
// steps and diagnostics at quiet moments, saves checkpoints through ~save_checkpoint,
// loads them with the core, and publishes malformed transitions on robot_1/transition.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <ros/xmlrpc_manager.h>
#include <std_srvs/SetBool.h>
#include <xmlrpcpp/XmlRpc.h>

#include "cemrl/data/replay_buffer.h"
#include "cemrl/io/checkpoint.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl_ros/Transition.h"
#include "trainer_fixture.h"

namespace {

using cemrl_ros::CheckpointInfo;
using cemrl_ros::Transition;
using trainer_test::TrainerDiag;

namespace fs = std::filesystem;

constexpr size_t kStateDim = 20;  // half-cheetah observation
constexpr size_t kActionDim = 6;
constexpr int kMinTransitions = 200;  // trainer's ~min_transitions in trainer_live.test
// How long anything prompt may take on a loaded machine.
constexpr double kPatience = 10.0;
// No transition for this long after a pause: the sims have stopped.
constexpr double kQuiet = 0.5;
// Marks the transitions this node publishes itself, so that its own counters skip them.
const char* const kInjectedFrame = "trainer_live_injected";

const std::vector<std::string> kRobots = {"robot_1", "robot_2"};

// Counts what one robot publishes on its transition topic.
class RobotCounter {
 public:
  struct Counts {
    uint64_t all = 0;        // every message, reset markers included
    uint64_t learnable = 0;  // neither reset marker nor diverged: what the buffer takes
    uint64_t resets = 0;
    uint64_t diverged = 0;
  };

  RobotCounter(ros::NodeHandle nh, const std::string& robot) : robot_(robot) {
    sub_ = nh.subscribe(robot + "/transition", 10000, &RobotCounter::onTransition, this,
                        ros::TransportHints().tcpNoDelay());
  }

  Counts counts() {
    std::lock_guard<std::mutex> lock(mutex_);
    return counts_;
  }
  // Waits until `learnable` reaches `n`.
  bool waitLearnable(uint64_t n, double timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                        [&] { return counts_.learnable >= n; });
  }
  double secondsSinceLast() {
    std::lock_guard<std::mutex> lock(mutex_);
    return (ros::WallTime::now() - last_).toSec();
  }
  const std::string& robot() const { return robot_; }

 private:
  void onTransition(const Transition::ConstPtr& msg) {
    if (msg->header.frame_id == kInjectedFrame) return;
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_.all;
    if (msg->reset) ++counts_.resets;
    if (msg->diverged) ++counts_.diverged;
    if (!msg->reset && !msg->diverged) ++counts_.learnable;
    last_ = ros::WallTime::now();
    cv_.notify_all();
  }

  std::string robot_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  Counts counts_;
  ros::WallTime last_ = ros::WallTime::now();
};

struct World {
  ros::NodeHandle nh;
  std::string out_dir;
  std::vector<std::unique_ptr<RobotCounter>> robots;
  std::unique_ptr<trainer_test::Checkpoints> checkpoints;
  std::unique_ptr<trainer_test::Diagnostics> diagnostics;
  // This node's own publishers on robot_1/transition and robot_2/transition.
  std::vector<ros::Publisher> inject_pubs;
};
World* g_world = nullptr;

// Inbound topic connections of `node` as it reports them itself (XML-RPC getBusInfo):
// [topic, publisher URI] pairs. The master only knows registrations; this says whether
// the subscriber has actually connected to a publisher.
std::vector<std::pair<std::string, std::string>> inboundConnections(const std::string& node) {
  std::vector<std::pair<std::string, std::string>> out;
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return out;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return out;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue request, response;
  request[0] = ros::this_node::getName();
  if (!client.execute("getBusInfo", request, response) || response.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      response.size() < 3 || response[2].getType() != XmlRpc::XmlRpcValue::TypeArray) {
    return out;
  }
  XmlRpc::XmlRpcValue& bus = response[2];
  for (int i = 0; i < bus.size(); ++i) {
    XmlRpc::XmlRpcValue& c = bus[i];
    if (c.getType() != XmlRpc::XmlRpcValue::TypeArray || c.size() < 5) continue;
    if (static_cast<std::string>(c[2]) != "i") continue;
    out.emplace_back(static_cast<std::string>(c[4]), static_cast<std::string>(c[1]));
  }
  return out;
}

// Waits until the trainer is connected to `publisher_uri` (any publisher if empty) on
// each of `topics`.
bool waitTrainerConnected(const std::vector<std::string>& topics, const std::string& publisher_uri,
                          double timeout) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    const auto links = inboundConnections("/trainer");
    const bool all = std::all_of(topics.begin(), topics.end(), [&](const std::string& t) {
      return std::any_of(links.begin(), links.end(), [&](const auto& l) {
        return l.first == t && (publisher_uri.empty() || l.second == publisher_uri);
      });
    });
    if (all) return true;
    ros::WallDuration(0.1).sleep();
  }
  return false;
}

class TrainerLive : public testing::Test {
 protected:
  World& world() { return *g_world; }

  void pauseSims(bool pause) {
    for (const std::string& robot : kRobots) {
      std_srvs::SetBool srv;
      srv.request.data = pause;
      const std::string name = robot + "/sim/pause";
      ASSERT_TRUE(ros::service::waitForService(name, ros::Duration(kPatience))) << name;
      ASSERT_TRUE(ros::service::call(name, srv)) << name;
      ASSERT_TRUE(srv.response.success) << name << ": " << srv.response.message;
    }
  }

  // Pauses both sims and waits until nothing more comes and the trainer has taken
  // everything that was in flight; returns the trainer's counters then.
  TrainerDiag pauseAndSettle() {
    pauseSims(true);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kPatience);
    for (auto& r : world().robots) {
      while (r->secondsSinceLast() < kQuiet && ros::WallTime::now() < deadline) {
        ros::WallDuration(0.05).sleep();
      }
      EXPECT_GE(r->secondsSinceLast(), kQuiet) << r->robot() << " goes on while paused";
    }
    const auto diag = world().diagnostics->settled(kPatience);
    EXPECT_TRUE(diag) << "no settled trainer diagnostics; missing keys: "
                      << world().diagnostics->missingKeys();
    return diag.value_or(TrainerDiag{});
  }

  // Waits until the trainer is connected to this node's publisher on each robot's topic.
  bool injectorConnected() {
    std::vector<std::string> topics;
    for (const std::string& robot : kRobots) topics.push_back("/" + robot + "/transition");
    return waitTrainerConnected(topics, ros::XMLRPCManager::instance()->getServerURI(), kPatience);
  }

  // Saves through ~save_checkpoint and returns the announcement of the saved version.
  CheckpointInfo save() {
    cemrl_ros::SaveCheckpoint::Response res;
    EXPECT_TRUE(trainer_test::callSave("trainer/save_checkpoint", "", res, kPatience))
        << "the trainer's ~save_checkpoint did not answer";
    EXPECT_TRUE(res.success) << res.message;
    EXPECT_FALSE(res.message.empty());
    const auto info = world().checkpoints->withVersion(res.version, kPatience);
    EXPECT_TRUE(info) << "version " << res.version << " saved but not announced";
    if (info) {
      EXPECT_EQ(info->path, res.path);
    }
    return info.value_or(CheckpointInfo{});
  }
};

// The first update's checkpoint is announced (latched), lies in out_dir and loads; the
// ones after it were trained on more steps.
TEST_F(TrainerLive, AnnouncesLoadableCheckpoints) {
  ASSERT_NO_FATAL_FAILURE(pauseSims(false));
  const auto first =
      world().checkpoints->waitFor([](const CheckpointInfo& i) { return i.version >= 1; }, 40.0);
  ASSERT_TRUE(first) << "no checkpoint announced on /checkpoint";
  EXPECT_GE(first->env_steps, static_cast<uint64_t>(kMinTransitions))
      << "an update before ~min_transitions";
  EXPECT_GT(first->train_time, 0.0);
  EXPECT_EQ(fs::path(first->path).parent_path(), fs::path(world().out_dir));
  ASSERT_TRUE(fs::exists(first->path)) << first->path;

  std::unique_ptr<cemrl::CemrlModel> model;
  ASSERT_NO_THROW(model = cemrl::CemrlModel::load(first->path));
  // Later updates may have replaced the file since; never with an older model.
  EXPECT_GE(model->version, first->version);
  EXPECT_GE(model->env_steps, first->env_steps);
  EXPECT_EQ(model->config().encoder.hidden, std::vector<int>{16}) << "not tiny_train.yaml";
  EXPECT_EQ(model->config().env.robot, "half_cheetah");

  const auto later = world().checkpoints->waitFor(
      [&](const CheckpointInfo& i) { return i.version > first->version; }, 30.0);
  ASSERT_TRUE(later) << "no second update while both robots run";
  EXPECT_GT(later->env_steps, first->env_steps);
  EXPECT_GE(later->train_time, first->train_time);
}

// Between two quiet moments (both sims paused, everything taken), the trainer's env
// steps grow by exactly the learnable transitions both robots published; its received
// and skipped counters by all of them and by the reset markers.
TEST_F(TrainerLive, CountsTransitionsOfBothRobots) {
  ASSERT_TRUE(waitTrainerConnected({"/robot_1/transition", "/robot_2/transition"}, "", kPatience))
      << "the trainer is not connected to both robots";
  const TrainerDiag d0 = pauseAndSettle();
  const CheckpointInfo c0 = save();
  std::vector<RobotCounter::Counts> from;
  for (auto& r : world().robots) from.push_back(r->counts());

  ASSERT_NO_FATAL_FAILURE(pauseSims(false));
  // More than an episode (40 steps) each, so that reset markers come too.
  for (size_t i = 0; i < kRobots.size(); ++i) {
    ASSERT_TRUE(world().robots[i]->waitLearnable(from[i].learnable + 100, 30.0))
        << kRobots[i] << " does not run";
  }
  const TrainerDiag d1 = pauseAndSettle();
  const CheckpointInfo c1 = save();

  uint64_t learnable = 0, all = 0, skipped = 0, most = 0;
  for (size_t i = 0; i < kRobots.size(); ++i) {
    const RobotCounter::Counts to = world().robots[i]->counts();
    const uint64_t n = to.learnable - from[i].learnable;
    EXPECT_GE(n, 100u) << kRobots[i];
    EXPECT_GT(to.resets, from[i].resets) << kRobots[i] << ": no episode ended";
    learnable += n;
    most = std::max(most, n);
    all += to.all - from[i].all;
    skipped += (to.resets - from[i].resets) + (to.diverged - from[i].diverged);
  }
  EXPECT_EQ(c1.env_steps - c0.env_steps, learnable)
      << "env steps must count every learnable transition of both robots";
  EXPECT_GT(c1.env_steps - c0.env_steps, most) << "only one robot counted";
  EXPECT_EQ(d1.received - d0.received, all);
  EXPECT_EQ(d1.skipped - d0.skipped, skipped) << "reset markers must be skipped";
  EXPECT_EQ(d1.rejected, d0.rejected) << "well-formed transitions were rejected";
  EXPECT_GT(c1.version, c0.version);
  // The diagnostics count the same steps.
  const auto d2 = world().diagnostics->next(kPatience);
  ASSERT_TRUE(d2);
  EXPECT_EQ(d2->env_steps, c1.env_steps);
}

// The buffer saved in a checkpoint links each transition to its predecessor
// in the same episode of the same robot: every link continues the state (s of a step is
// s' of the one before). Episodes of robot_1 and robot_2 with the same number must not
// be linked to each other even when their steps arrive interleaved. The sims rarely
// interleave that finely (an episode takes milliseconds), so this node publishes such a
// pair itself, one step on each robot's topic in turn, on top of the sims' data.
TEST_F(TrainerLive, KeepsTheRobotsEpisodesApart) {
  ASSERT_TRUE(injectorConnected()) << "the trainer did not connect to this node's publishers";
  const TrainerDiag d0 = pauseAndSettle();
  const CheckpointInfo c0 = save();
  constexpr int kSteps = 10;
  for (int k = 1; k <= kSteps; ++k) {
    for (size_t r = 0; r < kRobots.size(); ++r) {
      // Exact binary fractions: s of step k+1 equals s' of step k also in float.
      auto value = [&](int step) { return static_cast<double>(r) + step / 64.0; };
      Transition t;
      t.header.stamp = ros::Time::now();
      t.header.frame_id = kInjectedFrame;
      t.episode = 9999;  // the same number on both robots
      t.step = k;
      t.state.assign(kStateDim, value(k - 1));
      t.next_state.assign(kStateDim, value(k));
      t.action.assign(kActionDim, 0.0);
      t.reward = -1.0;
      t.truncated = true;  // the gaits answer no episode's last step: no stray actions
      world().inject_pubs[r].publish(t);
      ros::WallDuration(0.005).sleep();  // keeps the two topics' order at the trainer
    }
  }
  const size_t injected = kSteps * kRobots.size();
  ASSERT_TRUE(world().diagnostics->waitFor(
      [&](const TrainerDiag& d) { return d.received >= d0.received + injected; }, kPatience))
      << "the trainer did not take the injected transitions";
  const CheckpointInfo info = save();
  EXPECT_EQ(info.env_steps, c0.env_steps + injected);
  ASSERT_FALSE(info.path.empty());
  std::unique_ptr<cemrl::CemrlModel> model;
  ASSERT_NO_THROW(model = cemrl::CemrlModel::load(info.path));
  const cemrl::CemrlConfig& config = model->config();
  ASSERT_TRUE(config.train.snapshot_buffer) << "tiny_train.yaml must snapshot the buffer";
  cemrl::ReplayBuffer buffer(config.train.buffer_capacity, static_cast<int>(kStateDim),
                             static_cast<int>(kActionDim), config.encoder.latent_dim);
  ASSERT_NO_THROW(buffer.deserialize(
      cemrl::Checkpoint::load(world().out_dir + "/checkpoint.ckpt").bytes("trainer.buffer")));
  ASSERT_GT(buffer.size(), 0);

  std::vector<int> slots(buffer.size());
  for (int i = 0; i < buffer.size(); ++i) slots[i] = buffer.slot(i);
  Eigen::MatrixXf previous, mask;
  buffer.gatherContexts(slots, 1, previous, mask);  // each slot's predecessor, if linked
  const int next_state_row = static_cast<int>(kStateDim + kActionDim) + 1;  // [s, a, r, s']
  // Nothing came after the injected ones: they are the newest slots.
  const size_t first_injected = slots.size() - injected;
  ASSERT_GE(slots.size(), injected);
  int links = 0, broken = 0, injected_links = 0;
  for (size_t b = 0; b < slots.size(); ++b) {
    if (mask(0, b) == 0.0f) continue;
    ++links;
    if (b >= first_injected) ++injected_links;
    const Eigen::VectorXf before = previous.block(next_state_row, b, kStateDim, 1);
    if (before != buffer.states().col(slots[b])) ++broken;
  }
  EXPECT_GT(links, buffer.size() / 2) << "hardly any transition linked to its predecessor";
  EXPECT_EQ(broken, 0) << "of " << links << " links, these join transitions that do not "
                       << "follow each other (another robot's episode?)";
  // Each injected episode: steps 2..kSteps link to the step before on the same robot.
  EXPECT_EQ(injected_links, static_cast<int>(injected - kRobots.size()));
}

// ~save_checkpoint with an empty path saves a newer version, announced and loadable; a
// path of its own is refused with a reason.
TEST_F(TrainerLive, SaveCheckpointRaisesTheVersion) {
  const auto before =
      world().checkpoints->waitFor([](const CheckpointInfo& i) { return i.version >= 1; }, 40.0);
  ASSERT_TRUE(before) << "no checkpoint announced";
  const uint32_t newest = world().checkpoints->latest()->version;

  cemrl_ros::SaveCheckpoint::Response res;
  ASSERT_TRUE(trainer_test::callSave("trainer/save_checkpoint", "", res, kPatience));
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_GT(res.version, newest);
  EXPECT_EQ(res.path, before->path);
  const auto info = world().checkpoints->withVersion(res.version, kPatience);
  ASSERT_TRUE(info) << "saved version " << res.version << " not announced";
  EXPECT_GE(info->env_steps, before->env_steps);
  std::unique_ptr<cemrl::CemrlModel> model;
  ASSERT_NO_THROW(model = cemrl::CemrlModel::load(res.path));
  EXPECT_GE(model->version, res.version);

  const std::string elsewhere = world().out_dir + "_elsewhere.ckpt";
  ASSERT_TRUE(trainer_test::callSave("trainer/save_checkpoint", elsewhere, res, kPatience));
  EXPECT_FALSE(res.success) << "a save to a path of the caller's was accepted";
  EXPECT_FALSE(res.message.empty());
  EXPECT_FALSE(fs::exists(elsewhere));
}

// Wrong sizes, NaN, inf and a step without a reset marker on robot_1/transition are
// rejected and counted; nothing reaches the buffer and the trainer keeps serving.
TEST_F(TrainerLive, SurvivesMalformedTransitions) {
  ASSERT_TRUE(injectorConnected()) << "the trainer did not connect to this node's publishers";
  const TrainerDiag d0 = pauseAndSettle();
  const CheckpointInfo c0 = save();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Transition good;
  good.header.stamp = ros::Time::now();
  good.header.frame_id = kInjectedFrame;
  good.episode = 999;
  good.step = 5;
  good.state.assign(kStateDim, 0.1);
  good.next_state.assign(kStateDim, 0.2);
  good.action.assign(kActionDim, 0.0);
  good.reward = -1.0;
  // The gait answers no episode's last step: the sim gets no stray actions from these.
  good.truncated = true;
  std::vector<Transition> bad(7, good);
  bad[0].state.resize(kStateDim - 1);
  bad[1].action.resize(kActionDim + 1);
  bad[2].state[3] = nan;
  bad[3].next_state[0] = nan;
  bad[4].reward = inf;
  bad[5].step = 0;  // a step 0 that is no reset marker
  bad[6].state.clear();
  bad[6].next_state.clear();
  bad[6].action.clear();
  for (const Transition& t : bad) world().inject_pubs[0].publish(t);

  const auto d1 = world().diagnostics->waitFor(
      [&](const TrainerDiag& d) { return d.received >= d0.received + bad.size(); }, kPatience);
  ASSERT_TRUE(d1) << "the trainer did not report the malformed transitions";
  EXPECT_EQ(d1->received, d0.received + bad.size());
  EXPECT_EQ(d1->rejected, d0.rejected + bad.size()) << "every one of them must be rejected";

  // Still serving, and none of them was learned from.
  const CheckpointInfo c1 = save();
  EXPECT_GT(c1.version, c0.version);
  EXPECT_EQ(c1.env_steps, c0.env_steps);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "trainer_live_test");
  ros::AsyncSpinner spinner(2);  // transitions keep arriving while a test waits
  spinner.start();
  World world;
  if (!world.nh.getParam("trainer/out_dir", world.out_dir) || world.out_dir.empty()) {
    ROS_FATAL("trainer/out_dir must be set (trainer_live.test)");
    return 1;
  }
  for (const std::string& robot : kRobots) {
    world.robots.push_back(std::make_unique<RobotCounter>(world.nh, robot));
  }
  world.checkpoints = std::make_unique<trainer_test::Checkpoints>(world.nh, "checkpoint");
  world.diagnostics = std::make_unique<trainer_test::Diagnostics>(world.nh, "trainer");
  for (const std::string& robot : kRobots) {
    world.inject_pubs.push_back(world.nh.advertise<Transition>(robot + "/transition", 100));
  }
  g_world = &world;
  const int rc = RUN_ALL_TESTS();
  // Paused sims give the trainer nothing to update on: out_dir can go (the last test
  // leaves them paused and the trainer idle).
  for (const std::string& robot : kRobots) {
    std_srvs::SetBool srv;
    srv.request.data = true;
    ros::service::call(robot + "/sim/pause", srv);
  }
  std::error_code ec;
  fs::remove_all(world.out_dir, ec);
  g_world = nullptr;
  spinner.stop();
  return rc;
}
