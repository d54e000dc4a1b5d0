// libFuzzer target: Checkpoint::load (the container parser) and every getter on what it
// accepts; then save + load again must give the same sections.
//
// Input: one flag byte, then a checkpoint file image. Flag bit 0 set: the image's
// magic, version, length and CRC are fixed up first (fuzz::sealCheckpoint), so that the
// section parser is reached; clear: the bytes are loaded as they are (header, truncation
// and CRC checks).
#include <stdexcept>
#include <string>

#include "cemrl/io/checkpoint.h"
#include "fuzz_util.h"

using cemrl::Checkpoint;

namespace {

// Reads every section through its typed getter; a wrong-typed getter must throw.
void readAll(const Checkpoint& c) {
  for (const std::string& name : c.names()) {
    FUZZ_CHECK(c.has(name));
    switch (c.type(name)) {
      case Checkpoint::Type::Text:
        (void)c.text(name).size();
        break;
      case Checkpoint::Type::Int:
        (void)c.integer(name);
        break;
      case Checkpoint::Type::Double:
        (void)c.real(name);
        break;
      case Checkpoint::Type::Floats: {
        const Eigen::MatrixXf m = c.floats(name);
        volatile float sink = m.size() > 0 ? m.sum() : 0.0f;
        (void)sink;
        break;
      }
      case Checkpoint::Type::Bytes:
        (void)c.bytes(name).size();
        break;
    }
    bool threw = false;
    try {
      if (c.type(name) == Checkpoint::Type::Text) {
        (void)c.bytes(name);
      } else {
        (void)c.text(name);
      }
    } catch (const std::runtime_error&) {
      threw = true;
    }
    FUZZ_CHECK(threw);
  }
  // getParams on any prefix present: either refuses or copies into matching shapes.
  for (const std::string& name : c.names()) {
    const auto dot = name.rfind('.');
    if (dot == std::string::npos || dot == 0) continue;
    const std::string prefix = name.substr(0, dot);
    std::vector<float> storage(64);
    cemrl::nn::ParamList<float> one(1);
    one[0].value = storage.data();
    one[0].rows = 8;
    one[0].cols = 8;
    try {
      c.getParams(prefix, one);
    } catch (const std::runtime_error&) {
    }
    break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const bool seal = data[0] & 1;
  const std::vector<uint8_t> image =
      seal ? fuzz::sealCheckpoint(data + 1, size - 1) : std::vector<uint8_t>(data + 1, data + size);
  static const std::string path = fuzz::scratchPath("in.ckpt");
  static const std::string again = fuzz::scratchPath("again.ckpt");
  fuzz::writeFile(path, image.data(), image.size());

  Checkpoint c;
  try {
    c = Checkpoint::load(path);
  } catch (const std::runtime_error& e) {
    // Refused: the message names the file.
    FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);
    return 0;
  }
  FUZZ_CHECK(c.source() == path);
  readAll(c);

  // What was accepted saves and loads back to the same sections.
  c.save(again);
  const Checkpoint d = Checkpoint::load(again);
  FUZZ_CHECK(d.names() == c.names());
  for (const std::string& name : c.names()) {
    FUZZ_CHECK(d.type(name) == c.type(name));
    switch (c.type(name)) {
      case Checkpoint::Type::Text:
        FUZZ_CHECK(d.text(name) == c.text(name));
        break;
      case Checkpoint::Type::Int:
        FUZZ_CHECK(d.integer(name) == c.integer(name));
        break;
      case Checkpoint::Type::Double: {
        const double a = c.real(name), b = d.real(name);
        FUZZ_CHECK(std::memcmp(&a, &b, sizeof a) == 0);
        break;
      }
      case Checkpoint::Type::Floats: {
        const Eigen::MatrixXf a = c.floats(name), b = d.floats(name);
        FUZZ_CHECK(a.rows() == b.rows() && a.cols() == b.cols());
        FUZZ_CHECK(a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(float) * a.size()) == 0);
        break;
      }
      case Checkpoint::Type::Bytes:
        FUZZ_CHECK(d.bytes(name) == c.bytes(name));
        break;
    }
  }
  return 0;
}
