// kill -9 while a checkpoint is being written: many trials, each a forked child that saves
// a large checkpoint over and over and announces every save that returned; the parent
// kills it at a random moment (seeded) and checks that the file on disk is always a
// complete checkpoint of the last announced save or of the one after it (killed after
// the rename but before the announcement), or absent before the first save; that the
// temporary the kill left behind is found and removed by removeStaleTemporaries; and that
// nothing else is left in the directory.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cemrl/io/checkpoint.h"

namespace cemrl {
namespace {

namespace fs = std::filesystem;

constexpr int kTrials = 40;
constexpr std::size_t kPayloadBytes = 2 << 20;  // a replay-buffer snapshot's size class

std::string freshDir(const std::string& name) {
  const std::string dir =
      testing::TempDir() + "cemrl_kill_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Save number k: a payload every byte of which says k, and k itself.
Checkpoint numbered(int64_t k) {
  Checkpoint c;
  c.putInt("k", k);
  c.putBytes("payload", std::vector<uint8_t>(kPayloadBytes, static_cast<uint8_t>(k % 251)));
  c.putFloats("weights", Eigen::MatrixXf::Constant(64, 64, static_cast<float>(k)));
  return c;
}

// Child: announces "started" (0), then saves 1, 2, ... announcing each after it returned.
[[noreturn]] void saveForever(const std::string& path, int announce_fd) {
  try {
    int64_t k = 0;
    (void)!::write(announce_fd, &k, sizeof k);
    for (k = 1;; ++k) {
      numbered(k).save(path);
      (void)!::write(announce_fd, &k, sizeof k);
    }
  } catch (...) {
  }
  ::_exit(3);
}

// Every announcement the child wrote before it died.
std::vector<int64_t> readAnnouncements(int fd) {
  std::vector<int64_t> out;
  int64_t k;
  while (::read(fd, &k, sizeof k) == static_cast<ssize_t>(sizeof k)) out.push_back(k);
  return out;
}

TEST(CheckpointKill, LastCompleteSaveAlwaysLoadsAndTemporariesAreRemoved) {
  const std::string dir = freshDir("plain");
  const std::string path = dir + "/ckpt";
  // One save's duration sets the range of kill moments: up to about five saves.
  const auto t0 = std::chrono::steady_clock::now();
  numbered(0).save(dir + "/probe");
  const double save_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  fs::remove(dir + "/probe");

  std::mt19937 rng(20240607);
  std::uniform_real_distribution<double> delay_ms(0.0, 5.0 * std::max(save_ms, 2.0));
  int absent = 0, at_announced = 0, one_ahead = 0, left_temporary = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    fs::remove(path);
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(fds[0]);
      saveForever(path, fds[1]);
    }
    ::close(fds[1]);
    int64_t started = -1;
    ASSERT_EQ(::read(fds[0], &started, sizeof started), static_cast<ssize_t>(sizeof started));
    // A few trials kill it at once: before the first save completes.
    const double wait = trial % 8 == 0 ? 0.0 : delay_ms(rng);
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(wait));
    // The child is alive: its temporary, if it is writing one, is not stale (were it
    // removed, the child's save would fail and it would exit by itself, caught below).
    EXPECT_EQ(Checkpoint::removeStaleTemporaries(path), 0u);
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "trial " << trial << ": the child ended by itself (status " << status << ")";
    const std::vector<int64_t> said = readAnnouncements(fds[0]);
    ::close(fds[0]);
    const int64_t announced = said.empty() ? 0 : said.back();

