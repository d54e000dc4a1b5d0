// Rostest of trainer_node on bag files (trainer_bag.test). A trainer reads its bags once,
// at start, so this node writes them first and then starts the trainers itself, each
// with `roslaunch cemrl_ros train_from_bag.launch` (so the launch file's splitting of
// `bags` is tested too) against rostest's master, its output in a log file:
//   mixed: a missing path, a bag without the topic, the good bag, a truncated copy of it
//   bad:   only bad ones (missing, no topic, wrong message type, not a bag, truncated, a
//          transition whose state length was inflated to 8 GiB in the file)
//   batch: train_from_bag.launch epochs:=3 on the good bag's transitions stored as
//          `rosbag record /transition` stores them (absolute name), with the default
//          bag_topic: it must run its epochs, write and announce its final checkpoint,
//          exit 0 and end the launch by itself
//   batch_bad: trainer_node alone (rosrun, for its exit status) in batch mode on bad
//          bags only: exit status 1
//   (mixed and bad run with epochs:=0: serving, as a live trainer)
// The good bag holds three short episodes of an in-process cemrl::Environment (zero and
// random actions) with their reset markers, one diverged step and another topic's
// messages in between.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>

#include "cemrl/env/environment.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/config/cemrl_config.h"
#include "cemrl_ros/Transition.h"
#include "cemrl_ros/msg_conversions.h"
#include "trainer_fixture.h"

