#pragma once

// Helpers shared by the libFuzzer targets in test/fuzz/ (built by scripts/fuzz.sh).
// A target must return normally on any input: a documented exception is a clean refusal;
// a crash, a sanitizer report, a leak, an undocumented exception or a broken invariant
// (FUZZ_CHECK) is a finding.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cemrl/io/crc32.h"

namespace fuzz {

// Aborts (a crash libFuzzer records) when an invariant of the code under test is broken.
#define FUZZ_CHECK(cond)                                                                   \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "FUZZ_CHECK failed: %s at %s:%d\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)

// A per-process scratch file, on tmpfs where there is one (Checkpoint::save fsyncs).
inline std::string scratchPath(const char* name) {
  const char* base = std::getenv("FUZZ_SCRATCH");
  std::string dir = base ? base : (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
  return dir + "/cemrl_fuzz_" + std::to_string(getpid()) + "_" + name;
}

inline void writeFile(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  FUZZ_CHECK(f != nullptr);
  if (size > 0) FUZZ_CHECK(std::fwrite(data, 1, size, f) == size);
  FUZZ_CHECK(std::fclose(f) == 0);
}

inline void putU32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

inline void putU64(std::vector<uint8_t>& b, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

// Makes a checkpoint image pass the container checks that guard against accidents
// (magic, version, total length, CRC), so that the fuzzer reaches the section parser and
// the readers behind it, as a crafted file would. Keeps the body as it is.
inline std::vector<uint8_t> sealCheckpoint(const uint8_t* data, size_t size) {
  static const char kMagic[8] = {'C', 'E', 'M', 'R', 'L', 'C', 'K', 'P'};
  std::vector<uint8_t> b(data, data + size);
  if (b.size() < 24) b.resize(24, 0);
  std::memcpy(b.data(), kMagic, 8);
  putU32(b, 8, 1);
  b.resize(b.size() + 4);
  putU64(b, 12, b.size());
  putU32(b, b.size() - 4, cemrl::crc32(b.data(), b.size() - 4));
  return b;
}

}  // namespace fuzz
