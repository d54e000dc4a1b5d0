#pragma once

// Checkpoints for the graph rostests (graph_lockstep, graph_hz), made by the real
// trainer: cemrl_train on test/ros/graph_tiny.yaml (tiny networks,
// about a second per epoch), so that the nodes are tested on what the trainer writes.
// Plus damaged copies for the refusal tests.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <stdlib.h>
#include <yaml-cpp/yaml.h>

#include "cemrl/io/checkpoint.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/config/cemrl_config.h"

namespace graph_test {

// A fresh directory /tmp/<prefix>XXXXXX.
inline std::string makeTempDir(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (!mkdtemp(buffer.data())) throw std::runtime_error("mkdtemp " + pattern + " failed");
  return buffer.data();
}

inline std::vector<char> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeFile(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

// Trains `epochs` epochs of `config` into `out_dir` (which must not hold a run) and
// returns out_dir/model.ckpt, whose version is then `epochs` (one checkpoint per epoch).
// Throws with the trainer's output on failure.
inline std::string train(const std::string& config, const std::string& out_dir, int epochs) {
  const std::string log = out_dir + ".log";
  // The cemrl_train built beside this test binary, not `rosrun`: with a second
  // workspace inside the package (the sanitizer build) rosrun finds two and asks which.
  const std::string tool =
      (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "cemrl_train").string();
  const std::string command = "'" + tool + "' --config '" + config + "' --out '" +
                              out_dir + "' --epochs " + std::to_string(epochs) + " > '" + log +
                              "' 2>&1";
  const int rc = std::system(command.c_str());
  const std::string model = out_dir + "/model.ckpt";
  if (rc != 0 || !std::filesystem::exists(model)) {
    std::string output;
    try {
      const std::vector<char> bytes = readFile(log);
      output.assign(bytes.begin(), bytes.end());
    } catch (const std::exception&) {
    }
    throw std::runtime_error("`" + command + "` failed (status " + std::to_string(rc) +
                             "): " + output);
  }
  return model;
}

// A copy of `from` with one payload byte in the middle flipped: the CRC check must
// catch it.
inline void writeCorrupted(const std::string& from, const std::string& to) {
  std::vector<char> bytes = readFile(from);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  writeFile(to, bytes);
}

// The first half of `from`, as a copy cut off mid-write would be.
inline void writeTruncated(const std::string& from, const std::string& to) {
  std::vector<char> bytes = readFile(from);
  bytes.resize(bytes.size() / 2);
  writeFile(to, bytes);
}

// An untrained but well-formed checkpoint of `config` with another latent dimension
// (version 99): the nodes must refuse it as of other dimensions.
inline void writeOtherDims(const std::string& config, int latent_dim, const std::string& to) {
  YAML::Node root = YAML::LoadFile(config);
  root["encoder"]["latent_dim"] = latent_dim;
  cemrl::CemrlModel model(cemrl::CemrlConfig::fromYaml(root));
  model.version = 99;
  cemrl::Checkpoint ckpt;
  model.write(ckpt, false);
  ckpt.save(to);
}

}  // namespace graph_test
