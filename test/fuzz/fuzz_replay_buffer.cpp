// libFuzzer target: ReplayBuffer::deserialize (checkpoint.ckpt's trainer.buffer, read by
// resume), then what training does with the restored buffer: contexts of every slot, next slots,
// sampling with a minimum context, one more transition, and serialize/deserialize again.
//
// Input: 4 bytes choose the buffer's dimensions (capacity 1..64, obs 1..8, action 1..4,
// latent 1..3: the snapshot must match them, as it must match the config on resume),
// the rest is the snapshot image. Seeds: snapshots of small buffers (scripts/fuzz.sh
// seeds).
#include <random>
#include <stdexcept>
#include <vector>

#include "cemrl/data/replay_buffer.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  const int capacity = 1 + data[0] % 64, obs = 1 + data[1] % 8, act = 1 + data[2] % 4,
            latent = 1 + data[3] % 3;
  const std::vector<uint8_t> image(data + 4, data + size);
  cemrl::ReplayBuffer buffer(capacity, obs, act, latent);
  try {
    buffer.deserialize(image);
  } catch (const std::runtime_error&) {
    // Refused: the buffer must be untouched (still empty).
    FUZZ_CHECK(buffer.size() == 0 && buffer.totalAdded() == 0);
    return 0;
  }
  FUZZ_CHECK(buffer.size() >= 0 && buffer.size() <= capacity);

  // Everything the trainer and the relabeller do with a buffer.
  const int T = 1 + data[3] % 6;
  std::vector<int> slots;
  for (int i = 0; i < buffer.size(); ++i) {
    const int s = buffer.slot(i);
    FUZZ_CHECK(s >= 0 && s < capacity);
    const int n = buffer.contextLength(s, T);
    FUZZ_CHECK(n >= 0 && n <= T);
    const int next = buffer.nextSlot(s);
    FUZZ_CHECK(next >= 0 && next < capacity);
    slots.push_back(s);
  }
  Eigen::MatrixXf features, mask;
  buffer.gatherContexts(slots, T, features, mask);
  buffer.gatherFeatures(slots, features);
  if (buffer.size() > 0) {
    std::mt19937_64 rng(7);
    std::vector<int> sampled;
    buffer.sample(8, rng, sampled);
    try {
      buffer.sample(4, rng, sampled, 1);
    } catch (const std::logic_error&) {  // no transition with a context: documented
    }
  }
  const Eigen::VectorXf s = Eigen::VectorXf::Zero(obs), a = Eigen::VectorXf::Zero(act);
  const uint64_t episode = buffer.size() > 0 ? buffer.episode(buffer.slot(buffer.size() - 1)) : 1;
  buffer.add(episode, 1, s, a, 0.0f, s, false);

  // A buffer restored from a snapshot snapshots and restores to itself.
  const std::vector<uint8_t> again = buffer.serialize();
  cemrl::ReplayBuffer copy(capacity, obs, act, latent);
  copy.deserialize(again);
  FUZZ_CHECK(copy.serialize() == again);
  return 0;
}
