// Learning benchmarks of our own network code, one thread (and the SAC update once more
// with SacConfig::threads = 2, key sac_update_2t, and the ELBO steps with encoder and
// decoder threads = 2, elbo_*_2t): a full SAC update, the CEMRL
// ELBO training step (PEARL widths and the released widths) and the per-tick latencies
// (belief over the context window, deterministic policy forward at batch 1).
// bench/pytorch_baseline.py does the same computations in PyTorch and
// bench/run_learning_bench.sh prints both side by side.
//
// Output: human-readable lines, plus one machine-readable line per measurement:
//   RESULT <key> step <median ms> <min ms> <median process CPU ms> <matrix-product FLOPs>
//   RESULT <key> latency <p50 us> <p99 us> 0 0
// (CPU time is less sensitive than wall time to other work on a shared machine.)
//
// --precision bf16: the training steps run with nn::ScopedGemmPrecision(Bf16) (bf16
// operands, fp32 accumulation: what train.precision bf16 trains with) and their keys get
// the suffix _bf16; the per-tick latencies are not run (inference stays fp32 in every
// node). It also prints the bf16 kernel (SETTING bf16_kernel) and, where the CPU has
// AVX512-BF16, one core's vdpbf16ps peak measured as gemm_bf16_bench does (SETTING
// bf16_peak_gflops_per_core). Default fp32: the output of before, unchanged.
//
// Usage: learning_bench [--rounds N] [--calls N] [--quick] [--only key,key,...]
//                       [--precision fp32|bf16]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "cemrl/data/normalizer.h"
#include "cemrl/model/decoder.h"
#include "cemrl/model/elbo.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/model/sac.h"
#include "cemrl/model/task_inference.h"
#include "cemrl/nn/adam.h"
#include "cemrl/nn/gemm_bf16.h"
#include "bf16_peak.h"
#include "cemrl/nn/param.h"
#include "cemrl/nn/random.h"
#include "cemrl/nn/sgemm_blocked.h"

#if defined(__AVX2__) || defined(__AVX512F__) || (defined(__GNUC__) && defined(__x86_64__))
#include <immintrin.h>
#endif

namespace {

using Clock = std::chrono::steady_clock;
using Widths = std::vector<long>;

// Cheetah shapes (docs/training.md, Environments; the config files).
constexpr int kObs = 20;
constexpr int kAction = 6;
constexpr int kLatent = 1;
constexpr int kFeature = 2 * kObs + kAction + 1;  // [s, a, r, s'] = 47
constexpr int kBatch = 256;

struct Options {
  int rounds = 7;     // timed rounds per training step; the median is reported
  int calls = 20000;  // timed calls per latency measurement
  double step_scale = 1.0;
  std::string only;  // comma-separated keys to run (without _bf16); empty: all
  cemrl::nn::Precision precision = cemrl::nn::Precision::Fp32;

  bool wanted(const std::string& key) const {
    return only.empty() || ("," + only + ",").find("," + key + ",") != std::string::npos;
  }
};

// One core's float FMA peak for the widest vectors this build uses, measured: independent
// accumulators (more than FMA latency x FMA ports), about 0.3 s. The % of peak printed by
// run_learning_bench.sh is against this, so it holds on whatever CPU runs the bench.
// Not inlined: inside main, GCC 12 stored all 24 accumulators to the stack every
// iteration, which held Zen 5 to a third of its peak (77.7 of 230 GFLOP/s).
__attribute__((noinline)) double measuredPeakGflops() {
#if defined(__AVX512F__)
  using V = __m512;
  constexpr int kLanes = 16, kAcc = 24;  // of 32 registers
  auto fma = [](V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); };
  auto set = [](float x) { return _mm512_set1_ps(x); };
  auto first = [](V v) { return _mm512_cvtss_f32(v); };
#elif defined(__AVX2__) && defined(__FMA__)
  using V = __m256;
  constexpr int kLanes = 8, kAcc = 12;  // of 16 registers (more spill to the stack)
  auto fma = [](V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); };
  auto set = [](float x) { return _mm256_set1_ps(x); };
  auto first = [](V v) { return _mm256_cvtss_f32(v); };
#else
  return 0.0;
#endif
#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
  V acc[kAcc];
  for (int i = 0; i < kAcc; ++i) acc[i] = set(0.001f * static_cast<float>(i));
  const V a = set(0.9999f), b = set(1e-4f);
  const long iterations = 20000000;
  const auto start = Clock::now();
  for (long it = 0; it < iterations; ++it) {
#pragma GCC unroll 24
    for (int i = 0; i < kAcc; ++i) acc[i] = fma(a, b, acc[i]);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  float sink = 0.0f;
  for (int i = 0; i < kAcc; ++i) sink += first(acc[i]);
  if (sink == -1.0f) std::printf(" ");  // keeps the loop's result alive
  return static_cast<double>(iterations) * kAcc * kLanes * 2.0 / seconds * 1e-9;
#endif
}


