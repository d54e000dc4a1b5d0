// Checkpoint files: round trips, the documented byte layout, and that every damaged,
// truncated or mismatched file is refused with a message instead of loaded.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cemrl/io/checkpoint.h"
#include "cemrl/io/crc32.h"

namespace cemrl {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

Bytes readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const Bytes& bytes, std::size_t count) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(count));
  ASSERT_TRUE(out.good()) << path;
}
void writeBytes(const std::string& path, const Bytes& bytes) {
  writeBytes(path, bytes, bytes.size());
}

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// Little-endian writers for crafting files by hand, independent of the code under test.
void putU32(Bytes& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void putU64(Bytes& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

Bytes header(uint32_t count, uint32_t version = 1) {
  Bytes b = {'C', 'E', 'M', 'R', 'L', 'C', 'K', 'P'};
  putU32(b, version);
  putU64(b, 0);  // total length, filled in by seal()
  putU32(b, count);
  return b;
}

void section(Bytes& b, const std::string& name, uint8_t tag, uint64_t rows, uint64_t cols,
             uint64_t length, const Bytes& payload) {
  putU32(b, static_cast<uint32_t>(name.size()));
  b.insert(b.end(), name.begin(), name.end());
  b.push_back(tag);
  putU64(b, rows);
  putU64(b, cols);
  putU64(b, length);
  b.insert(b.end(), payload.begin(), payload.end());
}

// Sets the length field and appends a valid CRC, so that a crafted file gets past the
// integrity checks and exercises the section checks behind them.
Bytes seal(Bytes b) {
  const uint64_t total = b.size() + 4;
  for (int i = 0; i < 8; ++i) b[12 + i] = static_cast<uint8_t>(total >> (8 * i));
  putU32(b, crc32(b.data(), b.size()));
  return b;
}

class CheckpointTest : public testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = testing::TempDir() + "/cemrl_ckpt_XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name) const { return dir_ + "/" + name; }

  // Loading must throw std::runtime_error (not crash, not bad_alloc, not succeed) with
  // the path and `mentions` in the message. Returns the message.
  std::string expectLoadError(const std::string& path, const std::string& mentions) {
    try {
      Checkpoint::load(path);
      ADD_FAILURE() << "loaded " << path;
      return "";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'" + path + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(mentions), std::string::npos) << what;
      return what;
    }
  }
  std::string expectLoadError(const Bytes& bytes, const std::string& mentions) {
    const std::string path = file("bad.ckpt");
    writeBytes(path, bytes);
    return expectLoadError(path, mentions);
  }

  std::string dir_;
};

// A small checkpoint with one section of every type.
Checkpoint smallCheckpoint() {
  Checkpoint c;
  c.putText("config", "env: {episode_length: 5}\n");
  c.putInt("step", 1234);
  c.putDouble("alpha", 0.25);
  Eigen::MatrixXf m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  c.putFloats("w", m);
  c.putBytes("rng", Bytes{9, 8, 7});
  return c;
}

Eigen::MatrixXf counting(Eigen::Index rows, Eigen::Index cols, float start) {
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = start + 0.5f * static_cast<float>(i);
  return m;
}

// A layer-like set of parameters over real Eigen buffers, as the nn layers expose them.
struct FakeNet {
  std::vector<Eigen::MatrixXf> values;
  std::vector<Eigen::MatrixXf> grads;

  FakeNet(const std::vector<std::pair<int, int>>& shapes, float fill) {
    for (const auto& [r, c] : shapes) {
      values.push_back(Eigen::MatrixXf::Constant(r, c, fill));
      grads.push_back(Eigen::MatrixXf::Constant(r, c, -1.0f));
    }
  }
  nn::ParamList<float> params() {
    nn::ParamList<float> list;
    for (std::size_t i = 0; i < values.size(); ++i) {
      list.push_back({values[i].data(), grads[i].data(), values[i].rows(), values[i].cols()});
    }
    return list;
  }
};

// ---------------------------------------------------------------- round trips

TEST_F(CheckpointTest, EveryTypeRoundTrips) {
  Checkpoint c;
  const std::string text("line 1\nUTF-8 \xc3\xa9, an embedded \0 NUL", 33);
  c.putText("config", text);
  c.putText("empty_text", "");
  c.putInt("neg", -42);
  c.putInt("min", std::numeric_limits<int64_t>::min());
  c.putInt("max", std::numeric_limits<int64_t>::max());
  c.putDouble("pi", 3.141592653589793);
  c.putDouble("neg_zero", -0.0);
  c.putDouble("inf", std::numeric_limits<double>::infinity());
  c.putDouble("nan", std::numeric_limits<double>::quiet_NaN());
  const Eigen::MatrixXf wide = counting(3, 5, -2.0f);
  c.putFloats("wide", wide);
  const Eigen::VectorXf vec = Eigen::VectorXf::LinSpaced(7, -1.0f, 1.0f);
  c.putFloats("vec", vec);
  const Eigen::MatrixXf big = counting(6, 6, 100.0f);
  c.putFloats("block", big.block(1, 2, 4, 3));  // has an outer stride
  const Eigen::MatrixXf tall = counting(4, 2, 7.0f);
  c.putFloats("raw", tall.data(), 4, 2);
  c.putFloats("empty", Eigen::MatrixXf(0, 4));
  Bytes snapshot(1 << 20);
  for (std::size_t i = 0; i < snapshot.size(); ++i)
    snapshot[i] = static_cast<uint8_t>(i * 7 + i / 251);
  c.putBytes("replay", snapshot);
  const uint32_t rng[3] = {1, 0xDEADBEEF, 3};
  c.putBytes("rng", rng, sizeof(rng));
  c.putBytes("none", Bytes{});

  const std::string path = file("all.ckpt");
  c.save(path);
  const Checkpoint l = Checkpoint::load(path);
  EXPECT_EQ(l.source(), path);
  EXPECT_EQ(l.names(), c.names());
  EXPECT_EQ(l.text("config"), text);
  EXPECT_EQ(l.text("empty_text"), "");
  EXPECT_EQ(l.integer("neg"), -42);
  EXPECT_EQ(l.integer("min"), std::numeric_limits<int64_t>::min());
  EXPECT_EQ(l.integer("max"), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(l.real("pi"), 3.141592653589793);
  EXPECT_EQ(l.real("neg_zero"), 0.0);
  EXPECT_TRUE(std::signbit(l.real("neg_zero")));
  EXPECT_EQ(l.real("inf"), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(l.real("nan")));
  const Eigen::MatrixXf wide_back = l.floats("wide");
  ASSERT_EQ(wide_back.rows(), 3);
  ASSERT_EQ(wide_back.cols(), 5);
  EXPECT_EQ(wide_back, wide);
  const Eigen::MatrixXf vec_back = l.floats("vec");
  ASSERT_EQ(vec_back.cols(), 1);
  EXPECT_EQ(Eigen::VectorXf(vec_back.col(0)), vec);
  EXPECT_EQ(l.floats("block"), Eigen::MatrixXf(big.block(1, 2, 4, 3)));
  EXPECT_EQ(l.floats("raw"), tall);
  EXPECT_EQ(l.floats("empty").rows(), 0);
  EXPECT_EQ(l.floats("empty").cols(), 4);
  EXPECT_EQ(l.bytes("replay"), snapshot);
  ASSERT_EQ(l.bytes("rng").size(), sizeof(rng));
  EXPECT_EQ(std::memcmp(l.bytes("rng").data(), rng, sizeof(rng)), 0);
  EXPECT_TRUE(l.bytes("none").empty());
  EXPECT_TRUE(l.has("wide"));
  EXPECT_FALSE(l.has("missing"));
  EXPECT_EQ(l.type("wide"), Checkpoint::Type::Floats);
  EXPECT_EQ(l.type("config"), Checkpoint::Type::Text);
}

TEST_F(CheckpointTest, ParamsRoundTripIntoAnotherNetwork) {
  const std::vector<std::pair<int, int>> shapes = {{4, 3}, {4, 1}, {2, 4}, {2, 1}};
  FakeNet saved(shapes, 0.0f);
  for (std::size_t i = 0; i < saved.values.size(); ++i) {
    saved.values[i] =
        counting(saved.values[i].rows(), saved.values[i].cols(), 10.0f * static_cast<float>(i));
  }
  Checkpoint c;
  c.putParams("encoder", saved.params());
  c.putText("encoder.note", "not a parameter, not counted");
  EXPECT_EQ(c.floats("encoder.2"), saved.values[2]);
  const std::string path = file("net.ckpt");
  c.save(path);

  FakeNet restored(shapes, 0.0f);
  Checkpoint::load(path).getParams("encoder", restored.params());
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    EXPECT_EQ(restored.values[i], saved.values[i]) << i;
    EXPECT_TRUE((restored.grads[i].array() == -1.0f).all()) << "gradients are not touched";
  }
}

TEST_F(CheckpointTest, PutParamsAgainReplacesTheWholeList) {
  FakeNet three({{2, 2}, {2, 1}, {1, 2}}, 1.0f);
  FakeNet two({{3, 3}, {3, 1}}, 2.0f);
  Checkpoint c;
  c.putParams("q", three.params());
  c.putParams("q", two.params());
  EXPECT_FALSE(c.has("q.2"));
  FakeNet target({{3, 3}, {3, 1}}, 0.0f);
  c.getParams("q", target.params());
  EXPECT_EQ(target.values[0], two.values[0]);
}

TEST_F(CheckpointTest, GetParamsMismatchThrowsAndLeavesTheModelUntouched) {
  FakeNet saved({{200, 47}, {200, 1}, {300, 47}, {300, 1}}, 1.0f);
  Checkpoint c;
  c.putParams("encoder", saved.params());
  c.putText("other.1", "x");
  const std::string path = file("x.ckpt");
  c.save(path);
  const Checkpoint l = Checkpoint::load(path);

  // Only the last shape differs: the first three would fit, yet nothing is copied.
  FakeNet wrong_shape({{200, 47}, {200, 1}, {300, 47}, {301, 1}}, 7.0f);
  try {
    l.getParams("encoder", wrong_shape.params());
    FAIL() << "accepted a wrong shape";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(
        e.what(),
        ("checkpoint '" + path + "': encoder.3 has shape 300x1, model expects 301x1").c_str());
  }
  for (const auto& v : wrong_shape.values) EXPECT_TRUE((v.array() == 7.0f).all());

  FakeNet transposed({{200, 47}, {200, 1}, {47, 300}, {300, 1}}, 7.0f);
  EXPECT_THROW(l.getParams("encoder", transposed.params()), std::runtime_error);
  for (const auto& v : transposed.values) EXPECT_TRUE((v.array() == 7.0f).all());

  FakeNet fewer({{200, 47}, {200, 1}, {300, 47}}, 7.0f);
  try {
    l.getParams("encoder", fewer.params());
    FAIL() << "accepted a shorter list";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'encoder' has 4 parameter tensors, model expects 3"),
              std::string::npos)
        << e.what();
  }
  for (const auto& v : fewer.values) EXPECT_TRUE((v.array() == 7.0f).all());

  FakeNet more({{200, 47}, {200, 1}, {300, 47}, {300, 1}, {1, 1}}, 7.0f);
  EXPECT_THROW(l.getParams("encoder", more.params()), std::runtime_error);
  for (const auto& v : more.values) EXPECT_TRUE((v.array() == 7.0f).all());

  FakeNet missing_prefix({{1, 1}}, 7.0f);
  EXPECT_THROW(l.getParams("decoder", missing_prefix.params()), std::runtime_error);
  FakeNet wrong_type({{1, 1}, {1, 1}}, 7.0f);
  Checkpoint t;
  t.putFloats("other.0", Eigen::MatrixXf::Zero(1, 1));
  t.putText("other.1", "x");
  try {
    t.getParams("other", wrong_type.params());
    FAIL() << "accepted a text section as a parameter";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("other.1 is text, not floats"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE((wrong_type.values[0].array() == 7.0f).all());
}

TEST_F(CheckpointTest, MissingOrMistypedSectionsNameTheSection) {
  const std::string path = file("small.ckpt");
  smallCheckpoint().save(path);
  const Checkpoint l = Checkpoint::load(path);
  auto expectError = [&](auto&& call, const std::string& mentions) {
    try {
      call();
      ADD_FAILURE() << "no error for " << mentions;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expectError([&] { l.text("nope"); }, "no section 'nope'");
  expectError([&] { l.integer("config"); }, "section 'config' is text, not int");
  expectError([&] { l.real("step"); }, "section 'step' is int, not double");
  expectError([&] { l.floats("rng"); }, "section 'rng' is bytes, not floats");
  expectError([&] { l.bytes("w"); }, "section 'w' is floats, not bytes");
  expectError([&] { l.text("alpha"); }, "section 'alpha' is double, not text");
  expectError([&] { l.type("nope"); }, "no section 'nope'");
}

TEST_F(CheckpointTest, BadPutsAreRejected) {
  Checkpoint c;
  EXPECT_THROW(c.putInt("", 1), std::invalid_argument);
  EXPECT_THROW(c.putFloats("m", nullptr, -1, 2), std::invalid_argument);
  EXPECT_THROW(c.putFloats("m", nullptr, 2, 2), std::invalid_argument);
  EXPECT_THROW(c.putBytes("b", nullptr, 3), std::invalid_argument);
  EXPECT_TRUE(c.names().empty());
}

TEST_F(CheckpointTest, PutReplacesAndFilesAreReproducible) {
  Checkpoint a;
  a.putInt("z", 1);
  a.putText("a", "old");
  a.putText("a", "new");
  Checkpoint b;
  b.putText("a", "new");
  b.putInt("z", 1);
  EXPECT_EQ(a.text("a"), "new");
  a.save(file("a.ckpt"));
  b.save(file("b.ckpt"));
  EXPECT_EQ(readBytes(file("a.ckpt")), readBytes(file("b.ckpt")));
}

// ---------------------------------------------------------------- layout

TEST_F(CheckpointTest, FileLayoutIsAsDocumented) {
  Checkpoint c;
  c.putInt("n", -2);
  Eigen::MatrixXf m(2, 2);
  m << 1, 2, 3, 4;  // column-major on disk: 1 3 2 4
  c.putFloats("w", m);
  const std::string path = file("layout.ckpt");
  c.save(path);

  Bytes want = header(2);
  section(want, "n", 2, 0, 0, 8, {0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF});
  section(want, "w", 4, 2, 2, 16,
          {0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x40, 0x40, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x80,
           0x40});
  want = seal(want);
  ASSERT_EQ(want.size(), 24u + (4 + 1 + 25 + 8) + (4 + 1 + 25 + 16) + 4);
  EXPECT_EQ(readBytes(path), want);
  EXPECT_EQ(want[20], 2) << "section count";
  EXPECT_EQ(want[12], want.size()) << "total length";
}

// ---------------------------------------------------------------- damaged files

TEST_F(CheckpointTest, TruncationAtEveryLengthIsReportedAsTruncation) {
  const std::string good = file("good.ckpt");
  smallCheckpoint().save(good);
  const Bytes bytes = readBytes(good);
  ASSERT_GT(bytes.size(), 100u);
  const std::string cut = file("cut.ckpt");
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    writeBytes(cut, bytes, n);
    SCOPED_TRACE("length " + std::to_string(n));
    const std::string what = expectLoadError(cut, "truncated");
    if (n >= 20) {
      EXPECT_NE(what.find("truncated (expected " + std::to_string(bytes.size()) +
                          " bytes, file has " + std::to_string(n) + ")"),
                std::string::npos)
          << what;
    }
  }
  EXPECT_NO_THROW(Checkpoint::load(good));
}

TEST_F(CheckpointTest, EverySingleByteChangeIsDetected) {
  const std::string good = file("good.ckpt");
  smallCheckpoint().save(good);
  const Bytes bytes = readBytes(good);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (const int mask : {0x01, 0x80, 0xFF}) {
      Bytes bad = bytes;
      bad[i] = static_cast<uint8_t>(bad[i] ^ mask);
      SCOPED_TRACE("byte " + std::to_string(i) + " ^ " + std::to_string(mask));
      // Each header field has its own message; everything after it is caught by the CRC.
      if (i < 8) {
        expectLoadError(bad, "not a cemrl checkpoint (bad magic)");
      } else if (i < 12) {
        expectLoadError(bad, "unsupported format version");
      } else if (i < 20) {
        const std::string what = expectLoadError(bad, "bytes");
        EXPECT_TRUE(what.find("truncated") != std::string::npos ||
                    what.find("trailing data") != std::string::npos)
            << what;
      } else {
        expectLoadError(bad, "checksum mismatch (corrupted)");
      }
    }
  }
}

TEST_F(CheckpointTest, BadMagicAndVersionGiveTheirMessages) {
  expectLoadError(Bytes{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '!', '\n'},
                  "not a cemrl checkpoint (bad magic)");
  expectLoadError(Bytes{'C', 'E', 'M'}, "truncated");
  expectLoadError(Bytes{'C', 'E', 'X'}, "bad magic");
  expectLoadError(seal(header(0, 2)), "unsupported format version 2 (this build reads 1)");
  expectLoadError(seal(header(0, 0)), "unsupported format version 0 (this build reads 1)");
  EXPECT_NO_THROW(
      Checkpoint::load((writeBytes(file("empty.ckpt"), seal(header(0))), file("empty.ckpt"))));
}

TEST_F(CheckpointTest, MalformedSectionsBehindAValidChecksumAreRejected) {
  const Bytes eight(8, 0);
  auto one = [](const std::string& name, uint8_t tag, uint64_t rows, uint64_t cols, uint64_t len,
                const Bytes& payload) {
    Bytes b = header(1);
    section(b, name, tag, rows, cols, len, payload);
    return seal(b);
  };
  // Huge lengths must be compared with the file size, not allocated (bad_alloc would
  // not be a runtime_error and fail expectLoadError).
  expectLoadError(one("a", 5, 0, 0, uint64_t{1} << 62, {}),
                  "section 'a' payload of 4611686018427387904 bytes runs past the end");
  expectLoadError(one("a", 5, 0, 0, std::numeric_limits<uint64_t>::max(), {}), "runs past the end");
  {
    Bytes b = header(1);
    putU32(b, 0xFFFFFFFFu);
    b.push_back('a');
    expectLoadError(seal(b), "name length 4294967295 runs past the end");
  }
  expectLoadError(seal(header(1000000)), "section 0 of 1000000 runs past the end");
  {
    Bytes b = header(1);
    putU32(b, 1);
    b.push_back('a');
    b.push_back(5);  // tag, then nothing
    expectLoadError(seal(b), "section 'a' header runs past the end");
  }
  expectLoadError(one("a", 0, 0, 0, 0, {}), "section 'a' has unknown type tag 0");
  expectLoadError(one("a", 9, 0, 0, 0, {}), "section 'a' has unknown type tag 9");
  expectLoadError(one("", 5, 0, 0, 0, {}), "empty name");
  expectLoadError(one("w", 4, 2, 3, 20, Bytes(20, 0)),
                  "float section 'w' of shape 2x3 has a 20-byte payload");
  expectLoadError(one("w", 4, uint64_t{1} << 40, uint64_t{1} << 40, 0, {}), "float section 'w'");
  expectLoadError(one("w", 4, uint64_t{1} << 63, 0, 0, {}), "float section 'w'");
  expectLoadError(one("i", 2, 0, 0, 4, Bytes(4, 0)),
                  "section 'i' (int) has a 4-byte payload, expected 8");
  expectLoadError(one("d", 3, 0, 0, 9, Bytes(9, 0)), "(double) has a 9-byte payload");
  expectLoadError(one("t", 1, 1, 3, 3, Bytes(3, 'x')),
                  "section 't' (text) has shape 1x3, expected 0x0");
  {
    Bytes b = header(2);
    section(b, "a", 2, 0, 0, 8, eight);
    section(b, "a", 2, 0, 0, 8, eight);
    expectLoadError(seal(b), "duplicate section 'a'");
  }
  {
    Bytes b = header(1);
    section(b, "a", 2, 0, 0, 8, eight);
    b.push_back(0);
    expectLoadError(seal(b), "1 unexpected bytes after the last of 1 sections");
  }
  {
    Bytes b = seal(header(0));
    b.push_back(0);
    expectLoadError(b, "trailing data");
  }
  {
    Bytes b = header(0);
    for (int i = 0; i < 8; ++i) b[12 + i] = 0;
    b[12] = 24;  // consistent with the file, but no room for the CRC
    expectLoadError(b, "corrupted header");
  }
  // The same well-formed file is accepted, so the rejections above are about the damage.
  EXPECT_NO_THROW(Checkpoint::load(
      (writeBytes(file("ok.ckpt"), one("a", 2, 0, 0, 8, eight)), file("ok.ckpt"))));
}

TEST_F(CheckpointTest, UnreadablePathsAreReported) {
  expectLoadError(file("does_not_exist.ckpt"), "cannot open");
  fs::create_directory(file("a_dir"));
  expectLoadError(file("a_dir"), "not a regular file");
}

// ---------------------------------------------------------------- atomic save

TEST_F(CheckpointTest, SaveLeavesNoTemporaryFile) {
  const std::string path = file("model.ckpt");
  smallCheckpoint().save(path);
  EXPECT_EQ(listDir(dir_), std::vector<std::string>{"model.ckpt"});
  smallCheckpoint().save(path);
  EXPECT_EQ(listDir(dir_), std::vector<std::string>{"model.ckpt"});
  EXPECT_EQ(Checkpoint::load(path).integer("step"), 1234);
}

TEST_F(CheckpointTest, SaveIntoAMissingDirectoryThrowsAndLeavesNothing) {
  const std::string path = file("missing/model.ckpt");
  try {
    smallCheckpoint().save(path);
    FAIL() << "saved into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot save checkpoint '" + path + "'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(file("missing")));
  EXPECT_TRUE(listDir(dir_).empty());
}

TEST_F(CheckpointTest, OverwritingReplacesTheWholeFile) {
  const std::string path = file("model.ckpt");
  Checkpoint big;
  big.putFloats("weights", counting(1000, 10, 0.0f));
  big.putText("config", "big");
  big.save(path);
  const auto big_size = fs::file_size(path);

  Checkpoint small;
  small.putText("config", "small");
  small.save(path);
  small.save(file("reference.ckpt"));
  EXPECT_LT(fs::file_size(path), big_size);
  EXPECT_EQ(readBytes(path), readBytes(file("reference.ckpt")));
  const Checkpoint l = Checkpoint::load(path);
  EXPECT_EQ(l.text("config"), "small");
  EXPECT_FALSE(l.has("weights"));
}

TEST_F(CheckpointTest, FailedWriteRemovesTheTemporaryAndKeepsTheOldFile) {
  const std::string path = file("model.ckpt");
  smallCheckpoint().save(path);
  const Bytes before = readBytes(path);
  Checkpoint big;
  big.putFloats("weights", counting(1000, 100, 0.0f));  // 400 kB

  // Make the disk "full" for this process: writes past 64 kB fail with EFBIG.
  rlimit old_limit{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  rlimit small_limit = old_limit;
  small_limit.rlim_cur = 64 * 1024;
  const auto old_handler = signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small_limit), 0);
  std::string error;
  try {
    big.save(path);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old_limit);  // before any test output can grow a log file
  signal(SIGXFSZ, old_handler);

  EXPECT_NE(error.find("write failed"), std::string::npos) << "error: '" << error << "'";
  EXPECT_EQ(listDir(dir_), std::vector<std::string>{"model.ckpt"});
  EXPECT_EQ(readBytes(path), before);
  EXPECT_EQ(Checkpoint::load(path).integer("step"), 1234);
}

TEST_F(CheckpointTest, FailedRenameRemovesTheTemporary) {
  // rename() cannot replace a non-empty directory.
  const std::string path = file("occupied");
  fs::create_directory(path);
  writeBytes(path + "/keep", Bytes{1, 2, 3});
  try {
    smallCheckpoint().save(path);
    FAIL() << "saved over a directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot rename"), std::string::npos) << e.what();
  }
  EXPECT_EQ(listDir(dir_), std::vector<std::string>{"occupied"});
  EXPECT_EQ(readBytes(path + "/keep"), (Bytes{1, 2, 3}));
}

}  // namespace
}  // namespace cemrl
