// Relabelling a replay buffer: Relabeler::relabel (each stored transition through the
// encoder's hidden layers once) against relabelByWindows (every window encoded whole,
// each transition T times: the algorithm before it) in the same run, on the encoder of
// config/cheetah_non_stationary_vel.yaml (3 x 200 hidden, K = 1, D = 1, T = 10) over
// cheetah-sized transitions (19 observations, 6 actions) in 800-step episodes, fp32 (as
// the trainer relabels), 1 and 2 threads. Seconds are best-of-N wall and process CPU
// times; the ratio is relabelByWindows' time / relabel's (> 1: relabel faster). Exits
// non-zero if the two write different bits.
//
// Usage: relabel_bench [transitions] [repeats]   (default 150000 and 3)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>

#include "cemrl/data/normalizer.h"
#include "cemrl/data/replay_buffer.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/nn/sgemm_blocked.h"
#include "cemrl/train/relabeler.h"

namespace {

constexpr int kObs = 19, kAction = 6, kEpisodeLength = 800;

struct Seconds {
  double wall = 1e30, cpu = 1e30;  // best of the repeats, each on its own
};

// Wall time, and the CPU time of the whole process (all its threads): on a shared
// machine the CPU time is the steadier of the two.
template <typename F>
Seconds bestSeconds(F f, int repeats) {
  Seconds best;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    f();
    const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    best.wall = std::min(
        best.wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    best.cpu = std::min(best.cpu, cpu);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int transitions = argc > 1 ? std::atoi(argv[1]) : 150000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  if (transitions < 1 || repeats < 1) {
    std::fprintf(stderr, "usage: relabel_bench [transitions >= 1] [repeats >= 1]\n");
    return 2;
  }
  cemrl::ReplayBuffer buffer(transitions, kObs, kAction, 1);
  std::mt19937_64 rng(1);
  std::normal_distribution<float> normal;
  Eigen::VectorXf state(kObs), next(kObs), action(kAction);
  for (int i = 0; i < transitions; ++i) {
    for (int d = 0; d < kObs; ++d) state[d] = normal(rng), next[d] = normal(rng);
    for (int d = 0; d < kAction; ++d) action[d] = normal(rng);
    const int step = i % kEpisodeLength + 1;
    buffer.add(i / kEpisodeLength + 1, step, state, action, normal(rng), next,
               step == kEpisodeLength);
  }
  cemrl::Normalizer normalizer(buffer.featureDim());
  normalizer.fit(buffer);
  cemrl::EncoderConfig config;  // its defaults: the cheetah configs' encoder
  config.input_dim = buffer.featureDim();
  cemrl::GmmEncoder<float> encoder(config, rng);
  cemrl::ReplayBuffer reference = buffer;
  cemrl::Relabeler relabeler;

  std::printf("relabel_bench: %d transitions (%d-step episodes), encoder %d -> 3 x 200, T %d, "
              "float kernel %s\n",
              transitions, kEpisodeLength, config.input_dim, config.context_length,
              cemrl::nn::sgemmKernelName() ? cemrl::nn::sgemmKernelName() : "none (Eigen)");
  std::printf("%-8s %-5s %18s %12s %8s\n", "threads", "time", "relabelByWindows_s", "relabel_s",
              "ratio");
  bool all_same = true;
  for (int threads : {1, 2}) {
    encoder.setThreads(threads);
    const Seconds windows =
        bestSeconds([&] { relabeler.relabelByWindows(reference, encoder, normalizer); }, repeats);
    const Seconds once =
        bestSeconds([&] { relabeler.relabel(buffer, encoder, normalizer); }, repeats);
    const bool same = std::memcmp(reference.latents().data(), buffer.latents().data(),
                                  sizeof(float) * buffer.latents().size()) == 0;
    all_same = all_same && same;
    std::printf("%-8d %-5s %18.3f %12.3f %7.2fx\n", threads, "wall", windows.wall, once.wall,
                windows.wall / once.wall);
    std::printf("%-8d %-5s %18.3f %12.3f %7.2fx\n", threads, "cpu", windows.cpu, once.cpu,
                windows.cpu / once.cpu);
    std::printf("%-8d same bits: %s\n", threads, same ? "yes" : "NO");
  }
  return all_same ? 0 : 1;
}
