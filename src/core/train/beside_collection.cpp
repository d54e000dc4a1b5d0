#include "cemrl/train/beside_collection.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

namespace cemrl {

namespace {
constexpr const char* kStaged = "trainer.staged";  // inside checkpoint.ckpt
constexpr const char* kStagedReturn = "trainer.staged_return";

// The stream of the batch collected beside epoch `epoch`'s updates: a function of the
// run seed and the epoch alone, so that a resumed run draws what it would have drawn.
uint64_t batchSeed(const CemrlConfig& config, int epoch) {
  std::seed_seq seq{config.train.seed, static_cast<uint64_t>(epoch), uint64_t{0xbe51de}};
  std::mt19937_64 mixer(seq);
  return mixer();
}

std::unique_ptr<CemrlModel> copyOf(const CemrlModel& model) {
  // Through the checkpoint form: every tensor the collection reads (policy, encoder,
  // normaliser) is in it, and CemrlModel::read checks them against the config.
  Checkpoint ckpt;
  model.write(ckpt, false);
  auto copy = CemrlModel::read(ckpt, false);
  copy->env_steps = model.env_steps;
  return copy;
}
}  // namespace

BesideCollection::BesideCollection(const CemrlConfig& config)
    : config_(config),
      env_(config.env),
      ablation_(config.ablation),
      collector_(config_, env_, rng_, ablation_) {
  if (ablation_.active() || config.train.context_mode != ContextMode::Cemrl) {
    throw std::invalid_argument(
        "train.collect_beside_updates needs train.context_mode cemrl and no z ablation");
  }
}

int BesideCollection::capacity() const {
  const int steps =
      config_.train.collect_steps > 0 ? config_.train.collect_steps : config_.env.episode_length;
  return std::max(1, config_.train.collect_episodes * steps);
}

BesideCollection::~BesideCollection() {
  if (thread_.joinable()) thread_.join();
}

void BesideCollection::start(const CemrlModel& model, int episodes, int steps, int epoch) {
  if (thread_.joinable() || staged_) {
    throw std::logic_error("BesideCollection::start: a batch is still running or staged");
  }
  if (static_cast<long>(episodes) * steps > capacity()) {
    throw std::invalid_argument("BesideCollection::start: " + std::to_string(episodes) + " x " +
                                std::to_string(steps) + " steps exceed the stage's " +
                                std::to_string(capacity()));
  }
  snapshot_ = copyOf(model);
  staged_ = std::make_unique<ReplayBuffer>(capacity(), env_.observationDim(), env_.actionDim(),
                                           config_.encoder.latent_dim);
  rng_.seed(batchSeed(config_, epoch));
  error_ = nullptr;
  return_ = 0.0;
  // The thread starts at fp32 (gemm_bf16.h's per-thread default): collection acts as the
  // nodes do, whatever train.precision the updates use.
  thread_ = std::thread([this, episodes, steps] {
    try {
      return_ = collector_.collect(episodes, steps, *snapshot_, *staged_);
    } catch (...) {
      error_ = std::current_exception();
    }
  });
}

double BesideCollection::finish() {
  if (!thread_.joinable()) return 0.0;
  const auto start = std::chrono::steady_clock::now();
  thread_.join();
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  snapshot_.reset();
  if (error_) {
    staged_.reset();
    std::rethrow_exception(std::exchange(error_, nullptr));
  }
  return waited;
}

int BesideCollection::moveInto(ReplayBuffer& buffer) {
  if (!staged()) return 0;
  const ReplayBuffer& s = *staged_;
  for (int i = 0; i < s.size(); ++i) {
    const int slot = s.slot(i);
    buffer.add(s.episode(slot), s.step(slot), s.states().col(slot), s.actions().col(slot),
               s.rewards()[slot], s.nextStates().col(slot), s.done(slot), s.taskParam(slot),
               s.baseTask(slot));
  }
  const int moved = s.size();
  staged_.reset();
  return moved;
}

void BesideCollection::write(Checkpoint& ckpt) const {
  if (!staged()) return;
  ckpt.putBytes(kStaged, staged_->serialize());
  ckpt.putDouble(kStagedReturn, return_);
}

void BesideCollection::read(const Checkpoint& ckpt, const std::string& path) {
  if (thread_.joinable()) throw std::logic_error("BesideCollection::read while a batch runs");
  staged_.reset();
  return_ = 0.0;
  if (!ckpt.has(kStaged)) return;
  const std::vector<uint8_t>& bytes = ckpt.bytes(kStaged);
  auto staged = std::make_unique<ReplayBuffer>(capacity(), env_.observationDim(),
                                               env_.actionDim(), config_.encoder.latent_dim);
  try {
    staged->deserialize(bytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot resume from '" + path + "': " + kStaged + ": " + e.what());
  }
  staged_ = std::move(staged);
  return_ = ckpt.real(kStagedReturn);
}

}  // namespace cemrl