double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Process CPU time (all threads), ms.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(const std::vector<double>& sorted, double p) {
  const auto i = static_cast<std::size_t>(std::lround(p * static_cast<double>(sorted.size() - 1)));
  return sorted[std::min(i, sorted.size() - 1)];
}

// ------------------------------------------------------------------ FLOP counts
// Matrix products of an MLP with the given widths on n samples, 2*m*n*k each.
double forwardFlops(const Widths& w, long n) {
  double f = 0.0;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) f += 2.0 * n * w[i] * w[i + 1];
  return f;
}

// Backward: every layer's weight gradient, and the input gradient of every layer but the
// first unless first_input_grad (an input that needs a gradient: the critics' action in
// the actor loss, the decoder's z).
double backwardFlops(const Widths& w, long n, bool first_input_grad) {
  double f = 2.0 * forwardFlops(w, n);
  if (!first_input_grad) f -= 2.0 * n * w[0] * w[1];
  return f;
}

struct FlopItem {
  std::string what;
  double flops;
};

double printFlops(const char* title, const std::vector<FlopItem>& items) {
  double total = 0.0;
  std::printf("FLOPs assumed for %s (matrix products only, 2*m*n*k each):\n", title);
  for (const auto& item : items) {
    std::printf("  %-62s %8.1f MFLOP\n", item.what.c_str(), item.flops * 1e-6);
    total += item.flops;
  }
  std::printf("  %-62s %8.1f MFLOP\n", "total", total * 1e-6);
  return total;
}

Widths withHidden(long in, const std::vector<long>& hidden, long out) {
  Widths w = {in};
  w.insert(w.end(), hidden.begin(), hidden.end());
  w.push_back(out);
  return w;
}

double sacFlops(long batch) {
  const Widths pol = withHidden(kObs + kLatent, {300, 300, 300}, 2 * kAction);
  const Widths q = withHidden(kObs + kLatent + kAction, {300, 300, 300}, 1);
  return printFlops(
      "the SAC update (batch 256, 3x300)",
      {{"policy forward on [s, z]", forwardFlops(pol, batch)},
       {"2 critics forward on [s, z, a~pi] (actor loss)", 2 * forwardFlops(q, batch)},
       {"2 critics backward incl. input grads (to a~pi)", 2 * backwardFlops(q, batch, true)},
       {"policy backward (no input grad at its first layer)", backwardFlops(pol, batch, false)},
       {"policy forward on [s', z'] (target)", forwardFlops(pol, batch)},
       {"2 target critics forward", 2 * forwardFlops(q, batch)},
       {"2 critics forward on [s, z, a_batch]", 2 * forwardFlops(q, batch)},
       {"2 critics backward (no input grad)", 2 * backwardFlops(q, batch, false)}});
}

double elboFlops(const char* title, long enc_width, long dec_width, long batch, int t, int k,
                 int d) {
  const long columns = static_cast<long>(t) * batch;
  const long decoded = static_cast<long>(k) * batch;
  const Widths enc = withHidden(kFeature, {enc_width, enc_width, enc_width}, k + 2 * k * d);
  const Widths dec_s = withHidden(kObs + kAction + d, {dec_width, dec_width}, kObs);
  const Widths dec_r = withHidden(kObs + kAction + d, {dec_width, dec_width}, 1);
  return printFlops(
      title,
      {{"encoder forward on T*B = " + std::to_string(columns) + " transitions",
        forwardFlops(enc, columns)},
       {"encoder backward (no input grad)", backwardFlops(enc, columns, false)},
       {"state decoder forward on K*B = " + std::to_string(decoded), forwardFlops(dec_s, decoded)},
       {"state decoder backward incl. input grad (to z)", backwardFlops(dec_s, decoded, true)},
       {"reward decoder forward", forwardFlops(dec_r, decoded)},
       {"reward decoder backward incl. input grad (to z)", backwardFlops(dec_r, decoded, true)}});
}

