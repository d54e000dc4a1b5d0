#include "cemrl/train/cemrl_trainer.h"

#include <chrono>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cemrl/nn/gemm_bf16.h"
#include "cemrl/train/cemrl_collector.h"
#include "cemrl/train/evaluator.h"
#include "cemrl/train/few_shot_evaluator.h"
#include "cemrl/train/pearl_collector.h"
#include "cemrl/train/run_seeds.h"
#include "cemrl/train/sac_schedules.h"

namespace cemrl {

namespace {
constexpr const char* kBufferSection = "trainer.buffer";  // inside checkpoint.ckpt
constexpr const char* kEpisodeTasks = "trainer.episode_tasks";

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string rngState(const std::mt19937_64& rng) {
  std::ostringstream out;
  out << rng;
  return out.str();
}

LatentAblationConfig runAblation(const CemrlConfig& config) {
  LatentAblationConfig c = config.ablation;
  c.seed = seeds::ablation(config);
  return c;
}
}  // namespace

CemrlTrainer::CemrlTrainer(const CemrlConfig& config, std::string out_dir)
    : config_(config),
      dir_(std::move(out_dir)),
      model_(std::make_unique<CemrlModel>(config)),
      rng_(seeds::trainer(config)),
      ablation_(runAblation(config)),
      batch_builder_({config.train.same_next_z}) {
  columns_.few_shot = pearl();
  columns_.target_entropy = config.entropy_schedule.active();
  columns_.q_lr = config.q_lr_schedule.active();
  columns_.classes = !config.env.tasks.mixed() &&
                     config.env.tasks.family == TaskFamily::GoalDirection &&
                     config.encoder.num_classes > 1;
  env_ = std::make_unique<Environment>(config.env);
  buffer_ = std::make_unique<ReplayBuffer>(config.train.buffer_capacity, env_->observationDim(),
                                           env_->actionDim(), config.encoder.latent_dim);
  reconstruction_ = std::make_unique<ReconstructionTrainer>(
      config.reconstruction, model_->encoder(), model_->decoder());
  if (pearl()) {
    reconstruction_->setPearlContext(&pearl_context_);
    collector_ = std::make_unique<PearlCollector>(config_, *env_, rng_, episode_task_,
                                                  pearl_context_);
  } else {
    collector_ = std::make_unique<CemrlCollector>(config_, *env_, rng_, ablation_);
  }
  if (config.train.collect_beside_updates) beside_ = std::make_unique<BesideCollection>(config_);
  batch_.resize(config.sac, config.train.sac_batch_size);
  dir_.writeConfig(config.yaml);
}

// ---------------------------------------------------------------- the epoch loop

void CemrlTrainer::run(const std::function<void(const EpochLog&)>& on_epoch) {
  while (model_->epoch < config_.train.epochs) {
    const EpochLog log = runEpoch();
    if (on_epoch) on_epoch(log);
  }
  if (model_->epoch % config_.train.checkpoint_every != 0) saveCheckpoint();
}

int CemrlTrainer::collectSteps() const {
  return config_.train.collect_steps > 0 ? config_.train.collect_steps
                                         : config_.env.episode_length;
}

EpochLog CemrlTrainer::runEpoch() {
  const double start = now();
  if (!beside_) {
    const double collect_return =
        collector_->collect(config_.train.collect_episodes, collectSteps(), *model_, *buffer_);
    return update(collect_return, now() - start);
  }
  // Beside the updates: this epoch's batch was collected during the last epoch's updates
  // (staged, also across a resume); only the first epoch has none and collects it here,
  // with the initial weights.
  if (!beside_->staged()) {
    beside_->start(*model_, config_.train.collect_episodes, collectSteps(), model_->epoch);
    beside_->finish();
  }
  const double collect_return = beside_->stagedReturn();
  model_->env_steps += static_cast<uint64_t>(beside_->moveInto(*buffer_));
  return updateEpoch(collect_return, now() - start, true);
}

EpochLog CemrlTrainer::update(double collect_return, double collect_seconds) {
  return updateEpoch(collect_return, collect_seconds, false);
}

EpochLog CemrlTrainer::updateEpoch(double collect_return, double collect_seconds,
                                   bool collect_ahead) {
  const double start = now();
  EpochLog log;
  log.epoch = ++model_->epoch;
  log.collect_return = collect_return;
  log.seconds.collect = collect_seconds;
  // The next epoch's batch, with a copy of the weights before this epoch's updates (one
  // epoch of lag), also after the last epoch: a run resumed with more epochs then trains
  // on the batch a straight run would have (the checkpoint stages it).
  if (collect_ahead) {
    beside_->start(*model_, config_.train.collect_episodes, collectSteps(), log.epoch);
  }
  if (buffer_->size() > 0) learn(log);
  // The collection time the updates did not hide: the wait for its thread.
  if (collect_ahead) log.seconds.collect += beside_->finish();
  if (config_.eval.episodes > 0 && log.epoch % config_.eval.every == 0) evaluate(log);
  log.env_steps = model_->env_steps;
  log.target_entropy = model_->sac().targetEntropy();
  log.q_lr = model_->sac().q1Optimizer().learningRate();
  // The checkpoint stores the run's time up to here; its own writing counts from the
  // next epoch's row on (in memory at once).
  model_->train_time += collect_seconds + (now() - start);
  const double save_start = now();
  saveFiles(log.epoch);
  log.seconds.checkpoint = now() - save_start;
  model_->train_time += log.seconds.checkpoint;
  log.epoch_seconds = collect_seconds + (now() - start);
  log.wall_time = model_->train_time;
  // After the checkpoint: a row is written only for an epoch a resume will not repeat.
  dir_.appendProgress(columns_.header(), columns_.row(log));
  return log;
}

void CemrlTrainer::learn(EpochLog& log) {
  model_->normalizer().fit(*buffer_);
  // Pearl: index before the reconstruction, which draws its contexts from the index.
  if (pearl()) pearl_context_.index(*buffer_, episode_task_);
  double t = now();
  if (config_.reconstruction.max_steps > 0) {
    // train.precision covers the updates only (ELBO steps here, SAC below): the relabelling,
    // collection and evaluation that give the policy its z and its figures stay fp32.
    // TaskPair carries the flag to its worker.
    nn::ScopedGemmPrecision precision(config_.train.precision);
    log.reconstruction = reconstruction_->train(*buffer_, model_->normalizer(), rng_);
  }
  log.seconds.reconstruction = now() - t;
  t = now();
  if (pearl()) {
    relabeler_.relabelByEpisode(*buffer_, model_->encoder(), model_->normalizer(), pearl_context_,
                                rng_);
  } else {
    relabeler_.relabel(*buffer_, model_->encoder(), model_->normalizer());
  }
  log.seconds.relabel = now() - t;
  t = now();
  log.sac = trainSac(config_.train.sac_steps);
  log.seconds.sac = now() - t;
}

SacLosses CemrlTrainer::trainSac(int steps) {
  applySacSchedules(config_, model_->env_steps, model_->sac());
  nn::ScopedGemmPrecision precision(config_.train.precision);  // see learn()
  SacLosses last;
  for (int i = 0; i < steps; ++i) {
    buffer_->sample(config_.train.sac_batch_size, rng_, slots_);
    batch_builder_.fill(*buffer_, slots_, batch_);
    // The policy and critics learn on the z they will act on.
    ablation_.apply(batch_.z, batch_builder_.task());
    ablation_.apply(batch_.next_z, batch_builder_.nextTask());
    last = model_->sac().update(batch_, rng_);
  }
  return last;
}

void CemrlTrainer::evaluate(EpochLog& log) {
  const double t = now();
  Evaluator evaluator(config_, *model_);
  log.eval_switch = evaluator.run(config_.eval.episodes, true, seeds::kEvalWithSwitches);
  log.eval_fixed = evaluator.run(config_.eval.episodes, false, seeds::kEvalFixedTask);
  if (pearl()) {
    FewShotEvaluator few_shot(config_, *model_);
    log.eval_few_shot =
        few_shot.run(config_.eval.episodes, config_.eval.few_shot_episodes, seeds::kEvalFewShot);
  }
  log.evaluated = true;
  log.seconds.eval = now() - t;
}

void CemrlTrainer::saveFiles(int epoch) {
  if (epoch % config_.train.checkpoint_every == 0) saveCheckpoint();
  if (keep_models_from_ > 0 && epoch >= keep_models_from_) dir_.keepModel(*model_, epoch);
}

// ---------------------------------------------------------------- transitions from outside

void CemrlTrainer::addTransition(uint64_t episode, int step, const Eigen::VectorXf& state,
                                 const Eigen::VectorXf& action, float reward,
                                 const Eigen::VectorXf& next_state, bool done, float task_param,
                                 const std::string& task_name) {
  if (pearl()) {
    throw std::logic_error(
        "train.context_mode pearl: transitions from outside carry no task "
        "the trainer chose; pearl mode trains from its own collection only");
  }
  // The base task from the task's name (ground truth the sim publishes), for class
  // supervision; an unknown or missing name leaves the transition unlabelled.
  int base_task = -1;
  try {
    if (!task_name.empty()) base_task = config_.env.tasks.baseTaskIndex(taskFamilyFromString(task_name));
  } catch (const std::invalid_argument&) {
  }
  buffer_->add(episode, step, state, action, reward, next_state, done, task_param, base_task);
  ++model_->env_steps;
}

// ---------------------------------------------------------------- checkpoint and resume

void CemrlTrainer::saveCheckpoint() {
  ++model_->version;
  Checkpoint full;
  model_->write(full, true);
  writeState(full);
  dir_.saveCheckpoint(*model_, full);
}

void CemrlTrainer::writeState(Checkpoint& full) const {
  writeAdam(full, "adam.reconstruction", reconstruction_->optimizer());
  full.putDouble("trainer.state_weight", reconstruction_->stateWeight());
  full.putDouble("trainer.reward_weight", reconstruction_->rewardWeight());
  full.putText("trainer.rng", rngState(rng_));
  // Only with an ablation: checkpoints of plain runs stay as they were.
  if (ablation_.active()) full.putText("trainer.ablation_rng", ablation_.rngState());
  full.putInt("trainer.episodes_collected",
              static_cast<int64_t>(beside_ ? beside_->episodesCollected()
                                           : collector_->episodesCollected()));
  if (beside_ && config_.train.snapshot_buffer) beside_->write(full);
  full.putInt("trainer.buffer_total", static_cast<int64_t>(buffer_->totalAdded()));
  // The replay buffer in the same file: one rename commits everything resume needs, so
  // a kill at any moment leaves the previous state or the new one.
  if (config_.train.snapshot_buffer) full.putBytes(kBufferSection, buffer_->serialize());
  if (pearl()) {
    // (episode id, task index) pairs: the task identity the pearl context is built on.
    // In episode order, so that the same run writes the same bytes.
    const std::map<uint64_t, int> ordered(episode_task_.begin(), episode_task_.end());
    std::vector<int64_t> pairs;
    for (const auto& [episode, task] : ordered) {
      pairs.push_back(static_cast<int64_t>(episode));
      pairs.push_back(task);
    }
    full.putBytes(kEpisodeTasks, pairs.data(), pairs.size() * sizeof(int64_t));
  }
}

void CemrlTrainer::resume() {
  const Checkpoint full = dir_.loadCheckpoint(config_.yaml);
  dir_.requireProgressHeader(columns_.header());
  readState(full);
}

void CemrlTrainer::readState(const Checkpoint& full) {
  const std::string path = dir_.checkpointPath();
  auto model = CemrlModel::read(full, true);
  auto buffer = std::make_unique<ReplayBuffer>(config_.train.buffer_capacity,
                                               env_->observationDim(), env_->actionDim(),
                                               config_.encoder.latent_dim);
  if (config_.train.snapshot_buffer) {
    if (!full.has(kBufferSection)) {
      throw std::runtime_error("cannot resume from '" + path + "': it holds no replay buffer (" +
                               kBufferSection + ")");
    }
    try {
      buffer->deserialize(full.bytes(kBufferSection));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("cannot resume from '" + path + "': " + kBufferSection + ": " +
                               e.what());
    }
    const auto expected = static_cast<uint64_t>(full.integer("trainer.buffer_total"));
    if (buffer->totalAdded() != expected) {
      throw std::runtime_error("cannot resume from '" + path + "': its buffer holds " +
                               std::to_string(buffer->totalAdded()) + " transitions, it expects " +
                               std::to_string(expected));
    }
  }
  auto reconstruction = std::make_unique<ReconstructionTrainer>(
      config_.reconstruction, model->encoder(), model->decoder());
  readAdam(full, "adam.reconstruction", reconstruction->optimizer());
  reconstruction->setWeights(full.real("trainer.state_weight"), full.real("trainer.reward_weight"));
  std::istringstream rng_text(full.text("trainer.rng"));
  std::mt19937_64 rng;
  rng_text >> rng;
  if (!rng_text) throw std::runtime_error("checkpoint '" + path + "': bad trainer.rng");
  LatentAblation ablation = ablation_;
  if (ablation.active()) {
    try {
      ablation.setRngState(full.text("trainer.ablation_rng"));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("checkpoint '" + path + "': trainer.ablation_rng: " + e.what());
    }
  }
  std::unordered_map<uint64_t, int> episode_task;
  if (pearl()) {
    const std::vector<uint8_t>& bytes = full.bytes(kEpisodeTasks);
    if (bytes.size() % (2 * sizeof(int64_t)) != 0) {
      throw std::runtime_error("checkpoint '" + path + "': " + kEpisodeTasks + " is truncated");
    }
    std::vector<int64_t> pairs(bytes.size() / sizeof(int64_t));
    if (!bytes.empty()) std::memcpy(pairs.data(), bytes.data(), bytes.size());
    for (size_t i = 0; i < pairs.size(); i += 2) {
      if (pairs[i] < 1 || pairs[i + 1] < 0) {
        throw std::runtime_error("checkpoint '" + path + "': " + kEpisodeTasks + " is corrupted");
      }
      episode_task[static_cast<uint64_t>(pairs[i])] = static_cast<int>(pairs[i + 1]);
    }
    reconstruction->setPearlContext(&pearl_context_);
  }
  const auto episodes = static_cast<uint64_t>(full.integer("trainer.episodes_collected"));
  if (beside_) beside_->read(full, path);  // before the commit below: it may throw

  // All read: commit. The threads are this run's choice (they change no result).
  model->sac().setThreads(config_.train.threads);
  model->encoder().setThreads(config_.train.threads);
  model->decoder().setThreads(config_.train.threads);
  model_ = std::move(model);
  buffer_ = std::move(buffer);
  reconstruction_ = std::move(reconstruction);
  rng_ = rng;
  ablation_ = ablation;
  episode_task_ = std::move(episode_task);
  collector_->setEpisodesCollected(episodes);
  if (beside_) beside_->setEpisodesCollected(episodes);
}

}  // namespace cemrl