    SCOPED_TRACE("trial " + std::to_string(trial) + ", killed after " + std::to_string(wait) +
                 " ms, last announced save " + std::to_string(announced));
    if (!fs::exists(path)) {
      EXPECT_EQ(announced, 0) << "a save returned, yet its file is gone";
      ++absent;
    } else {
      const Checkpoint c = Checkpoint::load(path);  // throws on a partial or corrupted file
      const int64_t k = c.integer("k");
      EXPECT_TRUE(k == announced || k == announced + 1) << "file holds save " << k;
      (k == announced ? at_announced : one_ahead)++;
      const std::vector<uint8_t>& payload = c.bytes("payload");
      ASSERT_EQ(payload.size(), kPayloadBytes);
      EXPECT_TRUE(std::all_of(payload.begin(), payload.end(), [&](uint8_t b) {
        return b == static_cast<uint8_t>(k % 251);
      })) << "payload mixes saves";
      EXPECT_EQ(c.floats("weights")(63, 63), static_cast<float>(k));
    }
    // What the kill left: at most the file and the dead child's temporary.
    const std::string tmp = "ckpt.tmp." + std::to_string(child);
    for (const std::string& name : listDir(dir)) {
      EXPECT_TRUE(name == "ckpt" || name == tmp) << "unexpected file " << name;
    }
    const bool had_tmp = fs::exists(dir + "/" + tmp);
    left_temporary += had_tmp;
    EXPECT_EQ(Checkpoint::removeStaleTemporaries(path), had_tmp ? 1u : 0u);
    EXPECT_FALSE(fs::exists(dir + "/" + tmp));
    // A later run saves over whatever the kill left.
    if (trial % 10 == 9) {
      numbered(1000 + trial).save(path);
      EXPECT_EQ(Checkpoint::load(path).integer("k"), 1000 + trial);
    }
  }
  std::cout << "[ kills    ] " << kTrials << " kills (one save: " << save_ms << " ms): file absent "
            << absent << ", at the announced save " << at_announced << ", one save ahead of it "
            << one_ahead << "; temporaries left and removed " << left_temporary << std::endl;
  EXPECT_GT(left_temporary, 0) << "no kill fell inside a save: widen the kill moments";
  fs::remove_all(dir);
}

TEST(CheckpointKill, RemoveStaleTemporariesKeepsLiveWritersAndOtherFiles) {
  const std::string dir = freshDir("stale");
  const std::string path = dir + "/model.ckpt";
  auto touch = [&](const std::string& name) { std::ofstream(dir + "/" + name) << "x"; };
  // A pid that is certainly dead: a reaped child's.
  const pid_t dead = ::fork();
  ASSERT_GE(dead, 0);
  if (dead == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);
  const std::string live = std::to_string(::getppid());  // the test runner's parent
  touch("model.ckpt");
  touch("model.ckpt.tmp." + std::to_string(dead));        // stale: removed
  touch("model.ckpt.tmp." + std::to_string(::getpid()));  // own: removed
  touch("model.ckpt.tmp." + live);                        // a live writer: kept
  touch("model.ckpt.tmp.0" + std::to_string(dead));       // not a pid save() writes
  touch("model.ckpt.tmp.abc");
  touch("model.ckpt.tmp.");
  touch("other.ckpt.tmp." + std::to_string(dead));  // another file's
  touch("xmodel.ckpt.tmp." + std::to_string(dead));
  fs::create_directory(dir + "/model.ckpt.tmp.1" + std::to_string(dead));  // a directory
  EXPECT_EQ(Checkpoint::removeStaleTemporaries(path), 2u);
  std::vector<std::string> kept{"model.ckpt",
                                "model.ckpt.tmp.",
                                "model.ckpt.tmp.0" + std::to_string(dead),
                                "model.ckpt.tmp.1" + std::to_string(dead),
                                "model.ckpt.tmp." + live,
                                "model.ckpt.tmp.abc",
                                "other.ckpt.tmp." + std::to_string(dead),
                                "xmodel.ckpt.tmp." + std::to_string(dead)};
  std::sort(kept.begin(), kept.end());
  EXPECT_EQ(listDir(dir), kept);
  EXPECT_EQ(Checkpoint::removeStaleTemporaries(path), 0u);
  EXPECT_EQ(Checkpoint::removeStaleTemporaries(dir + "/missing/model.ckpt"), 0u);
  // A relative path works on the current directory.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  touch("model.ckpt.tmp." + std::to_string(dead));
  EXPECT_EQ(Checkpoint::removeStaleTemporaries("model.ckpt"), 1u);
  fs::current_path(cwd);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cemrl