// ------------------------------------------------------------------ timing helpers
template <typename Step>
void timeStep(const char* base_key, const Options& opt, int steps_per_round, double flops,
              Step step) {
  // The whole step, warm-up included, at the asked precision (TaskPair's worker follows).
  cemrl::nn::ScopedGemmPrecision precision(opt.precision);
  const std::string key_text =
      std::string(base_key) + (opt.precision == cemrl::nn::Precision::Bf16 ? "_bf16" : "");
  const char* key = key_text.c_str();
  steps_per_round = std::max(1, static_cast<int>(steps_per_round * opt.step_scale));
  for (int i = 0; i < std::max(3, steps_per_round / 2); ++i) step();  // warm-up
  std::vector<double> per_step, cpu_per_step;
  for (int r = 0; r < opt.rounds; ++r) {
    const double cpu_start = cpuMs();
    const auto start = Clock::now();
    for (int i = 0; i < steps_per_round; ++i) step();
    per_step.push_back(msSince(start) / steps_per_round);
    cpu_per_step.push_back((cpuMs() - cpu_start) / steps_per_round);
  }
  const double med = median(per_step);
  const double best = *std::min_element(per_step.begin(), per_step.end());
  const double cpu = median(cpu_per_step);
  std::printf(
      "%-14s median %.3f ms, min %.3f ms, cpu %.3f ms (%d rounds x %d steps), %.1f GFLOP/s\n", key,
      med, best, cpu, opt.rounds, steps_per_round, flops / (med * 1e6));
  std::printf("RESULT %s step %.6f %.6f %.6f %.0f\n", key, med, best, cpu, flops);
  std::fflush(stdout);
}

volatile float g_sink = 0.0f;  // keeps the timed calls from being optimised away

template <typename Call>
void timeLatency(const char* key, const Options& opt, Call call) {
  for (int i = 0; i < std::max(200, opt.calls / 10); ++i) g_sink = g_sink + call();  // warm-up
  std::vector<double> us(static_cast<std::size_t>(opt.calls));
  for (int i = 0; i < opt.calls; ++i) {
    const auto start = Clock::now();
    const float v = call();
    us[static_cast<std::size_t>(i)] =
        std::chrono::duration<double, std::micro>(Clock::now() - start).count();
    g_sink = g_sink + v;
  }
  std::sort(us.begin(), us.end());
  const double p50 = percentile(us, 0.50), p99 = percentile(us, 0.99);
  std::printf("%-14s p50 %.1f us, p99 %.1f us, max %.1f us (%d calls)\n", key, p50, p99, us.back(),
              opt.calls);
  std::printf("RESULT %s latency %.3f %.3f 0 0\n", key, p50, p99);
  std::fflush(stdout);
}

// ------------------------------------------------------------------ benchmarks
void benchSac(const Options& opt, const char* key, int threads) {
  cemrl::SacConfig config;
  config.threads = threads;
  config.obs_dim = kObs;
  config.latent_dim = kLatent;
  config.action_dim = kAction;
  config.hidden_sizes = {300, 300, 300};
  config.seed = 1;
  cemrl::Sac<float> sac(config);
  std::mt19937_64 rng(2);
  cemrl::SacBatch<float> batch;
  batch.resize(config, kBatch);
  cemrl::nn::fillNormal(batch.obs, rng);
  cemrl::nn::fillUniform(batch.z, rng, 0.0, 3.0);
  cemrl::nn::fillUniform(batch.action, rng, -1.0, 1.0);
  cemrl::nn::fillNormal(batch.reward, rng);
  cemrl::nn::fillNormal(batch.next_obs, rng);
  batch.next_z = batch.z;
  batch.not_done.setOnes();
  const double flops = sacFlops(kBatch);
  timeStep(key, opt, 20, flops, [&] { sac.update(batch, rng); });
}

// Windows of the ELBO batch: most full, every 8th one shorter (episode starts), none empty.
// Shared with pytorch_baseline.py, which builds the same mask.
Eigen::MatrixXf benchMask(int t, int batch) {
  Eigen::MatrixXf mask = Eigen::MatrixXf::Ones(t, batch);
  for (int b = 0; b < batch; b += 8) {
    const int length = 1 + (b / 8) % t;
    for (int n = 0; n < t - length; ++n) mask(n, b) = 0.0f;  // padding at the front
  }
  return mask;
}

