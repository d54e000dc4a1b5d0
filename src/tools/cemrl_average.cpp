// cemrl_average --out <file> MODEL... : one model whose policy is the mean of the given
// models' policies (the epochs a run kept with cemrl_train --keep-models-from), the
// rest from the last of them.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cemrl/model/cemrl_model.h"
#include "cemrl/train/policy_average.h"
#include "guarded_main.h"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"Average the policies of several checkpoints of one run (the encoder, "
               "normaliser and critics of the last)."};
  std::string out;
  std::vector<std::string> paths;
  app.add_option("--out", out, "the model to write (atomically)")->required();
  app.add_option("models", paths, "model.ckpt files of one run, in epoch order")
      ->required()
      ->expected(1, -1);
  CLI11_PARSE(app, argc, argv);

  // Errors propagate to guardedMain, which prints them and exits with status 1.
  std::vector<std::unique_ptr<cemrl::CemrlModel>> models;
  std::vector<const cemrl::CemrlModel*> views;
  for (const std::string& p : paths) {
    models.push_back(cemrl::CemrlModel::load(p));
    views.push_back(models.back().get());
  }
  cemrl::CemrlModel& last = *models.back();
  cemrl::averagePolicies(last, views);
  cemrl::Checkpoint ckpt;
  last.write(ckpt, false);
  ckpt.save(out);
  std::printf("%s: the policy averaged over %zu models (epochs %d-%d), the rest of epoch %d\n",
              out.c_str(), models.size(), models.front()->epoch, last.epoch, last.epoch);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cemrl::tools::guardedMain("cemrl_average", run, argc, argv);
}
