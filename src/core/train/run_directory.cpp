#include "cemrl/train/run_directory.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cemrl {

namespace fs = std::filesystem;

namespace {
constexpr const char* kCheckpoint = "checkpoint.ckpt";
constexpr const char* kModel = "model.ckpt";
constexpr const char* kProgress = "progress.csv";

void saveWeights(const CemrlModel& model, const std::string& path) {
  Checkpoint weights;
  model.write(weights, false);
  weights.save(path);
}
}  // namespace

RunDirectory::RunDirectory(std::string path) : path_(std::move(path)) {
  fs::create_directories(path_);
  for (const char* f : {kCheckpoint, kModel}) {
    Checkpoint::removeStaleTemporaries(path_ + "/" + f);
  }
}

std::string RunDirectory::modelPath() const { return path_ + "/" + kModel; }
std::string RunDirectory::checkpointPath() const { return path_ + "/" + kCheckpoint; }

void RunDirectory::writeConfig(const std::string& yaml) const {
  std::ofstream(path_ + "/config.yaml") << yaml << "\n";
}

void RunDirectory::saveCheckpoint(const CemrlModel& model, const Checkpoint& full) const {
  saveWeights(model, modelPath());
  full.save(checkpointPath());
}

void RunDirectory::keepModel(const CemrlModel& model, int epoch) const {
  fs::create_directories(path_ + "/models");
  saveWeights(model, path_ + "/models/model_" + std::to_string(epoch) + ".ckpt");
}

Checkpoint RunDirectory::loadCheckpoint(const std::string& config_yaml) const {
  const std::string path = checkpointPath();
  Checkpoint full = Checkpoint::load(path);
  if (full.text("config") != config_yaml) {
    throw std::runtime_error("cannot resume from '" + path +
                             "': it was written with another config (see " + path_ +
                             "/config.yaml of that run)");
  }
  return full;
}

void RunDirectory::appendProgress(const std::string& header, const std::string& row) const {
  const std::string path = path_ + "/" + kProgress;
  // Empty: a run killed between creating the file and writing to it.
  const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
  std::ofstream out(path, std::ios::app);
  if (fresh) out << header << '\n';
  out << row << '\n';
}

void RunDirectory::requireProgressHeader(const std::string& header) const {
  const std::string path = path_ + "/" + kProgress;
  if (!fs::exists(path) || fs::file_size(path) == 0) return;
  std::ifstream in(path);
  std::string existing;
  std::getline(in, existing);
  if (existing != header) {
    throw std::runtime_error("cannot resume in '" + path_ + "': its " + kProgress +
                             " has other columns than this build writes (a run of another "
                             "version); move it aside to resume");
  }
}

}  // namespace cemrl