namespace {

using cemrl_ros::CheckpointInfo;
using cemrl_ros::Transition;

namespace fs = std::filesystem;

// How long anything prompt may take on a loaded machine; a roslaunch startup is slower.
constexpr double kPatience = 10.0;
constexpr double kStartup = 40.0;
// The name record.launch's bags store (rosbag record keeps a relative name as given) and
// train_from_bag.launch's default bag_topic.
const char* const kTopic = "transition";

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The good bag: episodes of the tiny config's environment, as sim_node would publish
// them. Returns the number of learnable transitions (neither reset marker nor diverged).
uint64_t writeGoodBag(const std::string& path, const cemrl::EnvConfig& config,
                      const std::string& topic = kTopic) {
  cemrl::Environment env(config);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  uint64_t learnable = 0;
  auto write = [&](const cemrl::Transition& t, bool diverged) {
    Transition msg;
    cemrl_ros::toMsg(t, msg);
    msg.header.stamp = ros::Time(100.0 + t.time);
    msg.header.frame_id = "world";
    msg.diverged = diverged;
    if (diverged) msg.truncated = true;
    bag.write(topic, msg.header.stamp, msg);
    if (!msg.reset && !msg.diverged) ++learnable;
    // Another topic in between, which the trainer must leave alone.
    std_msgs::String other;
    other.data = "not a transition";
    bag.write("/chatter", msg.header.stamp, other);
  };
  // Whole episodes with zero and random actions, then one cut short with a diverged
  // step at its end (a sim marks its last step so when the physics blows up).
  Eigen::VectorXd action(env.actionDim());
  for (int episode = 0; episode < 3; ++episode) {
    write(env.reset(1000 + episode), false);
    for (int k = 0; !env.episodeOver() && !(episode == 2 && k == 15); ++k) {
      if (episode == 0) {
        action.setZero();
      } else {
        for (int i = 0; i < action.size(); ++i) action[i] = uniform(rng);
      }
      write(env.step(action), false);
    }
  }
  cemrl::Transition diverged = env.lastTransition();
  diverged.step += 1;
  diverged.state = diverged.next_state;
  diverged.reward = 0.0;
  diverged.time += env.dt();
  write(diverged, true);
  bag.close();
  return learnable;
}

// Transitions, but on another robot's topic only, and chatter.
void writeBagWithoutTheTopic(const std::string& path, const cemrl::EnvConfig& config) {
  cemrl::Environment env(config);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  Transition msg;
  cemrl_ros::toMsg(env.reset(7), msg);
  msg.header.stamp = ros::Time(100.0);
  bag.write("/robot_9/transition", msg.header.stamp, msg);
  std_msgs::String other;
  other.data = "chatter";
  bag.write("/chatter", msg.header.stamp, other);
  bag.close();
}

// The topic holds another message type.
void writeBagWithWrongType(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  std_msgs::String other;
  other.data = "not a transition";
  bag.write(kTopic, ros::Time(100.0), other);
  bag.close();
}

// One transition whose state array declares 2^30 doubles (8 GiB): ROS's decoder would
// allocate them; the trainer must refuse the message from its bytes.
void writeInflatedBag(const std::string& path, const cemrl::EnvConfig& config) {
  const std::string marker = "inflated_7f3a";
  {
    cemrl::Environment env(config);
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    Transition msg;
    cemrl_ros::toMsg(env.reset(7), msg);
    msg.reset = false;
    msg.step = 1;
    msg.header.stamp = ros::Time(100.0);
    msg.header.frame_id = marker;
    bag.write(kTopic, msg.header.stamp, msg);
  }
  std::string bytes = readText(path);
  // After the frame_id: episode, step, reset (9 bytes), then the state length.
  const size_t at = bytes.find(marker);
  if (at == std::string::npos) throw std::runtime_error("marker not found in " + path);
  const size_t prefix = at + marker.size() + 9;
  const uint32_t huge = 1u << 30;
  for (int i = 0; i < 4; ++i) bytes[prefix + i] = static_cast<char>(huge >> (8 * i));
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// A bag cut off in the middle, as a crashed recorder leaves it.
void writeTruncated(const std::string& from, const std::string& to) {
  const std::string bytes = readText(from);
  std::ofstream(to, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
}

// A roslaunch started by this node, its output in a log file. Killed with this node
// (PR_SET_PDEATHSIG) should the test die first; stopped with SIGINT like Ctrl-C.
class Launch {
 public:
  Launch(const std::vector<std::string>& args, const std::string& log) : log_(log) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
      execvp(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Launch() { stop(); }

  // Waits for the process to end by itself: its exit status, or -1 on timeout (it is
  // left running) or death by a signal.
  int wait(double timeout) {
    for (int i = 0; i < static_cast<int>(timeout * 10); ++i) {
      if (pid_ <= 0) return status_;
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return status_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return -1;
  }

  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == 0) return true;
    pid_ = -1;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return false;
  }
  void stop() {
    if (!running()) return;
    kill(pid_, SIGINT);
    for (int i = 0; i < 200 && running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (running()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  std::string log() const { return readText(log_); }

 private:
  std::string log_;
  pid_t pid_ = -1;
  int status_ = -1;
};

// Lines of `log` that mention `text`.
std::vector<std::string> linesWith(const std::string& log, const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find(text) != std::string::npos) out.push_back(line);
  }
  return out;
}

// Whether the trainer's log reports a problem with `bag` at ERROR level.
testing::AssertionResult reportsError(const std::string& log, const std::string& bag) {
  for (const std::string& line : linesWith(log, "'" + bag + "'")) {
    if (line.find("ERROR") != std::string::npos) return testing::AssertionSuccess();
  }
  return testing::AssertionFailure() << "no ERROR line names " << bag << "; the log:\n" << log;
}

struct World {
  std::string dir, config;
  std::string good, no_topic, wrong_type, not_a_bag, truncated, inflated, missing;
  uint64_t learnable = 0;
  std::string recorded;  // the good bag's transitions under /transition
  std::unique_ptr<Launch> mixed, bad, batch, batch_bad;
  std::unique_ptr<trainer_test::Checkpoints> mixed_checkpoints, bad_checkpoints, batch_checkpoints;
};
World* g_world = nullptr;

class TrainerBag : public testing::Test {
 protected:
  World& world() { return *g_world; }
};

// The good bag is learned from exactly: one update on its learnable transitions, a
// checkpoint that loads, and the bad bags around it add nothing.
TEST_F(TrainerBag, LearnsFromTheBag) {
  ASSERT_EQ(world().learnable, 95u) << "the good bag is not what this test expects";
  const auto first = world().mixed_checkpoints->waitFor(
      [](const CheckpointInfo& i) { return i.version >= 1; }, kStartup);
  ASSERT_TRUE(first) << "no checkpoint on /mixed/checkpoint; the trainer's log:\n"
                     << world().mixed->log();
  EXPECT_EQ(first->version, 1u);
  EXPECT_EQ(first->env_steps, world().learnable)
      << "env steps must be the bag's transitions less reset markers and diverged steps";
  EXPECT_EQ(fs::path(first->path), fs::path(world().dir) / "out_mixed" / "model.ckpt");
  ASSERT_TRUE(fs::exists(first->path));
  std::unique_ptr<cemrl::CemrlModel> model;
  ASSERT_NO_THROW(model = cemrl::CemrlModel::load(first->path));
  EXPECT_EQ(model->version, 1u);
  EXPECT_EQ(model->env_steps, world().learnable);
  EXPECT_EQ(model->epoch, 1);

  // Nothing more to learn from, and the node still serves.
  cemrl_ros::SaveCheckpoint::Response res;
  ASSERT_TRUE(trainer_test::callSave("/mixed/trainer/save_checkpoint", "", res, kPatience));
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.version, 2u);
  const auto saved = world().mixed_checkpoints->withVersion(2, kPatience);
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->env_steps, world().learnable);

  const std::string log = world().mixed->log();
  EXPECT_TRUE(reportsError(log, world().missing));
  EXPECT_TRUE(reportsError(log, world().no_topic));
  EXPECT_TRUE(reportsError(log, world().truncated));
  EXPECT_FALSE(reportsError(log, world().good)) << "the good bag was reported as bad";
}

// Only bad bags: each one reported at ERROR level with its path; the node learns
// nothing and keeps serving.
TEST_F(TrainerBag, ReportsBadBagsAndKeepsRunning) {
  // The save waits for the training thread, which reads the bags first: when it answers,
  // every bag has been dealt with.
  cemrl_ros::SaveCheckpoint::Response res;
  ASSERT_TRUE(trainer_test::callSave("/bad/trainer/save_checkpoint", "", res, kStartup))
      << "the trainer on bad bags does not serve; its log:\n"
      << world().bad->log();
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.version, 1u) << "an update without data";
  const auto saved = world().bad_checkpoints->withVersion(res.version, kPatience);
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->env_steps, 0u) << "transitions from bad bags";
  EXPECT_TRUE(world().bad->running()) << "the trainer's launch ended";

