#pragma once

// Checkpoint: a versioned binary container of named, typed sections (networks, optimiser
// state, normaliser statistics, the YAML config, RNG state, an optional replay-buffer
// snapshot), written atomically and verified on load.
//
// File format, version 1. All integers are unsigned little-endian, whatever the host.
//
//   offset  size  field
//   0       8     magic, the ASCII bytes "CEMRLCKP"
//   8       4     u32 format version (1)
//   12      8     u64 total file length in bytes, CRC included (so that a cut-off file
//                 is reported as truncated rather than as corrupted)
//   20      4     u32 section count
//   24      ...   the sections, one after the other, sorted by name:
//                   4  u32 name length n (1 or more)
//                   n  name bytes (UTF-8, no terminator)
//                   1  u8 type tag (see Checkpoint::Type)
//                   8  u64 rows  (0 for non-tensor types)
//                   8  u64 cols  (0 for non-tensor types)
//                   8  u64 payload length p in bytes
//                   p  payload:
//                        Text    (1): the text bytes, no terminator
//                        Int     (2): p == 8, two's-complement int64
//                        Double  (3): p == 8, IEEE-754 binary64 bit pattern
//                        Floats  (4): p == rows * cols * 4, IEEE-754 binary32 values
//                                     in column-major order (Eigen's default layout)
//                        Bytes   (5): opaque bytes
//   L-4     4     u32 CRC-32 (IEEE 802.3, as zlib.crc32) of bytes [0, L-4)
//
// A reader checks, in this order: magic, version, that the file is as long as the header
// says, the CRC, then every section's bounds, tag, shape and uniqueness, and that the
// last section ends exactly at the CRC. Lengths are checked against the bytes left in
// the file before anything is allocated, so a corrupted length cannot trigger a huge
// allocation. A change to the layout must bump kFormatVersion.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cemrl/nn/param.h"

namespace cemrl {

class Checkpoint {
 public:
  static constexpr uint32_t kFormatVersion = 1;

  // Type tags as stored in the file; never renumber.
  enum class Type : uint8_t { Text = 1, Int = 2, Double = 3, Floats = 4, Bytes = 5 };

  // "text", "int", ... for messages.
  static const char* typeName(Type type);

  // Putting a name that already exists replaces that section. Names must be non-empty.
  // Throws std::invalid_argument on an empty name or a negative shape.
  void putText(const std::string& name, std::string value);
  void putInt(const std::string& name, int64_t value);
  void putDouble(const std::string& name, double value);
  // `data` holds rows * cols floats in column-major order.
  void putFloats(const std::string& name, const float* data, Eigen::Index rows, Eigen::Index cols);
  // Matrices, vectors (stored as n x 1) and blocks.
  void putFloats(const std::string& name, const Eigen::Ref<const Eigen::MatrixXf>& value);
  void putBytes(const std::string& name, std::vector<uint8_t> value);
  void putBytes(const std::string& name, const void* data, std::size_t size);
  // Stores params[i]'s values (not gradients) as section "<prefix>.<i>" with its shape.
  void putParams(const std::string& prefix, const nn::ParamList<float>& params);

  // Getters throw std::runtime_error naming the checkpoint and the section when the
  // section is missing or has another type.
  bool has(const std::string& name) const;
  Type type(const std::string& name) const;
  std::vector<std::string> names() const;  // sorted
  std::string text(const std::string& name) const;
  int64_t integer(const std::string& name) const;
  double real(const std::string& name) const;
  Eigen::MatrixXf floats(const std::string& name) const;
  const std::vector<uint8_t>& bytes(const std::string& name) const;
  // Copies "<prefix>.0" ... into the given parameters. All-or-nothing: the count of
  // "<prefix>.<i>" sections and every shape are checked before anything is copied, so a
  // mismatch (e.g. a checkpoint of another network size) leaves the model untouched.
  void getParams(const std::string& prefix, const nn::ParamList<float>& into) const;

  // Atomic: writes "<path>.tmp.<pid>" in the same directory, fsyncs it and renames it
  // over `path`, so a reader sees the old file or the new one, never a partial one. On
  // any failure the temporary file is removed, `path` is left as it was, and
  // std::runtime_error says why. Concurrent saves to one path from one process must be
  // serialised by the caller (they share the temporary name).
  void save(const std::string& path) const;
  // Throws std::runtime_error "checkpoint '<path>': <reason>" on a file that cannot be
  // read or fails any check listed above. Needs memory for about twice the file size.
  static Checkpoint load(const std::string& path);

  // Removes the temporary files "<path>.tmp.<pid>" that save() left behind when the
  // process that wrote them died before the rename (kill -9, power loss): those whose pid
  // is not a live process on this host, and this process's own (call it before, not
  // during, this process's saves to `path`). A live writer's temporary is kept, so that
  // it may run next to other processes saving to the same path. Only regular files with
  // exactly that name are touched; `path` itself never. Best effort: returns how many
  // were removed, ignores a missing or unreadable directory. (A writer in another pid
  // namespace sharing the directory looks dead; its save then fails cleanly, with the
  // old file intact.)
  static std::size_t removeStaleTemporaries(const std::string& path);

  // Where this checkpoint was loaded from ("" if built in memory); used in messages.
  const std::string& source() const { return source_; }

 private:
  struct Section {
    Type type = Type::Bytes;
    uint64_t rows = 0;
    uint64_t cols = 0;
    std::vector<uint8_t> payload;  // exactly as stored in the file
  };

  // Validates and decodes a whole file image; `path` is for messages only.
  static Checkpoint parse(const std::vector<uint8_t>& file, const std::string& path);
  void put(const std::string& name, Section section);
  const Section& get(const std::string& name, Type expected) const;
  std::string where() const;  // "checkpoint 'path'" for messages

  std::map<std::string, Section> sections_;  // sorted, so files are reproducible
  std::string source_;
};

}  // namespace cemrl