void benchElbo(const Options& opt, const char* key, int enc_width, int dec_width,
               int steps_per_round, int threads) {
  constexpr int T = 10, K = 2, D = 1;
  std::mt19937_64 rng(3);
  cemrl::EncoderConfig ec;
  ec.input_dim = kFeature;
  ec.hidden = {enc_width, enc_width, enc_width};
  ec.num_classes = K;
  ec.latent_dim = D;
  ec.context_length = T;
  ec.threads = threads;
  cemrl::DecoderConfig dc;
  dc.obs_dim = kObs;
  dc.action_dim = kAction;
  dc.latent_dim = D;
  dc.state_dims = kObs;
  dc.hidden = {dec_width, dec_width};
  dc.threads = threads;
  cemrl::GmmEncoder<float> encoder(ec, rng);
  cemrl::Decoder<float> decoder(dc, rng);
  cemrl::Elbo<float> elbo(1e-2, 1e-2);  // alpha_KL = beta_KL = 1e-2 (direction tasks)
  cemrl::nn::ParamList<float> params = encoder.params();
  cemrl::nn::appendParams(params, decoder.params());
  cemrl::nn::Adam<float> adam(params, 3e-4);

  Eigen::MatrixXf contexts(kFeature, T * kBatch), mask, targets(kFeature, kBatch),
      eps(K * D, kBatch);
  cemrl::nn::fillNormal(contexts, rng);
  cemrl::nn::fillNormal(targets, rng);
  mask = benchMask(T, kBatch);
  for (int b = 0; b < kBatch; ++b)
    for (int n = 0; n < T; ++n)
      if (mask(n, b) == 0.0f) contexts.col(b * T + n).setZero();

  char title[96];
  std::snprintf(title, sizeof(title),
                "the ELBO step (B 256, T 10, K 2, encoder 3x%d, decoder 2x%d)", enc_width,
                dec_width);
  const double flops = elboFlops(title, enc_width, dec_width, kBatch, T, K, D);
  timeStep(key, opt, steps_per_round, flops, [&] {
    adam.zeroGrad();
    cemrl::nn::fillNormal(eps, rng);
    elbo.compute(encoder, decoder, contexts, mask, targets, eps, 1.0, 1.0, true);
    adam.step();
  });
}

// One tick of the inference node: a new transition into the window, then the belief.
// whole_window: the tick as it was before TaskInference kept its transitions' hidden
// features, every transition of the window encoded anew (the same belief, bit for bit).
void benchBelief(const Options& opt, const char* key, int t, bool whole_window) {
  std::mt19937_64 rng(4);
  cemrl::EncoderConfig ec;
  ec.input_dim = kFeature;
  ec.hidden = {200, 200, 200};
  ec.num_classes = 1;
  ec.latent_dim = 1;
  ec.context_length = t;
  cemrl::GmmEncoder<float> encoder(ec, rng);
  cemrl::Normalizer normalizer(kFeature);
  Eigen::VectorXf mean(kFeature), stddev(kFeature);
  cemrl::nn::fillNormal(mean, rng);
  cemrl::nn::fillUniform(stddev, rng, 0.5, 2.0);
  normalizer.set(mean, stddev);
  // A pool of transitions to cycle through: a new one every tick.
  constexpr int kPool = 64;
  Eigen::MatrixXf states(kObs, kPool), actions(kAction, kPool), next_states(kObs, kPool);
  Eigen::VectorXf rewards(kPool);
  cemrl::nn::fillNormal(states, rng);
  cemrl::nn::fillUniform(actions, rng, -1.0, 1.0);
  cemrl::nn::fillNormal(next_states, rng);
  cemrl::nn::fillNormal(rewards, rng);
  cemrl::TaskInference inference(encoder, normalizer, kObs, kAction);
  Eigen::MatrixXf normalised;
  cemrl::Belief belief;
  int i = 0;
  timeLatency(key, opt, [&] {
    const int j = i++ % kPool;
    inference.observe(states.col(j), actions.col(j), rewards[j], next_states.col(j));
    if (!whole_window) return inference.infer().z[0];
    const cemrl::ContextWindow& w = inference.window();
    normalised = w.features();
    normalizer.applyMasked(normalised, w.mask());
    encoder.forward(normalised, w.mask());
    cemrl::readBelief(encoder, 0, w.length(), belief);
    return belief.z[0];
  });
}

void benchPolicy(const Options& opt) {
  cemrl::SacConfig config;
  config.obs_dim = kObs;
  config.latent_dim = kLatent;
  config.action_dim = kAction;
  config.hidden_sizes = {300, 300, 300};
  config.seed = 5;
  cemrl::Sac<float> sac(config);
  std::mt19937_64 rng(6);
  Eigen::MatrixXf obs_z(kObs + kLatent, 1);
  cemrl::nn::fillNormal(obs_z, rng);
  timeLatency("policy_act", opt, [&] { return sac.act(obs_z, true, rng)(0, 0); });
}

