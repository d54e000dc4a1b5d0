// kill -9 of a training run at random moments (seeded), many trials: a forked child runs
// a tiny CemrlTrainer that writes model.ckpt and checkpoint.ckpt (with the replay buffer
// inside) every epoch and announces each epoch that returned. After each kill:
// - model.ckpt and checkpoint.ckpt always load (or are absent before the first save),
//   of the last announced version or of the one being written;
// - the checkpoint holds the buffer, of exactly the transition count it names, and
//   resume() works: every kill is resumable (no buffer.snapshot beside it to fall out
//   of step with);
// - a resumed run trains on and saves again;
// - the temporaries a kill leaves are found and removed by removeStaleTemporaries.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "cemrl/io/checkpoint.h"
#include "cemrl/train/cemrl_trainer.h"

namespace cemrl {
namespace {

namespace fs = std::filesystem;

constexpr int kTrials = 16;
const char* kFiles[] = {"model.ckpt", "checkpoint.ckpt"};

// As test_cemrl_trainer.cpp's tiny config, without evaluation and with a checkpoint
// every epoch, for as many epochs as the test lets it live.
const char* kConfig = R"(
env:
  episode_length: 40
  trigger: {mode: time, min_interval_steps: 10, max_interval_steps: 20}
encoder: {hidden: [16], context_length: 4}
decoder: {hidden: [16]}
reconstruction: {batch_size: 32, max_steps: 10, eval_interval: 5, patience: 20}
sac: {hidden: [16, 16]}
train: {epochs: 100000, seed: 5, buffer_capacity: 4000, collect_episodes: 1, sac_steps: 10, sac_batch_size: 32, checkpoint_every: 1}
eval: {episodes: 0}
)";

[[noreturn]] void trainForever(const CemrlConfig& config, const std::string& dir, int fd) {
  try {
    CemrlTrainer trainer(config, dir);
    int64_t v = 0;
    (void)!::write(fd, &v, sizeof v);
    trainer.run([&](const EpochLog&) {
      v = trainer.model().version;
      (void)!::write(fd, &v, sizeof v);
    });
  } catch (...) {
  }
  ::_exit(3);
}

// The last version the child announced before it died, or `last` if none came.
int64_t readLast(int fd, int64_t last) {
  int64_t v = -1;
  while (::read(fd, &v, sizeof v) == static_cast<ssize_t>(sizeof v)) last = v;
  return last;
}

TEST(TrainerKill, CheckpointsLoadAndEveryKillResumes) {
  const CemrlConfig config = CemrlConfig::fromText(kConfig);
  const std::string dir = testing::TempDir() + "cemrl_trainer_kill_" + std::to_string(::getpid());
  std::mt19937 rng(77);
  int resumed = 0, before_first = 0, temporaries = 0;
  double epoch_ms = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    fs::remove_all(dir);
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(fds[0]);
      trainForever(config, dir, fds[1]);
    }
    ::close(fds[1]);
    int64_t started = -1;
    ASSERT_EQ(::read(fds[0], &started, sizeof started), static_cast<ssize_t>(sizeof started));
    int64_t seen = 0;
    if (trial == 0) {
      // Measure an epoch (one announcement), then kill as in every other trial.
      const auto t0 = std::chrono::steady_clock::now();
      ASSERT_EQ(::read(fds[0], &seen, sizeof seen), static_cast<ssize_t>(sizeof seen));
      epoch_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    // Anywhere in the first three epochs (each ends with the three writes).
    const double wait = std::uniform_real_distribution<double>(0.0, 3.0 * epoch_ms)(rng);
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(wait));
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child ended by itself (status " << status << ")";
    const int64_t announced = readLast(fds[0], seen);
    ::close(fds[0]);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", killed after " + std::to_string(wait) +
                 " ms, last announced version " + std::to_string(announced));

    // Temporaries of the dead writer: found, removed, nothing else touched.
    for (const char* f : kFiles) {
      const bool left = fs::exists(dir + "/" + f + ".tmp." + std::to_string(child));
      temporaries += left;
      EXPECT_EQ(Checkpoint::removeStaleTemporaries(dir + "/" + f), left ? 1u : 0u) << f;
    }
    for (const auto& e : fs::directory_iterator(dir)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos)
          << e.path() << " left";
    }

    const std::string model_path = dir + "/model.ckpt", full_path = dir + "/checkpoint.ckpt";
    if (!fs::exists(full_path)) {
      EXPECT_EQ(announced, 0) << "an epoch returned, yet checkpoint.ckpt is missing";
      EXPECT_THROW(CemrlTrainer(config, dir).resume(), std::runtime_error);
      ++before_first;
      continue;
    }
    // Both load (CRC verified) and are the announced version or the one being written.
    const auto model = CemrlModel::load(model_path);
    const Checkpoint full = Checkpoint::load(full_path);
    const int64_t full_version = full.integer("meta.version");
    EXPECT_TRUE(full_version == announced || full_version == announced + 1) << full_version;
    EXPECT_TRUE(model->version == full_version || model->version == full_version + 1)
        << "model.ckpt " << model->version << ", checkpoint.ckpt " << full_version;

    // The buffer is in the checkpoint, of the count the checkpoint names (read here
    // independently of resume()), and nothing separate is left to disagree with it.
    EXPECT_FALSE(fs::exists(dir + "/buffer.snapshot"));
    CemrlTrainer trainer(config, dir);
    ASSERT_TRUE(full.has("trainer.buffer"));
    ReplayBuffer probe(config.train.buffer_capacity, trainer.buffer().obsDim(),
                       trainer.buffer().actionDim(), config.encoder.latent_dim);
    probe.deserialize(full.bytes("trainer.buffer"));
    EXPECT_EQ(probe.totalAdded(), static_cast<uint64_t>(full.integer("trainer.buffer_total")));
    EXPECT_GT(probe.totalAdded(), 0u);
    try {
      trainer.resume();
    } catch (const std::runtime_error& e) {
      FAIL() << "a kill left a run that does not resume: " << e.what();
    }
    EXPECT_EQ(trainer.model().version, static_cast<uint32_t>(full_version));
    EXPECT_EQ(trainer.buffer().totalAdded(), probe.totalAdded());
    ++resumed;
    // The first few resumed runs go on: one more epoch, saved and loadable.
    if (resumed <= 2) {
      trainer.runEpoch();
      EXPECT_EQ(CemrlModel::load(model_path)->version, static_cast<uint32_t>(full_version + 1));
    }
  }
  std::cout << "[ kills    ] " << kTrials << " kills of a training run (epoch " << epoch_ms
            << " ms): before the first checkpoint " << before_first << ", resumed " << resumed
            << "; temporaries left and removed " << temporaries << std::endl;
  // Every kill after the first checkpoint resumed (the loop fails the test otherwise).
  EXPECT_EQ(resumed + before_first, kTrials);
  EXPECT_GT(resumed, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cemrl
