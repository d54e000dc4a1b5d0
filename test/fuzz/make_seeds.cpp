// Writes the generated part of the seed corpora in test/fuzz/corpus/<target>/ (run by
// `scripts/fuzz.sh seeds`; the output is committed): valid inputs of each reader, made
// with the writers of the same code, so that the fuzzers start deep in the format.
//   make_seeds CORPUS_DIR REPO_DIR
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <ros/serialization.h>

#include "cemrl/data/replay_buffer.h"
#include "cemrl/io/checkpoint.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl_ros/TaskBelief.h"
#include "cemrl_ros/Transition.h"

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

namespace {

std::string corpus;

void put(const std::string& target, const std::string& name, const Bytes& data) {
  const fs::path dir = fs::path(corpus) / target;
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
}

Bytes readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Bytes image(const cemrl::Checkpoint& c) {
  const std::string path = "seed.ckpt";
  c.save(path);
  Bytes b = readAll(path);
  fs::remove(path);
  return b;
}

// Flag byte + image; `sealed` inputs leave out the CRC (fuzz::sealCheckpoint appends it).
Bytes withFlag(uint8_t flag, Bytes img, bool sealed) {
  if (sealed) img.resize(img.size() - 4);
  img.insert(img.begin(), flag);
  return img;
}

// Tiny configs (widths 4): small checkpoints, so that mutations hit structure, not
// just float payloads. K = 2, D = 2 and K = 1, D = 1.
const char* kConfigK2 = R"(env:
  episode_length: 40
  tasks: {family: goal_velocity, low: 0.5, high: 3.0, num_train: 4, num_test: 2, seed: 1}
  trigger: {mode: none}
encoder: {hidden: [4], num_classes: 2, latent_dim: 2, context_length: 3}
decoder: {hidden: [4]}
reconstruction: {batch_size: 8, max_steps: 5}
sac: {hidden: [4]}
train: {epochs: 1, seed: 3, buffer_capacity: 100, collect_episodes: 1, sac_steps: 2, sac_batch_size: 8}
eval: {episodes: 0}
)";
const char* kConfigK1 = R"(env:
  episode_length: 20
  tasks: {family: goal_direction, num_train: 2, num_test: 2}
  trigger: {mode: time, min_interval_steps: 5, max_interval_steps: 9}
encoder: {hidden: [3], num_classes: 1, latent_dim: 1, context_length: 2}
decoder: {hidden: [3]}
sac: {hidden: [3, 3]}
)";

void checkpointSeeds() {
  cemrl::Checkpoint c;
  c.putText("config", "a: 1");
  c.putInt("meta.version", -3);
  c.putDouble("meta.train_time", 1.5);
  const Eigen::MatrixXf m = Eigen::MatrixXf::Constant(2, 3, 0.25f);
  c.putFloats("encoder.0", m);
  c.putFloats("empty", Eigen::MatrixXf(0, 0));
  c.putBytes("buffer", Bytes{1, 2, 3, 4, 5});
  const Bytes every = image(c);
  put("fuzz_checkpoint", "every_type", withFlag(0, every, false));
  put("fuzz_checkpoint", "every_type_sealed", withFlag(1, every, true));
  const Bytes none = image(cemrl::Checkpoint());
  put("fuzz_checkpoint", "no_sections", withFlag(0, none, false));
  put("fuzz_checkpoint", "no_sections_sealed", withFlag(1, none, true));
  put("fuzz_checkpoint", "truncated", withFlag(0, Bytes(every.begin(), every.begin() + 40), false));
}

void modelSeeds() {
  int i = 0;
  for (const char* text : {kConfigK2, kConfigK1}) {
    const cemrl::CemrlConfig config = cemrl::CemrlConfig::fromText(text);
    cemrl::CemrlModel model(config);
    model.version = 2;
    model.env_steps = 100;
    model.epoch = 1;
    for (bool with_optimizers : {false, true}) {
      cemrl::Checkpoint c;
      model.write(c, with_optimizers);
      const std::string name =
          std::string(with_optimizers ? "checkpoint_" : "model_") + (i == 0 ? "k2d2" : "k1d1");
      const Bytes img = image(c);
      put("fuzz_cemrl_model", name, withFlag(with_optimizers ? 1 : 0, img, true));
      if (i == 0 && !with_optimizers) put("fuzz_checkpoint", name, withFlag(1, img, true));
    }
    ++i;
  }
}