  const std::string log = world().bad->log();
  EXPECT_FALSE(linesWith(log, "corrupt message").empty()) << log;
  for (const std::string* bag : {&world().missing, &world().no_topic, &world().wrong_type,
                                 &world().not_a_bag, &world().truncated, &world().inflated}) {
    EXPECT_TRUE(reportsError(log, *bag));
  }
  // And it still answers a second time.
  ASSERT_TRUE(trainer_test::callSave("/bad/trainer/save_checkpoint", "", res, kPatience));
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.version, 2u);
}

// Batch mode from a bag as `rosbag record /transition` writes it: the epochs run, the
// final checkpoint is written and announced, the trainer exits 0 and roslaunch ends.
TEST_F(TrainerBag, BatchRunsItsEpochsWritesTheCheckpointAndExits) {
  const int status = world().batch->wait(kStartup + 60.0);
  const std::string log = world().batch->log();
  ASSERT_EQ(status, 0) << "roslaunch did not end by itself with the batch; its log:\n" << log;
  // roslaunch itself exits 0 either way: the trainer's own exit is in its log.
  EXPECT_FALSE(linesWith(log, "process has finished cleanly").empty())
      << "the trainer did not exit with status 0; the log:\n" << log;
  for (const char* line : {"epoch 1/3", "epoch 2/3", "epoch 3/3"}) {
    const auto lines = linesWith(log, line);
    ASSERT_EQ(lines.size(), 1u) << "progress line '" << line << "'; the log:\n" << log;
    EXPECT_NE(lines[0].find("ETA"), std::string::npos) << lines[0];
  }
  EXPECT_TRUE(linesWith(log, "epoch 4/").empty()) << log;
  const std::string path = world().dir + "/out_batch/model.ckpt";
  ASSERT_FALSE(linesWith(log, "final checkpoint " + path).empty()) << log;
  ASSERT_TRUE(fs::exists(path));
  std::unique_ptr<cemrl::CemrlModel> model;
  ASSERT_NO_THROW(model = cemrl::CemrlModel::load(path));
  EXPECT_EQ(model->epoch, 3);
  EXPECT_EQ(model->env_steps, world().learnable);
  // Announced before the exit (latched, so a late subscriber has it too).
  const auto announced = world().batch_checkpoints->withVersion(model->version, kPatience);
  ASSERT_TRUE(announced) << "the final checkpoint was not announced on /batch/checkpoint";
  EXPECT_EQ(fs::path(announced->path), fs::path(path));
}