// A whole number for a flag, or exit naming it (atoi would read "2k" as 2 and "x" as 0).
int intArgument(const char* flag, const char* text) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 0 || v > 1000000000L) {
    std::fprintf(stderr, "learning_bench: %s needs a whole number, got '%s'\n", flag, text);
    std::exit(2);
  }
  return static_cast<int>(v);
}
}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--rounds" && i + 1 < argc) {
      opt.rounds = std::max(1, intArgument("--rounds", argv[++i]));
    } else if (arg == "--calls" && i + 1 < argc) {
      opt.calls = std::max(100, intArgument("--calls", argv[++i]));
    } else if (arg == "--only" && i + 1 < argc) {
      opt.only = argv[++i];
    } else if (arg == "--precision" && i + 1 < argc) {
      const auto precision = cemrl::nn::precisionFromName(argv[++i]);
      if (!precision) {
        std::fprintf(stderr, "learning_bench: --precision must be fp32 or bf16, got '%s'\n",
                     argv[i]);
        return 2;
      }
      opt.precision = *precision;
    } else if (arg == "--quick") {
      opt.rounds = 3;
      opt.calls = 2000;
      opt.step_scale = 0.25;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--rounds N] [--calls N] [--quick] [--only key,...] "
                   "[--precision fp32|bf16]\n",
                   argv[0]);
      return 2;
    }
  }
  Eigen::setNbThreads(1);
#if defined(EIGEN_VECTORIZE_AVX512)
  const char* simd = "AVX-512";
#elif defined(EIGEN_VECTORIZE_AVX2)
  const char* simd = "AVX2";
#else
  const char* simd = "SSE or none";
#endif
#if defined(_OPENMP)
  const char* openmp = "compiled with OpenMP";
#else
  const char* openmp = "no OpenMP";
#endif
  const bool bf16 = opt.precision == cemrl::nn::Precision::Bf16;
  std::printf("ours: training steps' products %s\n",
              bf16 ? "with bf16 operands, fp32 accumulation (keys *_bf16)" : "in fp32");
  std::printf("SETTING precision %s\n", cemrl::nn::precisionName(opt.precision));
  std::printf("SETTING bf16_kernel %s\n", cemrl::nn::bf16KernelName());
  std::printf(
      "ours: float32, 1 thread (nn::gemm is single-threaded; Eigen::nbThreads() = %d, %s), "
      "Eigen SIMD %s\n",
      Eigen::nbThreads(), openmp, simd);
  std::printf("SETTING ours_simd %s\n", simd);
  const char* kernel = cemrl::nn::sgemmKernelName();
  std::printf("ours: float products on %s\n",
              kernel ? (std::string("our ") + kernel + " kernel").c_str() : "Eigen's kernel");
  std::printf("SETTING ours_kernel %s\n", kernel ? kernel : "eigen");
  const double peak = measuredPeakGflops();
  std::printf("measured FMA peak of one core (float, %s): %.1f GFLOP/s\n", simd, peak);
  std::printf("SETTING peak_gflops_per_core %.1f\n", peak);
#if defined(CEMRL_HAVE_BF16_PEAK)
  if (bf16 && cemrl::nn::haveBf16Hardware()) {
    const double bf16_peak = cemrl_bench::bf16PeakGflops();
    std::printf("measured vdpbf16ps peak of one core (best of 300 short register loops, "
                "gemm_bf16_bench's method): %.1f GFLOP/s\n",
                bf16_peak);
    std::printf("SETTING bf16_peak_gflops_per_core %.1f\n", bf16_peak);
  }
#endif
  std::fflush(stdout);

  if (opt.wanted("sac_update")) benchSac(opt, "sac_update", 1);
  // SacConfig::threads = 2: the critics side by side (the same result as 1 thread).
  if (opt.wanted("sac_update_2t")) benchSac(opt, "sac_update_2t", 2);
  if (opt.wanted("elbo_200")) benchElbo(opt, "elbo_200", 200, 200, 20, 1);
  if (opt.wanted("elbo_470")) benchElbo(opt, "elbo_470", 470, 270, 8, 1);
  // Encoder and decoder threads = 2: the encoder's two column halves and the decoder's
  // two MLPs side by side.
  if (opt.wanted("elbo_200_2t")) benchElbo(opt, "elbo_200_2t", 200, 200, 20, 2);
  if (opt.wanted("elbo_470_2t")) benchElbo(opt, "elbo_470_2t", 470, 270, 8, 2);
  // Inference stays fp32 (nodes, collection, evaluation): no bf16 latencies to measure.
  if (bf16) return 0;
  if (opt.wanted("belief_t10")) benchBelief(opt, "belief_t10", 10, false);
  if (opt.wanted("belief_t32")) benchBelief(opt, "belief_t32", 32, false);
  if (opt.wanted("belief_t32_whole")) benchBelief(opt, "belief_t32_whole", 32, true);
  if (opt.wanted("policy_act")) benchPolicy(opt);
  return 0;
}