void bufferSeeds() {
  auto seed = [](const std::string& name, int capacity, int obs, int act, int latent,
                 const cemrl::ReplayBuffer& b) {
    Bytes out{static_cast<uint8_t>(capacity - 1), static_cast<uint8_t>(obs - 1),
              static_cast<uint8_t>(act - 1), static_cast<uint8_t>(latent - 1)};
    const Bytes img = b.serialize();
    out.insert(out.end(), img.begin(), img.end());
    put("fuzz_replay_buffer", name, out);
  };
  std::mt19937 rng(1);
  std::normal_distribution<float> n;
  auto vec = [&](int d) {
    Eigen::VectorXf v(d);
    for (int k = 0; k < d; ++k) v[k] = n(rng);
    return v;
  };
  {
    cemrl::ReplayBuffer b(8, 3, 2, 1);
    seed("empty", 8, 3, 2, 1, b);
  }
  {
    // Two episodes interleaved, one with a gap (a lost message).
    cemrl::ReplayBuffer b(16, 3, 2, 2);
    for (int step = 1; step <= 5; ++step) {
      b.add(1, step, vec(3), vec(2), n(rng), vec(3), step == 5, 0.5f);
      if (step != 3) b.add(2, step, vec(3), vec(2), n(rng), vec(3), false, 1.5f);
    }
    seed("interleaved", 16, 3, 2, 2, b);
  }
  {
    // A full ring that wrapped: the oldest episode partly overwritten.
    cemrl::ReplayBuffer b(6, 2, 1, 1);
    for (int e = 1; e <= 3; ++e) {
      for (int step = 1; step <= 4; ++step) b.add(e, step, vec(2), vec(1), n(rng), vec(2), false);
    }
    seed("wrapped", 6, 2, 1, 1, b);
  }
}

template <typename M>
Bytes wire(const M& msg) {
  const uint32_t size = ros::serialization::serializationLength(msg);
  Bytes out(size);
  ros::serialization::OStream stream(out.data(), size);
  ros::serialization::serialize(stream, msg);
  return out;
}

void messageSeeds() {
  // Mode byte, dims bytes (obs - 1, action - 1, classes - 1, latent - 1), payload.
  auto seed = [](const std::string& name, uint8_t mode, Bytes payload) {
    Bytes out{mode, 19, 5, 1, 1};  // the half-cheetah: obs 20, action 6; K = 2, D = 2
    out.insert(out.end(), payload.begin(), payload.end());
    put("fuzz_msg_conversions", name, out);
  };
  cemrl_ros::Transition t;
  t.header.seq = 7;
  t.header.frame_id = "world";
  t.episode = 3;
  t.step = 12;
  t.state.assign(20, 0.1);
  t.action.assign(6, -0.5);
  t.reward = -1.25;
  t.next_state.assign(20, 0.2);
  t.task.name = "goal_velocity";
  t.task.index = 4;
  t.task.params = {1.5};
  t.forward_velocity = 1.2;
  seed("transition_wire", 4, wire(t));
  t.reset = true;
  t.step = 0;
  t.state.clear();
  t.action.clear();
  seed("transition_reset_wire", 4, wire(t));

  cemrl_ros::TaskBelief b;
  b.header.frame_id = "world";
  b.class_probs = {0.25f, 0.75f};
  b.most_likely_class = 1;
  b.z = {0.5f, -0.5f};
  b.z_variance = {0.1f, 0.2f};
  b.class_means = {0.0f, 0.1f, 0.5f, -0.5f};
  b.class_variances = {1.0f, 1.0f, 0.1f, 0.2f};
  b.context_length = 5;
  seed("belief_wire", 5, wire(b));

  // Field-by-field modes: bytes that pick exact lengths (palette index 5+ = exact).
  Bytes fields(200);
  for (size_t k = 0; k < fields.size(); ++k) fields[k] = static_cast<uint8_t>(k * 37 + 11);
  seed("transition_fields", 0, fields);
  seed("belief_fields", 2, fields);
  seed("belief_roundtrip", 3, fields);
}

void configSeeds(const std::string& repo) {
  put("fuzz_config", "tiny_k2d2.yaml", Bytes(kConfigK2, kConfigK2 + std::strlen(kConfigK2)));
  put("fuzz_config", "tiny_k1d1.yaml", Bytes(kConfigK1, kConfigK1 + std::strlen(kConfigK1)));
  for (const char* dir : {"config", "test/ros"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(repo) / dir)) {
      if (entry.path().extension() == ".yaml") {
        put("fuzz_config", entry.path().filename().string(), readAll(entry.path().string()));
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_seeds CORPUS_DIR REPO_DIR\n";
    return 2;
  }
  corpus = argv[1];
  checkpointSeeds();
  modelSeeds();
  bufferSeeds();
  messageSeeds();
  configSeeds(argv[2]);
  std::cout << "seeds written to " << corpus << "\n";
  return 0;
}
