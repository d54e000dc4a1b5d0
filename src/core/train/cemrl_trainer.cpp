#include "cemrl/train/cemrl_trainer.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cemrl/io/checkpoint.h"
#include "cemrl/model/task_inference.h"

namespace cemrl {

namespace fs = std::filesystem;

namespace {
constexpr const char* kCheckpoint = "checkpoint.ckpt";
constexpr const char* kModel = "model.ckpt";
constexpr const char* kBufferSection = "trainer.buffer";  // inside checkpoint.ckpt
// Where runs before the buffer moved into checkpoint.ckpt kept it; still read on resume.
constexpr const char* kLegacyBuffer = "buffer.snapshot";
constexpr const char* kCsv = "progress.csv";
constexpr const char* kEpisodeTasks = "trainer.episode_tasks";

// Whether the header line of the CSV at `path` names `column`.
bool csvHeaderHas(const std::string& path, const std::string& column) {
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  return ("," + header + ",").find("," + column + ",") != std::string::npos;
}

std::string rngState(const std::mt19937_64& rng) {
  std::ostringstream out;
  out << rng;
  return out.str();
}

// The ablation noise of a run: a function of the run seed and the ablation's own seed.
LatentAblationConfig runAblation(const CemrlConfig& config) {
  LatentAblationConfig c = config.ablation;
  std::seed_seq seq{config.train.seed, config.ablation.seed, uint64_t{0xab1a710}};
  std::mt19937_64 mixer(seq);
  c.seed = mixer();
  return c;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

CemrlTrainer::CemrlTrainer(const CemrlConfig& config, std::string out_dir)
    : config_(config),
      out_dir_(std::move(out_dir)),
      model_(std::make_unique<CemrlModel>(config)),
      rng_(config.train.seed),
      ablation_(runAblation(config)),
      batch_builder_({config.train.same_next_z}) {
  env_ = std::make_unique<Environment>(config.env);
  buffer_ = std::make_unique<ReplayBuffer>(config.train.buffer_capacity, env_->observationDim(),
                                           env_->actionDim(), config.encoder.latent_dim);
  reconstruction_ = std::make_unique<ReconstructionTrainer>(
      config.reconstruction, model_->encoder(), model_->decoder());
  if (pearl()) reconstruction_->setPearlContext(&pearl_context_);
  batch_.resize(config.sac, config.train.sac_batch_size);
  fs::create_directories(out_dir_);
  // A run killed while saving leaves "<file>.tmp.<pid>" behind: clear those of dead
  // writers before this run writes (a live writer's are kept).
  for (const char* f : {kCheckpoint, kModel, kLegacyBuffer}) {
    Checkpoint::removeStaleTemporaries(out_dir_ + "/" + f);
  }
  std::ofstream(out_dir_ + "/config.yaml") << config.yaml << "\n";
}

double CemrlTrainer::collectPearl(int episodes, int steps) {
  env_->setTaskSplit(TaskSplit::Train);
  const int O = env_->observationDim(), D = config_.encoder.latent_dim;
  const int T = config_.encoder.context_length;
  Eigen::MatrixXf obs_z(O + D, 1), features(buffer_->featureDim(), T), mask(T, 1);
  Eigen::VectorXf z(D);
  Eigen::VectorXd action(env_->actionDim());
  std::normal_distribution<float> normal(0.0f, 1.0f);
  double total = 0;
  for (int e = 0; e < episodes;) {
    const Task task = env_->taskSet().draw(TaskSplit::Train, rng_);
    if (task.index < 0) throw std::logic_error("pearl collection: a task without an index");
    for (int r = 0; r < config_.train.pearl_episodes_per_task && e < episodes; ++r, ++e) {
      const uint64_t episode = ++episodes_collected_;
      const Transition* t = &env_->reset(config_.train.seed * 1000003ULL + episode, task);
      episode_task_[episode] = task.index;
      // One posterior per episode from the task's earlier episodes (this group's too).
      pearl_context_.index(*buffer_, episode_task_);
      pearl_context_.drawInto(*buffer_, task.index, episode, T, rng_, features, mask);
      model_->normalizer().applyMasked(features, mask);
      model_->encoder().forward(features, mask);
      for (int d = 0; d < D; ++d) {
        z[d] = model_->encoder().means()(d, 0) +
               std::sqrt(model_->encoder().variances()(d, 0)) * normal(rng_);
      }
      double episode_return = 0;
      for (int k = 0; k < steps && !env_->episodeOver(); ++k) {
        obs_z.topRows(O) = t->next_state.cast<float>();
        obs_z.bottomRows(D) = z;
        action = model_->sac().act(obs_z, false, rng_).cast<double>();
        t = &env_->step(action);
        episode_return += t->reward;
        if (t->diverged) break;  // its next_state is not a real successor: drop it
        buffer_->add(episode, t->step, t->state.cast<float>(), t->action.cast<float>(),
                     static_cast<float>(t->reward), t->next_state.cast<float>(), t->done,
                     static_cast<float>(t->task.params[0]),
                     config_.env.tasks.baseTaskIndex(t->task.family));
        ++model_->env_steps;
      }
      total += episode_return;
    }
  }
  return episodes ? total / episodes : 0.0;
}

double CemrlTrainer::collect(int episodes, int steps) {
  if (pearl()) return collectPearl(episodes, steps);
  env_->setTaskSplit(TaskSplit::Train);
  TaskInference inference(model_->encoder(), model_->normalizer(), env_->observationDim(),
                          env_->actionDim());
  const int O = env_->observationDim(), D = config_.encoder.latent_dim;
  Eigen::MatrixXf obs_z(O + D, 1);
  Eigen::RowVectorXf task(1);
  Eigen::VectorXd action(env_->actionDim());
  double total = 0;
  for (int e = 0; e < episodes; ++e) {
    const uint64_t episode = ++episodes_collected_;
    // Episode seeds are a function of the run seed and the episode number.
    const Transition* t = &env_->reset(config_.train.seed * 1000003ULL + episode);
    inference.reset();
    double episode_return = 0;
    for (int k = 0; k < steps && !env_->episodeOver(); ++k) {
      obs_z.topRows(O) = t->next_state.cast<float>();
      obs_z.bottomRows(D) = inference.infer().z;
      task[0] = static_cast<float>(env_->currentTask().params[0]);
      ablation_.apply(obs_z.bottomRows(D), task);
      action = model_->sac().act(obs_z, false, rng_).cast<double>();
      t = &env_->step(action);
      episode_return += t->reward;
      if (t->diverged) break;  // its next_state is not a real successor: drop it
      buffer_->add(episode, t->step, t->state.cast<float>(), t->action.cast<float>(),
                   static_cast<float>(t->reward), t->next_state.cast<float>(), t->done,
                   static_cast<float>(t->task.params[0]),
                   config_.env.tasks.baseTaskIndex(t->task.family));
      inference.observe(t->state.cast<float>(), t->action.cast<float>(),
                        static_cast<float>(t->reward), t->next_state.cast<float>());
      ++model_->env_steps;
    }
    total += episode_return;
  }
  return episodes ? total / episodes : 0.0;
}

SacLosses CemrlTrainer::trainSac(int steps) {
  SacLosses last;
  const int B = config_.train.sac_batch_size;
  if (config_.entropy_schedule.active()) {
    // From the steps collected, which the checkpoint keeps: a resumed run repeats it.
    model_->sac().setTargetEntropy(static_cast<float>(
        config_.entropy_schedule.at(config_.sac.initialTargetEntropy(), model_->env_steps)));
  }
  if (config_.q_lr_schedule.active()) {
    // Adam keeps no rate in the checkpoint: set from the steps, a resumed run repeats it.
    const double q_lr = config_.q_lr_schedule.at(config_.sac.q_lr, model_->env_steps);
    model_->sac().q1Optimizer().setLearningRate(q_lr);
    model_->sac().q2Optimizer().setLearningRate(q_lr);
  }
  for (int i = 0; i < steps; ++i) {
    buffer_->sample(B, rng_, slots_);
    batch_builder_.fill(*buffer_, slots_, batch_);
    // The policy and critics learn on the z they will act on.
    ablation_.apply(batch_.z, batch_builder_.task());
    ablation_.apply(batch_.next_z, batch_builder_.nextTask());
    last = model_->sac().update(batch_, rng_);
  }
  return last;
}

EpochLog CemrlTrainer::runEpoch() {
  const double start = now();
  const int steps = config_.train.collect_steps > 0 ? config_.train.collect_steps
                                                     : config_.env.episode_length;
  const double collect_return = collect(config_.train.collect_episodes, steps);
  return update(collect_return, now() - start);
}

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

std::string CemrlTrainer::modelPath() const { return out_dir_ + "/" + kModel; }

EpochLog CemrlTrainer::update(double collect_return, double collect_seconds) {
  const double start = now();
  EpochLog log;
  log.epoch = ++model_->epoch;
  log.collect_return = collect_return;
  if (buffer_->size() > 0) {
    model_->normalizer().fit(*buffer_);
    if (pearl()) {
      // Index before the reconstruction: it draws its contexts from the index.
      pearl_context_.index(*buffer_, episode_task_);
      if (config_.reconstruction.max_steps > 0) {
        log.reconstruction = reconstruction_->train(*buffer_, model_->normalizer(), rng_);
      }
      relabeler_.relabelByEpisode(*buffer_, model_->encoder(), model_->normalizer(), pearl_context_,
                                  rng_);
    } else {
      if (config_.reconstruction.max_steps > 0) {
        log.reconstruction = reconstruction_->train(*buffer_, model_->normalizer(), rng_);
      }
      relabeler_.relabel(*buffer_, model_->encoder(), model_->normalizer());
    }
    log.sac = trainSac(config_.train.sac_steps);
  }
  if (config_.eval.episodes > 0 && log.epoch % config_.eval.every == 0) {
    Evaluator evaluator(config_, *model_);
    // Evaluation seeds are fixed across epochs: learning curves compare like with like.
    log.eval_switch = evaluator.run(config_.eval.episodes, true, kDefaultEvalSeed);
    log.eval_fixed = evaluator.run(config_.eval.episodes, false, 2000000);
    if (pearl()) {
      FewShotEvaluator few_shot(config_, *model_);
      log.eval_few_shot =
          few_shot.run(config_.eval.episodes, config_.eval.few_shot_episodes, 3000000);
    }
    log.evaluated = true;
  }
  log.epoch_seconds = collect_seconds + (now() - start);
  model_->train_time += log.epoch_seconds;
  log.wall_time = model_->train_time;
  log.env_steps = model_->env_steps;
  appendCsv(log);
  if (log.epoch % config_.train.checkpoint_every == 0) saveCheckpoint();
  if (keep_models_from_ > 0 && log.epoch >= keep_models_from_) {
    fs::create_directories(out_dir_ + "/models");
    saveModel(out_dir_ + "/models/model_" + std::to_string(log.epoch) + ".ckpt");
  }
  return log;
}

void CemrlTrainer::run(const std::function<void(const EpochLog&)>& on_epoch) {
  while (model_->epoch < config_.train.epochs) {
    const EpochLog log = runEpoch();
    if (on_epoch) on_epoch(log);
  }
  if (model_->epoch % config_.train.checkpoint_every != 0) saveCheckpoint();
}

void CemrlTrainer::appendCsv(const EpochLog& log) {
  const std::string path = out_dir_ + "/" + kCsv;
  const bool fresh = !fs::exists(path);
  // A run resumed by a build that logs the class columns, started by one that did not,
  // keeps the header it has: every row as long as it.
  const bool class_columns =
      directionClasses() && (fresh || csvHeaderHas(path, "eval_class_accuracy_switch"));
  std::ofstream out(path, std::ios::app);
  if (fresh) {
    out << "epoch,env_steps,wall_time_s,collect_return,eval_return_switch,eval_return_fixed,"
           "eval_velocity_error_switch,eval_settle_ticks_switch,eval_settled_fraction_switch,"
           "eval_velocity_error_fixed,elbo_loss,elbo_validation,state_loss,reward_loss,kl_z,"
           "kl_y,recon_steps,q1_loss,q2_loss,policy_loss,alpha,log_pi";
    // Pearl and scheduled runs only: plain runs keep the columns they always had.
    if (pearl()) out << ",eval_return_few_shot";
    if (config_.entropy_schedule.active()) out << ",target_entropy";
    if (config_.q_lr_schedule.active()) out << ",q_lr";
    // Whether the directions keep classes of their own, per epoch: merged classes do not
    // show in the return (docs/results.md, cheetah-non-stationary-dir).
    if (class_columns) {
      out << ",eval_class_accuracy_switch,eval_classes_separated_switch,"
             "eval_class_accuracy_fixed,eval_classes_separated_fixed";
    }
    out << '\n';
  }
  const auto& r = log.reconstruction;
  const auto& s = log.sac;
  const double nan = std::nan("");
  auto ev = [&](double v) { return log.evaluated ? v : nan; };
  out << log.epoch << ',' << log.env_steps << ',' << log.wall_time << ',' << log.collect_return
      << ',' << ev(log.eval_switch.mean_return) << ',' << ev(log.eval_fixed.mean_return) << ','
      << ev(log.eval_switch.velocity_error) << ',' << ev(log.eval_switch.settle_ticks) << ','
      << ev(log.eval_switch.settled_fraction) << ',' << ev(log.eval_fixed.velocity_error) << ','
      << r.train_loss << ',' << r.validation_loss << ',' << r.state_loss << ',' << r.reward_loss
      << ',' << r.kl_z << ',' << r.kl_y << ',' << r.steps << ',' << s.q1_loss << ',' << s.q2_loss
      << ',' << s.policy_loss << ',' << s.alpha << ',' << s.log_pi_mean;
  if (pearl()) out << ',' << ev(log.eval_few_shot.final_return);
  if (config_.entropy_schedule.active()) out << ',' << model_->sac().targetEntropy();
  if (config_.q_lr_schedule.active()) out << ',' << model_->sac().q1Optimizer().learningRate();
  if (class_columns) {
    // Separated: 1 or 0, NaN when the episodes met one direction only.
    auto separated = [&](const EvalStats& e) {
      return e.directions.size() < 2 ? nan : double(e.classes_separated);
    };
    out << ',' << ev(log.eval_switch.class_accuracy) << ',' << ev(separated(log.eval_switch))
        << ',' << ev(log.eval_fixed.class_accuracy) << ',' << ev(separated(log.eval_fixed));
  }
  out << '\n';
}

void CemrlTrainer::saveModel(const std::string& path) const {
  Checkpoint weights;
  model_->write(weights, false);
  weights.save(path);
}

void CemrlTrainer::saveCheckpoint() {
  ++model_->version;
  saveModel(out_dir_ + "/" + kModel);

  Checkpoint full;
  model_->write(full, true);
  writeAdam(full, "adam.reconstruction", reconstruction_->optimizer());
  full.putDouble("trainer.state_weight", reconstruction_->stateWeight());
  full.putDouble("trainer.reward_weight", reconstruction_->rewardWeight());
  full.putText("trainer.rng", rngState(rng_));
  // Only with an ablation: checkpoints of plain runs stay as they were.
  if (ablation_.active()) full.putText("trainer.ablation_rng", ablation_.rngState());
  full.putInt("trainer.episodes_collected", static_cast<int64_t>(episodes_collected_));
  full.putInt("trainer.buffer_total", static_cast<int64_t>(buffer_->totalAdded()));
  // The replay buffer goes into the same file: one rename commits everything resume
  // needs, so a kill at any moment leaves the previous state or the new one, never a
  // checkpoint and a buffer of different epochs.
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
  full.save(out_dir_ + "/" + kCheckpoint);
  // A separate buffer.snapshot (runs before the buffer moved into the checkpoint) is
  // stale now; resume ignores it beside a checkpoint that holds the buffer.
  std::error_code ignored;
  fs::remove(out_dir_ + "/" + kLegacyBuffer, ignored);
}

void CemrlTrainer::resume() {
  const std::string path = out_dir_ + "/" + kCheckpoint;
  const Checkpoint full = Checkpoint::load(path);
  if (full.text("config") != config_.yaml) {
    throw std::runtime_error("cannot resume from '" + path +
                             "': it was written with another config (see " + out_dir_ +
                             "/config.yaml of that run)");
  }
  auto model = CemrlModel::read(full, true);
  const auto buffer_total = static_cast<uint64_t>(full.integer("trainer.buffer_total"));
  auto buffer = std::make_unique<ReplayBuffer>(config_.train.buffer_capacity,
                                               env_->observationDim(), env_->actionDim(),
                                               config_.encoder.latent_dim);
  if (config_.train.snapshot_buffer) {
    if (full.has(kBufferSection)) {
      try {
        buffer->deserialize(full.bytes(kBufferSection));
      } catch (const std::runtime_error& e) {
        throw std::runtime_error("cannot resume from '" + path + "': " + kBufferSection + ": " +
                                 e.what());
      }
    } else {
      // A checkpoint of a run from before the buffer moved inside: its buffer is the
      // separate buffer.snapshot, written just before the checkpoint.
      const std::string legacy = out_dir_ + "/" + kLegacyBuffer;
      if (!fs::exists(legacy)) {
        throw std::runtime_error("cannot resume from '" + path + "': it holds no replay buffer (" +
                                 kBufferSection + ") and there is no " + legacy +
                                 " of an older run either");
      }
      try {
        buffer->deserialize(Checkpoint::load(legacy).bytes("buffer"));
      } catch (const std::runtime_error& e) {
        throw std::runtime_error("cannot resume: buffer snapshot: " + std::string(e.what()));
      }
    }
    // Also catches an old-style run killed between its two writes.
    if (buffer->totalAdded() != buffer_total) {
      throw std::runtime_error("cannot resume: the buffer snapshot holds " +
                               std::to_string(buffer->totalAdded()) +
                               " transitions, the checkpoint expects " +
                               std::to_string(buffer_total) + " (interrupted between writes)");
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

  // All read: commit. The threads are this run's choice (they change no result).
  model->sac().setThreads(config_.train.threads);
  model->encoder().setThreads(config_.train.threads);
  model->decoder().setThreads(config_.train.threads);
  model_ = std::move(model);
  buffer_ = std::move(buffer);
  reconstruction_ = std::move(reconstruction);
  rng_ = rng;
  ablation_ = ablation;
  episodes_collected_ = static_cast<uint64_t>(full.integer("trainer.episodes_collected"));
  episode_task_ = std::move(episode_task);
}

}  // namespace cemrl