TEST_F(TrainerBag, BatchWithoutReadableBagsExitsNonZero) {
  const int status = world().batch_bad->wait(kStartup + 30.0);
  const std::string log = world().batch_bad->log();
  EXPECT_EQ(status, 1) << "trainer_node's exit status; its log:\n" << log;
  EXPECT_FALSE(linesWith(log, "could be read or had transitions on").empty()) << log;
  EXPECT_FALSE(fs::exists(world().dir + "/out_batch_bad/model.ckpt"));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "trainer_bag_test");
  ros::NodeHandle nh;
  World world;
  if (!ros::NodeHandle("~").getParam("train_config", world.config)) {
    ROS_FATAL("~train_config must be set (trainer_bag.test)");
    return 1;
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  int rc = 1;
  try {
    world.dir = trainer_test::makeTempDir("trainer_bag_");
    const cemrl::EnvConfig env = cemrl::CemrlConfig::fromFile(world.config).env;
    world.good = world.dir + "/good.bag";
    world.no_topic = world.dir + "/no_topic.bag";
    world.wrong_type = world.dir + "/wrong_type.bag";
    world.not_a_bag = world.dir + "/not_a_bag.bag";
    world.truncated = world.dir + "/truncated.bag";
    world.inflated = world.dir + "/inflated.bag";
    world.missing = world.dir + "/missing.bag";
    world.learnable = writeGoodBag(world.good, env);
    world.recorded = world.dir + "/recorded.bag";
    if (writeGoodBag(world.recorded, env, "/transition") != world.learnable) {
      throw std::runtime_error("the recorded bag differs from the good one");
    }
    writeBagWithoutTheTopic(world.no_topic, env);
    writeBagWithWrongType(world.wrong_type);
    std::ofstream(world.not_a_bag) << "this is not a bag file\n";
    writeTruncated(world.good, world.truncated);
    writeInflatedBag(world.inflated, env);

    world.mixed_checkpoints = std::make_unique<trainer_test::Checkpoints>(nh, "/mixed/checkpoint");
    world.bad_checkpoints = std::make_unique<trainer_test::Checkpoints>(nh, "/bad/checkpoint");
    world.batch_checkpoints = std::make_unique<trainer_test::Checkpoints>(nh, "/batch/checkpoint");
    // One update once the good bag is in: both its thresholds are its size.
    const std::string per_update = std::to_string(world.learnable);
    auto launch = [&](const std::string& ns, const std::string& bags) {
      return std::make_unique<Launch>(
          std::vector<std::string>{"roslaunch", "--skip-log-check", "cemrl_ros",
                                   "train_from_bag.launch", "ns:=" + ns, "bags:=" + bags,
                                   "config:=" + world.config,
                                   "out_dir:=" + world.dir + "/out_" + ns,
                                   "transitions_per_update:=" + per_update,
                                   "min_transitions:=" + per_update, "epochs:=0"},
          world.dir + "/" + ns + ".log");
    };
    // Commas and spaces both separate bags.
    world.mixed = launch("mixed", world.missing + "," + world.no_topic + " " + world.good + "," +
                                      world.truncated);
    world.bad = launch("bad", world.missing + " " + world.no_topic + " " + world.wrong_type + " " +
                                  world.not_a_bag + " " + world.truncated + " " + world.inflated);
    // The default bag_topic (transition) must find /transition.
    world.batch = std::make_unique<Launch>(
        std::vector<std::string>{"roslaunch", "--skip-log-check", "cemrl_ros",
                                 "train_from_bag.launch", "ns:=batch", "bags:=" + world.recorded,
                                 "config:=" + world.config, "out_dir:=" + world.dir + "/out_batch",
                                 "epochs:=3"},
        world.dir + "/batch.log");
    world.batch_bad = std::make_unique<Launch>(
        std::vector<std::string>{"rosrun", "cemrl_ros", "trainer_node", "__name:=trainer",
                                 "__ns:=/batch_bad", "_config_file:=" + world.config,
                                 "_out_dir:=" + world.dir + "/out_batch_bad", "_epochs:=2",
                                 "_bags:=" + world.missing + "," + world.no_topic + "," +
                                     world.wrong_type + "," + world.truncated},
        world.dir + "/batch_bad.log");
    g_world = &world;
    rc = RUN_ALL_TESTS();
  } catch (const std::exception& e) {
    ROS_FATAL("trainer_bag: %s", e.what());
  }
  g_world = nullptr;
  if (world.mixed) world.mixed->stop();
  if (world.bad) world.bad->stop();
  if (world.batch) world.batch->stop();
  if (world.batch_bad) world.batch_bad->stop();
  spinner.stop();
  std::error_code ec;
  if (!world.dir.empty()) fs::remove_all(world.dir, ec);
  return rc;
}
