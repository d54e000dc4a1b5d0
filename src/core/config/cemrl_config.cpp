#include "cemrl/config/cemrl_config.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cemrl/data/transition_features.h"
#include "cemrl/env/env_spec.h"
#include "cemrl/io/config_reader.h"

namespace cemrl {

namespace {

// Upper bounds on every size that allocates. CemrlModel::read builds the networks of the
// config stored in a checkpoint before it checks a single tensor, so without them a
// crafted or corrupted file could ask for any amount of memory, or overflow the int
// arithmetic of the layer sizes (num_classes * latent_dim). Far above any CEMRL setting.
constexpr int kMaxWidth = 1024;
constexpr int kMaxLayers = 8;
constexpr int kMaxClasses = 64;
constexpr int kMaxLatent = 64;
constexpr int kMaxContext = 1000;
constexpr int kMaxBatch = 65536;
constexpr int kMaxBufferCapacity = 100000000;

std::vector<int> widths(ConfigReader& r, const std::string& key, const std::vector<int>& fallback) {
  std::vector<int> w = r.get(key, fallback);
  if (w.size() > static_cast<size_t>(kMaxLayers)) {
    throw std::invalid_argument("config: " + key + " has more than " + std::to_string(kMaxLayers) +
                                " layers");
  }
  for (int v : w) {
    if (v < 1 || v > kMaxWidth) {
      throw std::invalid_argument("config: " + key + " widths must be in [1, " +
                                  std::to_string(kMaxWidth) + "]");
    }
  }
  return w;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("config: " + what);
}

// sac.<name>_final with sac.<name>_anneal_steps: [start, end] (env steps), both or neither.
StepSchedule readSchedule(ConfigReader& sac, const std::string& name, bool positive) {
  StepSchedule schedule;
  const std::string final_key = name + "_final", steps_key = name + "_anneal_steps";
  if (sac.child(final_key) && !sac.child(final_key).IsNull()) {
    schedule.final = sac.get(final_key, 0.0);
    const std::vector<double> steps = sac.get(steps_key, std::vector<double>{});
    require(std::isfinite(*schedule.final) && (!positive || *schedule.final > 0),
            "sac." + final_key + (positive ? " must be finite and > 0" : " must be finite"));
    require(steps.size() == 2 && steps[0] >= 0 && steps[1] >= steps[0] && steps[1] < 1e15,
            "sac." + final_key + " needs sac." + steps_key +
                ": [start, end], env steps with 0 <= start <= end");
    schedule.start_step = static_cast<uint64_t>(steps[0]);
    schedule.end_step = static_cast<uint64_t>(steps[1]);
  } else {
    require(!sac.child(steps_key), "sac." + steps_key + " without sac." + final_key);
  }
  return schedule;
}

// Options that were tried, did not help and were taken out (their runs pages under
// docs/runs/ keep the record). A config that still names one is refused, whatever the
// value: read silently, an old config that turned one on would now train something else.
void refuseRemoved(ConfigReader& section, const std::string& where, const std::string& key) {
  if (section.child(key)) {
    throw std::invalid_argument("config: " + where + "." + key +
                                " was removed (it did not help; see docs/runs/); delete the key");
  }
}

}  // namespace

std::string toString(ContextMode mode) { return mode == ContextMode::Pearl ? "pearl" : "cemrl"; }

ContextMode contextModeFromString(const std::string& name) {
  if (name == "cemrl") return ContextMode::Cemrl;
  if (name == "pearl") return ContextMode::Pearl;
  throw std::invalid_argument("config: train.context_mode '" + name +
                              "' is not one of: cemrl, pearl");
}

CemrlConfig CemrlConfig::fromYaml(const YAML::Node& root) {
  CemrlConfig c;
  ConfigReader top(root, "root");
  c.env = EnvConfig::fromYaml(top.child("env"));
  // Dimensions come from the robot model itself, read without building a simulation;
  // EnvSpec also rejects a robot, model and env section that do not fit together.
  const EnvSpec spec = EnvSpec::fromConfig(c.env);
  const int obs = spec.observation_dim, act = spec.action_dim;

  ConfigReader enc(top.child("encoder"), "encoder");
  c.encoder.hidden = widths(enc, "hidden", c.encoder.hidden);
  c.encoder.num_classes = enc.get("num_classes", c.encoder.num_classes);
  c.encoder.latent_dim = enc.get("latent_dim", c.encoder.latent_dim);
  c.encoder.context_length = enc.get("context_length", c.encoder.context_length);
  c.encoder.learned_prior = enc.get("learned_prior", c.encoder.learned_prior);
  c.encoder.prior_std = enc.get("prior_std", c.encoder.prior_std);
  c.encoder.variance_floor = enc.get("variance_floor", c.encoder.variance_floor);
  refuseRemoved(enc, "encoder", "previous_reward");
  enc.finish();
  c.encoder.input_dim = TransitionFeatures{obs, act}.dim();
  require(c.encoder.num_classes >= 1 && c.encoder.num_classes <= kMaxClasses &&
              c.encoder.latent_dim >= 1 && c.encoder.latent_dim <= kMaxLatent &&
              c.encoder.context_length >= 1 && c.encoder.context_length <= kMaxContext,
          "encoder num_classes in [1, " + std::to_string(kMaxClasses) + "], latent_dim in [1, " +
              std::to_string(kMaxLatent) + "], context_length in [1, " +
              std::to_string(kMaxContext) + "]");
  // The floor bounds each transition's precision, so no single transition can outweigh
  // the rest of its window; it must stay below the prior's variance to leave room to learn.
  require(std::isfinite(c.encoder.prior_std) && c.encoder.prior_std > 0 &&
              std::isfinite(c.encoder.variance_floor) && c.encoder.variance_floor > 0 &&
              c.encoder.variance_floor < c.encoder.prior_std * c.encoder.prior_std,
          "encoder prior_std must be > 0 and variance_floor in (0, prior_std^2)");

  ConfigReader dec(top.child("decoder"), "decoder");
  c.decoder.hidden = widths(dec, "hidden", c.decoder.hidden);
  c.decoder.state_dims = dec.get("state_dims", obs);
  dec.finish();
  c.decoder.obs_dim = obs;
  c.decoder.action_dim = act;
  c.decoder.latent_dim = c.encoder.latent_dim;
  require(c.decoder.state_dims >= 1 && c.decoder.state_dims <= obs,
          "decoder.state_dims must be in [1, " + std::to_string(obs) + "]");

  ConfigReader rec(top.child("reconstruction"), "reconstruction");
  auto& rc = c.reconstruction;
  rc.lr = rec.get("lr", rc.lr);
  rc.batch_size = rec.get("batch_size", rc.batch_size);
  rc.max_steps = rec.get("max_steps", rc.max_steps);
  rc.alpha_kl = rec.get("alpha_kl", rc.alpha_kl);
  rc.beta_kl = rec.get("beta_kl", rc.beta_kl);
  rc.validation_fraction = rec.get("validation_fraction", rc.validation_fraction);
  rc.patience = rec.get("patience", rc.patience);
  rc.eval_interval = rec.get("eval_interval", rc.eval_interval);
  rc.reweight_interval = rec.get("reweight_interval", rc.reweight_interval);
  rc.adaptive_weights = rec.get("adaptive_weights", rc.adaptive_weights);
  rc.class_supervision = rec.get("class_supervision", rc.class_supervision);
  rc.class_loss_weight = rec.get("class_loss_weight", rc.class_loss_weight);
  rec.finish();
  require(rc.lr > 0 && rc.batch_size >= 1 && rc.batch_size <= kMaxBatch && rc.max_steps >= 0 &&
              rc.eval_interval >= 1 && rc.reweight_interval >= 1 && rc.validation_fraction >= 0 &&
              rc.validation_fraction < 1,
          "reconstruction: lr > 0, batch_size >= 1, intervals >= 1, validation_fraction in [0, 1)");
  require(rc.class_loss_weight >= 0 && std::isfinite(rc.class_loss_weight),
          "reconstruction.class_loss_weight must be a finite value >= 0");

  ConfigReader sac(top.child("sac"), "sac");
  std::vector<int> sac_hidden = widths(sac, "hidden", {300, 300, 300});
  c.sac.hidden_sizes.assign(sac_hidden.begin(), sac_hidden.end());
  // One rate for actor, critics and temperature (released), each overridable.
  const double sac_lr = sac.get("lr", 3e-4);
  c.sac.policy_lr = sac.get("policy_lr", sac_lr);
  c.sac.q_lr = sac.get("q_lr", sac_lr);
  c.sac.alpha_lr = sac.get("alpha_lr", sac_lr);
  for (double lr : {c.sac.policy_lr, c.sac.q_lr, c.sac.alpha_lr})
    require(lr > 0 && std::isfinite(lr),
            "sac: lr, policy_lr, q_lr and alpha_lr must be finite and > 0");
  c.sac.gamma = sac.get("gamma", c.sac.gamma);
  c.sac.tau = sac.get("tau", c.sac.tau);
  if (sac.child("target_entropy") && !sac.child("target_entropy").IsNull()) {
    c.sac.target_entropy = sac.get("target_entropy", 0.0);
  }
  c.sac.initial_log_alpha = sac.get("initial_log_alpha", c.sac.initial_log_alpha);
  refuseRemoved(sac, "sac", "critic_layer_norm");
  c.entropy_schedule = readSchedule(sac, "target_entropy", false);
  c.q_lr_schedule = readSchedule(sac, "q_lr", true);
  sac.finish();
  c.sac.obs_dim = obs;
  c.sac.action_dim = act;
  c.sac.latent_dim = c.encoder.latent_dim;
  require(c.sac.gamma > 0 && c.sac.gamma <= 1 && c.sac.tau > 0 && c.sac.tau <= 1,
          "sac: gamma and tau must be in (0, 1]");

  ConfigReader tr(top.child("train"), "train");
  auto& t = c.train;
  t.epochs = tr.get("epochs", t.epochs);
  t.seed = tr.get("seed", t.seed);
  t.buffer_capacity = tr.get("buffer_capacity", t.buffer_capacity);
  t.collect_episodes = tr.get("collect_episodes", t.collect_episodes);
  t.collect_steps = tr.get("collect_steps", t.collect_steps);
  t.sac_steps = tr.get("sac_steps", t.sac_steps);
  t.sac_batch_size = tr.get("sac_batch_size", t.sac_batch_size);
  t.checkpoint_every = tr.get("checkpoint_every", t.checkpoint_every);
  t.snapshot_buffer = tr.get("snapshot_buffer", t.snapshot_buffer);
  t.context_mode = contextModeFromString(tr.get("context_mode", toString(t.context_mode)));
  t.pearl_episodes_per_task = tr.get("pearl_episodes_per_task", t.pearl_episodes_per_task);
  t.threads = tr.get("threads", t.threads);
  const std::string next_z = tr.get("next_z", std::string(t.same_next_z ? "same" : "next"));
  require(next_z == "next" || next_z == "same",
          "train.next_z must be next or same, got '" + next_z + "'");
  t.same_next_z = next_z == "same";
  t.collect_beside_updates = tr.get("collect_beside_updates", t.collect_beside_updates);
  {
    const std::string name = tr.get("precision", std::string(nn::precisionName(t.precision)));
    const std::optional<nn::Precision> precision = nn::precisionFromName(name);
    require(precision.has_value(), "train.precision must be fp32 or bf16, got '" + name + "'");
    t.precision = *precision;
  }
  for (const char* key : {"n_step", "reward_centering", "deterministic_collect_episodes",
                          "deterministic_collect_until_steps"}) {
    refuseRemoved(tr, "train", key);
  }
  tr.finish();
  require(t.threads == 1 || t.threads == 2, "train.threads must be 1 or 2");
  require(t.epochs >= 0 && t.buffer_capacity >= 1 && t.buffer_capacity <= kMaxBufferCapacity &&
              t.collect_episodes >= 0 && t.collect_steps >= 0 && t.sac_steps >= 0 &&
              t.sac_batch_size >= 1 && t.sac_batch_size <= kMaxBatch && t.checkpoint_every >= 1,
          "train: counts must be >= 0 (buffer_capacity, sac_batch_size, checkpoint_every >= 1)");
  require(t.pearl_episodes_per_task >= 1 && t.pearl_episodes_per_task <= kMaxContext,
          "train.pearl_episodes_per_task must be in [1, " + std::to_string(kMaxContext) + "]");
  c.sac.seed = t.seed;
  c.setThreads(t.threads);

  ConfigReader ev(top.child("eval"), "eval");
  auto& e = c.eval;
  e.episodes = ev.get("episodes", e.episodes);
  e.episode_length = ev.get("episode_length", e.episode_length);
  e.switching = TriggerConfig::fromYaml(ev.child("switching"), "eval.switching", e.switching);
  e.every = ev.get("every", e.every);
  e.tolerance = ev.get("tolerance", e.tolerance);
  e.settle_window = ev.get("settle_window", e.settle_window);
  e.exclude_after_change = ev.get("exclude_after_change", e.exclude_after_change);
  e.few_shot_episodes = ev.get("few_shot_episodes", e.few_shot_episodes);
  ev.finish();
  require(e.episodes >= 0 && e.episode_length >= 0 && e.every >= 1 && e.tolerance > 0 &&
              e.settle_window >= 1 && e.exclude_after_change >= 0,
          "eval: episodes >= 0, every >= 1, tolerance > 0, settle_window >= 1");
  require(e.few_shot_episodes >= 1 && e.few_shot_episodes <= kMaxContext,
          "eval.few_shot_episodes must be in [1, " + std::to_string(kMaxContext) + "]");
  c.ablation = LatentAblationConfig::fromYaml(top.child("ablation"));
  top.finish();
  // The oracle's z is one number, the task's first parameter: across base tasks the same
  // number would name different tasks.
  require(!c.ablation.oracle_z || c.env.tasks.baseTasks().size() == 1,
          "ablation.oracle_z needs a single base task (env.tasks), got " +
              std::to_string(c.env.tasks.baseTasks().size()));

  // Collection on its own thread shares no stream with the updates (beside_collection.h):
  // the ablation's noise and pearl's episode-task index would be.
  require(!t.collect_beside_updates ||
              (t.context_mode == ContextMode::Cemrl && !c.ablation.active()),
          "train.collect_beside_updates needs train.context_mode cemrl and no z ablation "
          "(their streams are shared with the updates)");

  if (t.context_mode == ContextMode::Pearl) {
    // PEARL's posterior is a single Gaussian: with K > 1 the mixture's class fusion
    // would be silently dropped.
    require(c.encoder.num_classes == 1,
            "train.context_mode pearl is the single-Gaussian baseline: it needs "
            "encoder.num_classes 1, got " +
                std::to_string(c.encoder.num_classes));
    // Its context is drawn from other episodes of the same task: only meaningful when
    // the task stays fixed for the whole episode.
    require(c.env.trigger.mode == TriggerMode::None,
            "train.context_mode pearl needs a stationary environment (env.trigger.mode: "
            "none): a context from other episodes says nothing about a task that changes");
    require(!c.ablation.active(), "train.context_mode pearl is not combined with z ablations");
  }

  if (rc.class_supervision) {
    // One class per base task, the label being the base task's place in env.tasks.base_tasks.
    const size_t base_tasks = c.env.tasks.baseTasks().size();
    require(c.env.tasks.mixed() && static_cast<size_t>(c.encoder.num_classes) == base_tasks,
            "reconstruction.class_supervision labels each transition with its base task: it "
            "needs env.tasks.base_tasks with as many entries as encoder.num_classes (" +
                std::to_string(c.encoder.num_classes) + "), got " + std::to_string(base_tasks));
    require(t.context_mode == ContextMode::Cemrl,
            "reconstruction.class_supervision is not combined with train.context_mode pearl");
  }

  std::ostringstream text;
  text << root;
  c.yaml = text.str();
  return c;
}

CemrlConfig CemrlConfig::fromFile(const std::string& path) {
  try {
    return fromYaml(loadYamlFile(path));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

CemrlConfig CemrlConfig::fromText(const std::string& yaml) { return fromYaml(YAML::Load(yaml)); }

}  // namespace cemrl
