// cemrl_train --config <yaml or shipped name> --out <dir> [--resume] [--epochs N] [--threads 1|2]
//             [--keep-models-from EPOCH]
// ROS-free CEMRL training, in-process at full speed, on the same core as the nodes.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "guarded_main.h"

#include "cemrl/nn/gemm_bf16.h"
#include "cemrl/train/cemrl_trainer.h"
#include "cemrl/config/config_lookup.h"

namespace {

std::string duration(double seconds) {
  char text[32];
  const long s = static_cast<long>(seconds);
  std::snprintf(text, sizeof(text), "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

int run(int argc, char** argv) {
  CLI::App app{"Train a CEMRL agent (encoder, decoder, SAC) on a config's environment."};
  std::string config_path, out_dir;
  bool resume = false;
  int epochs = -1;
  int threads = 0;
  int keep_models_from = 0;
  app.add_option("--config", config_path, "YAML config file (env, encoder, decoder, "
                 "reconstruction, sac, train, eval sections), or a shipped config's name "
                 "(hopper_stationary_vel: config/hopper_stationary_vel.yaml)")->required();
  app.add_option("--out", out_dir, "output directory: checkpoint.ckpt (with the "
                 "replay buffer), model.ckpt, progress.csv")->required();
  app.add_flag("--resume", resume, "continue from the checkpoint in --out");
  app.add_option("--epochs", epochs, "override train.epochs (total, counting resumed epochs)");
  app.add_option("--threads", threads, "threads of the SAC and ELBO updates, 1 or 2 "
                 "(override train.threads; the same result, 2 is faster on two free cores)")
      ->check(CLI::Range(1, 2));
  app.add_option("--keep-models-from", keep_models_from,
                 "keep the weights of every epoch from this one on as "
                 "<out>/models/model_<epoch>.ckpt, to pick one with scripts/select_model.sh")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  // Errors propagate to guardedMain, which prints them and exits with status 1.
  cemrl::CemrlConfig config = cemrl::CemrlConfig::fromFile(cemrl::configPath(config_path));
  if (epochs >= 0) config.train.epochs = epochs;
  if (threads > 0) config.setThreads(threads);  // not in config.yaml: resume still matches
  if (!resume && std::filesystem::exists(out_dir + "/checkpoint.ckpt")) {
    std::fprintf(stderr, "%s already holds a run: pass --resume to continue it, or choose "
                 "another --out\n", out_dir.c_str());
    return 2;
  }
  cemrl::CemrlTrainer trainer(config, out_dir);
  trainer.keepModelsFrom(keep_models_from);
  if (resume) {
    trainer.resume();
    std::printf("resumed %s at epoch %d, %lu env steps\n", out_dir.c_str(), trainer.epoch(),
                static_cast<unsigned long>(trainer.model().env_steps));
  }
  if (config.train.precision == cemrl::nn::Precision::Bf16) {
    // Which kernel runs says whether the speed is the instruction's or the emulation's
    // (the bits are the same either way).
    std::printf("train.precision bf16: ELBO steps and SAC updates with bf16 operands, fp32 "
                "accumulation, kernel %s\n", cemrl::nn::bf16KernelName());
  }
  const int start_epoch = trainer.epoch();
  double spent = 0;
  trainer.run([&](const cemrl::EpochLog& log) {
    spent += log.epoch_seconds;
    const int done = log.epoch - start_epoch;
    const double eta = spent / done * (config.train.epochs - log.epoch);
    // Velocity tasks: the tracking error; direction tasks with classes: the class share
    // and whether the directions keep classes of their own (with flips).
    char task_column[64];
    const cemrl::EvalStats& sw = log.eval_switch;
    if (!sw.directions.empty()) {
      std::snprintf(task_column, sizeof task_column, "classes %.0f%% %s",
                    100 * sw.class_accuracy,
                    sw.directions.size() < 2 ? "one direction"
                    : sw.classes_separated   ? "separated"
                                             : "merged");
    } else {
      std::snprintf(task_column, sizeof task_column, "|v-g| %.2f", sw.velocity_error);
    }
    std::printf("epoch %d/%d | %lu steps | %s | collect %.1f | eval %.1f (fixed %.1f) | "
                "%s | elbo %.3f (%d steps) | q %.3f | alpha %.3f | ETA %s\n",
                log.epoch, config.train.epochs, static_cast<unsigned long>(log.env_steps),
                duration(log.wall_time).c_str(), log.collect_return, sw.mean_return,
                log.eval_fixed.mean_return, task_column, log.reconstruction.train_loss,
                log.reconstruction.steps, log.sac.q1_loss, log.sac.alpha, duration(eta).c_str());
    // Where the epoch's wall clock went (progress.csv has the same columns).
    const cemrl::EpochSeconds& t = log.seconds;
    std::printf("  %.1f s: collect %.1f | elbo %.1f | relabel %.1f | sac %.1f | eval %.1f | "
                "checkpoint %.1f\n",
                log.epoch_seconds, t.collect, t.reconstruction, t.relabel, t.sac, t.eval,
                t.checkpoint);
    if (log.evaluated && config.train.context_mode == cemrl::ContextMode::Pearl) {
      std::printf("  few-shot (PEARL protocol) last-episode return %.1f\n",
                  log.eval_few_shot.final_return);
    }
    std::fflush(stdout);
  });
  std::printf("done: %s/model.ckpt\n", out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cemrl::tools::guardedMain("cemrl_train", run, argc, argv);
}
