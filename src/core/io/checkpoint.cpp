#include "cemrl/io/checkpoint.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "cemrl/io/crc32.h"

namespace cemrl {
namespace {

constexpr char kMagic[8] = {'C', 'E', 'M', 'R', 'L', 'C', 'K', 'P'};
constexpr std::size_t kHeaderSize = 8 + 4 + 8 + 4;  // magic, version, length, count
constexpr std::size_t kCrcSize = 4;
constexpr std::size_t kSectionFixedSize = 1 + 8 + 8 + 8;  // tag, rows, cols, length

// The payload bytes are little-endian on disk; on a little-endian host they are also the
// in-memory bytes, which lets floats be copied in bulk.
constexpr bool kLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

void appendU32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

void appendU64(std::vector<uint8_t>& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

uint32_t readU32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}

uint64_t readU64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

std::vector<uint8_t> encodeU64(uint64_t v) {
  std::vector<uint8_t> out;
  out.reserve(8);
  appendU64(out, v);
  return out;
}

void encodeFloats(const float* src, std::size_t n, uint8_t* dst) {
  if (kLittleEndian) {
    if (n > 0) std::memcpy(dst, src, n * sizeof(float));
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    uint32_t bits;
    std::memcpy(&bits, &src[i], 4);
    for (int b = 0; b < 4; ++b) dst[4 * i + b] = static_cast<uint8_t>(bits >> (8 * b));
  }
}

void decodeFloats(const uint8_t* src, std::size_t n, float* dst) {
  if (kLittleEndian) {
    if (n > 0) std::memcpy(dst, src, n * sizeof(float));
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const uint32_t bits = readU32(src + 4 * i);
    std::memcpy(&dst[i], &bits, 4);
  }
}

std::string shapeText(uint64_t rows, uint64_t cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

void checkName(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("checkpoint: section name must not be empty");
  if (name.size() > std::numeric_limits<uint32_t>::max()) {
    throw std::invalid_argument("checkpoint: section name too long");
  }
}

// "<prefix>.<i>" with i written without leading zeros, as putParams writes it.
bool isParamName(const std::string& name, const std::string& dotted_prefix) {
  if (name.size() <= dotted_prefix.size() ||
      name.compare(0, dotted_prefix.size(), dotted_prefix) != 0) {
    return false;
  }
  const std::string index = name.substr(dotted_prefix.size());
  if (index.size() > 1 && index[0] == '0') return false;
  return std::all_of(index.begin(), index.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string errnoText() { return std::strerror(errno); }

// write() may write less than asked (signals, pipes, huge sizes); loop until done.
void writeAll(int fd, const uint8_t* data, std::size_t size) {
  while (size > 0) {
    const std::size_t chunk = std::min<std::size_t>(size, std::size_t{1} << 30);
    const ssize_t n = ::write(fd, data, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("write failed: " + errnoText());
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

std::vector<uint8_t> readFile(const std::string& path) {
  const std::string where = "checkpoint '" + path + "': ";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(where + "cannot open: " + errnoText());
  std::vector<uint8_t> data;
  try {
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw std::runtime_error(where + "cannot stat: " + errnoText());
    if (!S_ISREG(st.st_mode)) throw std::runtime_error(where + "not a regular file");
    // Sized by the file that exists, never by a length read from inside it.
    data.resize(static_cast<std::size_t>(st.st_size));
    std::size_t got = 0;
    while (got < data.size()) {
      const ssize_t n = ::read(fd, data.data() + got, data.size() - got);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(where + "read failed: " + errnoText());
      }
      if (n == 0) break;  // shrank while reading: the parser reports the truncation
      got += static_cast<std::size_t>(n);
    }
    data.resize(got);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return data;
}

// Makes the rename itself durable; a failure here cannot undo the already visible
// rename, so it is not reported.
void syncDirectoryOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string dir =
      slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

const char* Checkpoint::typeName(Type type) {
  switch (type) {
    case Checkpoint::Type::Text:
      return "text";
    case Checkpoint::Type::Int:
      return "int";
    case Checkpoint::Type::Double:
      return "double";
    case Checkpoint::Type::Floats:
      return "floats";
    case Checkpoint::Type::Bytes:
      return "bytes";
  }
  return "unknown";
}

// ---------------------------------------------------------------- put

void Checkpoint::put(const std::string& name, Section section) {
  checkName(name);
  sections_[name] = std::move(section);
}

void Checkpoint::putText(const std::string& name, std::string value) {
  Section s;
  s.type = Type::Text;
  s.payload.assign(value.begin(), value.end());
  put(name, std::move(s));
}

void Checkpoint::putInt(const std::string& name, int64_t value) {
  Section s;
  s.type = Type::Int;
  uint64_t bits;
  std::memcpy(&bits, &value, 8);  // two's complement, without signed-shift questions
  s.payload = encodeU64(bits);
  put(name, std::move(s));
}

void Checkpoint::putDouble(const std::string& name, double value) {
  Section s;
  s.type = Type::Double;
  uint64_t bits;
  std::memcpy(&bits, &value, 8);
  s.payload = encodeU64(bits);
  put(name, std::move(s));
}

void Checkpoint::putFloats(const std::string& name, const float* data, Eigen::Index rows,
                           Eigen::Index cols) {
  if (rows < 0 || cols < 0) {
    throw std::invalid_argument("checkpoint: section '" + name + "' has negative shape");
  }
  const auto n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (n > 0 && data == nullptr) {
    throw std::invalid_argument("checkpoint: section '" + name + "' has no data");
  }
  Section s;
  s.type = Type::Floats;
  s.rows = static_cast<uint64_t>(rows);
  s.cols = static_cast<uint64_t>(cols);
  s.payload.resize(n * 4);
  encodeFloats(data, n, s.payload.data());
  put(name, std::move(s));
}

void Checkpoint::putFloats(const std::string& name,
                           const Eigen::Ref<const Eigen::MatrixXf>& value) {
  Section s;
  s.type = Type::Floats;
  s.rows = static_cast<uint64_t>(value.rows());
  s.cols = static_cast<uint64_t>(value.cols());
  const auto rows = static_cast<std::size_t>(value.rows());
  s.payload.resize(rows * static_cast<std::size_t>(value.cols()) * 4);
  // A block of a bigger matrix has an outer stride, but each column is contiguous.
  for (Eigen::Index j = 0; j < value.cols(); ++j) {
    encodeFloats(value.col(j).data(), rows,
                 s.payload.data() + static_cast<std::size_t>(j) * rows * 4);
  }
  put(name, std::move(s));
}

void Checkpoint::putBytes(const std::string& name, std::vector<uint8_t> value) {
  Section s;
  s.type = Type::Bytes;
  s.payload = std::move(value);
  put(name, std::move(s));
}

void Checkpoint::putBytes(const std::string& name, const void* data, std::size_t size) {
  if (size > 0 && data == nullptr) {
    throw std::invalid_argument("checkpoint: section '" + name + "' has no data");
  }
  const auto* p = static_cast<const uint8_t*>(data);
  putBytes(name, size > 0 ? std::vector<uint8_t>(p, p + size) : std::vector<uint8_t>());
}

void Checkpoint::putParams(const std::string& prefix, const nn::ParamList<float>& params) {
  // Drop an older, possibly longer list under this prefix so getParams' count stays right.
  const std::string dotted = prefix + ".";
  for (auto it = sections_.lower_bound(dotted); it != sections_.end();) {
    if (it->first.compare(0, dotted.size(), dotted) != 0) break;
    it = isParamName(it->first, dotted) ? sections_.erase(it) : std::next(it);
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    putFloats(dotted + std::to_string(i), params[i].value, params[i].rows, params[i].cols);
  }
}

// ---------------------------------------------------------------- get

std::string Checkpoint::where() const {
  return source_.empty() ? "checkpoint" : "checkpoint '" + source_ + "'";
}

const Checkpoint::Section& Checkpoint::get(const std::string& name, Type expected) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) throw std::runtime_error(where() + ": no section '" + name + "'");
  if (it->second.type != expected) {
    throw std::runtime_error(where() + ": section '" + name + "' is " + typeName(it->second.type) +
                             ", not " + typeName(expected));
  }
  return it->second;
}

bool Checkpoint::has(const std::string& name) const { return sections_.count(name) > 0; }

Checkpoint::Type Checkpoint::type(const std::string& name) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) throw std::runtime_error(where() + ": no section '" + name + "'");
  return it->second.type;
}

std::vector<std::string> Checkpoint::names() const {
  std::vector<std::string> out;
  out.reserve(sections_.size());
  for (const auto& item : sections_) out.push_back(item.first);
  return out;
}

std::string Checkpoint::text(const std::string& name) const {
  const Section& s = get(name, Type::Text);
  return std::string(s.payload.begin(), s.payload.end());
}

int64_t Checkpoint::integer(const std::string& name) const {
  const uint64_t bits = readU64(get(name, Type::Int).payload.data());
  int64_t value;
  std::memcpy(&value, &bits, 8);
  return value;
}

double Checkpoint::real(const std::string& name) const {
  const uint64_t bits = readU64(get(name, Type::Double).payload.data());
  double value;
  std::memcpy(&value, &bits, 8);
  return value;
}

Eigen::MatrixXf Checkpoint::floats(const std::string& name) const {
  const Section& s = get(name, Type::Floats);
  Eigen::MatrixXf m(static_cast<Eigen::Index>(s.rows), static_cast<Eigen::Index>(s.cols));
  decodeFloats(s.payload.data(), static_cast<std::size_t>(m.size()), m.data());
  return m;
}

const std::vector<uint8_t>& Checkpoint::bytes(const std::string& name) const {
  return get(name, Type::Bytes).payload;
}

void Checkpoint::getParams(const std::string& prefix, const nn::ParamList<float>& into) const {
  const std::string dotted = prefix + ".";
  std::size_t stored = 0;
  for (auto it = sections_.lower_bound(dotted); it != sections_.end(); ++it) {
    if (it->first.compare(0, dotted.size(), dotted) != 0) break;
    if (isParamName(it->first, dotted)) ++stored;
  }
  if (stored != into.size()) {
    throw std::runtime_error(where() + ": '" + prefix + "' has " + std::to_string(stored) +
                             " parameter tensors, model expects " + std::to_string(into.size()));
  }
  // Every check first, so that a mismatch leaves the model exactly as it was.
  std::vector<const Section*> found;
  found.reserve(into.size());
  for (std::size_t i = 0; i < into.size(); ++i) {
    const std::string name = dotted + std::to_string(i);
    const auto it = sections_.find(name);
    if (it == sections_.end()) throw std::runtime_error(where() + ": " + name + " is missing");
    const Section& s = it->second;
    if (s.type != Type::Floats) {
      throw std::runtime_error(where() + ": " + name + " is " + typeName(s.type) + ", not floats");
    }
    const auto rows = static_cast<uint64_t>(into[i].rows);
    const auto cols = static_cast<uint64_t>(into[i].cols);
    if (s.rows != rows || s.cols != cols) {
      throw std::runtime_error(where() + ": " + name + " has shape " + shapeText(s.rows, s.cols) +
                               ", model expects " + shapeText(rows, cols));
    }
    found.push_back(&s);
  }
  for (std::size_t i = 0; i < into.size(); ++i) {
    decodeFloats(found[i]->payload.data(), static_cast<std::size_t>(into[i].size()), into[i].value);
  }
}

// ---------------------------------------------------------------- save

void Checkpoint::save(const std::string& path) const {
  const std::string fail = "cannot save checkpoint '" + path + "': ";
  if (sections_.size() > std::numeric_limits<uint32_t>::max()) {
    throw std::runtime_error(fail + "too many sections");
  }
  uint64_t total = kHeaderSize + kCrcSize;
  for (const auto& [name, s] : sections_)
    total += 4 + name.size() + kSectionFixedSize + s.payload.size();

  // Same directory as the target, so rename() is atomic (never crosses file systems).
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  // O_TRUNC rather than O_EXCL: a leftover from a crashed run with the same pid (common
  // in containers) must not block every later save. O_NOFOLLOW: never write via a link.
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) {
    throw std::runtime_error(fail + "cannot create temporary file '" + tmp + "': " + errnoText());
  }
  try {
    // Streamed piece by piece: a large replay-buffer snapshot is not copied again here.
    uint32_t crc = 0;
    auto emit = [&](const uint8_t* data, std::size_t size) {
      crc = crc32(data, size, crc);
      writeAll(fd, data, size);
    };
    std::vector<uint8_t> head(kMagic, kMagic + 8);
    appendU32(head, kFormatVersion);
    appendU64(head, total);
    appendU32(head, static_cast<uint32_t>(sections_.size()));
    emit(head.data(), head.size());
    for (const auto& [name, s] : sections_) {
      head.clear();
      appendU32(head, static_cast<uint32_t>(name.size()));
      head.insert(head.end(), name.begin(), name.end());
      head.push_back(static_cast<uint8_t>(s.type));
      appendU64(head, s.rows);
      appendU64(head, s.cols);
      appendU64(head, s.payload.size());
      emit(head.data(), head.size());
      emit(s.payload.data(), s.payload.size());
    }
    head.clear();
    appendU32(head, crc);
    writeAll(fd, head.data(), head.size());
    // Data on disk before the rename makes it visible; otherwise a crash could leave
    // a renamed but empty file in place of the old good one.
    if (::fsync(fd) != 0) throw std::runtime_error("fsync failed: " + errnoText());
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0) throw std::runtime_error("close failed: " + errnoText());
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      throw std::runtime_error("cannot rename '" + tmp + "' over it: " + errnoText());
    }
  } catch (const std::exception& e) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error(fail + e.what());
  }
  syncDirectoryOf(path);
}

// ---------------------------------------------------------------- stale temporaries

std::size_t Checkpoint::removeStaleTemporaries(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string dir =
      slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const std::string prefix = (slash == std::string::npos ? path : path.substr(slash + 1)) + ".tmp.";
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return 0;
  std::vector<std::string> stale;
  while (const dirent* entry = ::readdir(d)) {
    const std::string name = entry->d_name;
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    // save() writes the pid in decimal, without sign or leading zeros.
    if (digits.size() > 9 || digits[0] == '0' ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      continue;
    }
    const auto pid = static_cast<pid_t>(std::stol(digits));
    // kill(pid, 0): 0 or EPERM means a process with that pid exists.
    if (pid != ::getpid() && (::kill(pid, 0) == 0 || errno == EPERM)) continue;
    stale.push_back(name);
  }
  ::closedir(d);
  std::size_t removed = 0;
  for (const std::string& name : stale) {
    const std::string file = (dir == "/" ? "" : dir) + "/" + name;
    struct stat st {};
    if (::lstat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (::unlink(file.c_str()) == 0) ++removed;
  }
  return removed;
}

// ---------------------------------------------------------------- load

Checkpoint Checkpoint::load(const std::string& path) { return parse(readFile(path), path); }

Checkpoint Checkpoint::parse(const std::vector<uint8_t>& file, const std::string& path) {
  const std::string where = "checkpoint '" + path + "': ";
  auto fail = [&](const std::string& why) { throw std::runtime_error(where + why); };
  const std::size_t m = file.size();
  const uint8_t* d = file.data();

  // Header. A file cut inside the magic still counts as a (truncated) checkpoint if what
  // is left matches, so that every truncation is reported as one.
  if (m > 0 && std::memcmp(d, kMagic, std::min<std::size_t>(m, 8)) != 0) {
    fail("not a cemrl checkpoint (bad magic)");
  }
  if (m >= 12) {
    const uint32_t version = readU32(d + 8);
    if (version != kFormatVersion) {
      fail("unsupported format version " + std::to_string(version) + " (this build reads " +
           std::to_string(kFormatVersion) + ")");
    }
  }
  // From 20 bytes on the length field is there, so the message can say how much is missing.
  const uint64_t total = m >= 20 ? readU64(d + 12) : 0;
  if (total > m) {
    fail("truncated (expected " + std::to_string(total) + " bytes, file has " + std::to_string(m) +
         ")");
  }
  if (m < kHeaderSize) {
    fail("truncated (file has " + std::to_string(m) + " bytes, less than the " +
         std::to_string(kHeaderSize) + "-byte header)");
  }
  if (total < m) {
    fail("header says " + std::to_string(total) + " bytes but file has " + std::to_string(m) +
         " (trailing data or corrupted header)");
  }
  if (m < kHeaderSize + kCrcSize) {
    fail("corrupted header (length " + std::to_string(m) + " is below the minimum " +
         std::to_string(kHeaderSize + kCrcSize) + ")");
  }
  const std::size_t end = m - kCrcSize;
  if (crc32(d, end) != readU32(d + end)) fail("checksum mismatch (corrupted)");

  // Sections. The CRC matched, so a failure below is a writer bug or a crafted file, but
  // every length is still checked against the bytes left before it is used.
  Checkpoint c;
  c.source_ = path;
  const uint32_t count = readU32(d + 20);
  std::size_t pos = kHeaderSize;
  for (uint32_t i = 0; i < count; ++i) {
    const std::string which = "section " + std::to_string(i) + " of " + std::to_string(count);
    if (end - pos < 4) fail(which + " runs past the end of the file");
    const uint32_t name_len = readU32(d + pos);
    pos += 4;
    if (name_len == 0) fail(which + " has an empty name");
    if (name_len > end - pos) {
      fail(which + ": name length " + std::to_string(name_len) + " runs past the end of the file");
    }
    const std::string name(reinterpret_cast<const char*>(d + pos), name_len);
    pos += name_len;
    const std::string sec = "section '" + name + "'";
    if (end - pos < kSectionFixedSize) fail(sec + " header runs past the end of the file");
    const uint8_t tag = d[pos];
    const uint64_t rows = readU64(d + pos + 1);
    const uint64_t cols = readU64(d + pos + 9);
    const uint64_t len = readU64(d + pos + 17);
    pos += kSectionFixedSize;
    if (tag < static_cast<uint8_t>(Type::Text) || tag > static_cast<uint8_t>(Type::Bytes)) {
      fail(sec + " has unknown type tag " + std::to_string(tag));
    }
    const auto type = static_cast<Type>(tag);
    if (len > end - pos) {
      fail(sec + " payload of " + std::to_string(len) + " bytes runs past the end of the file (" +
           std::to_string(end - pos) + " bytes left)");
    }
    if (type == Type::Floats) {
      constexpr auto kMaxDim = static_cast<uint64_t>(std::numeric_limits<Eigen::Index>::max());
      const bool overflow = rows > kMaxDim || cols > kMaxDim ||
                            (rows != 0 && cols > std::numeric_limits<uint64_t>::max() / 4 / rows);
      if (overflow || rows * cols * 4 != len) {
        fail("float " + sec + " of shape " + shapeText(rows, cols) + " has a " +
             std::to_string(len) + "-byte payload, expected rows*cols*4");
      }
    } else {
      if (rows != 0 || cols != 0) {
        fail(sec + " (" + typeName(type) + ") has shape " + shapeText(rows, cols) +
             ", expected 0x0");
      }
      if ((type == Type::Int || type == Type::Double) && len != 8) {
        fail(sec + " (" + typeName(type) + ") has a " + std::to_string(len) +
             "-byte payload, expected 8");
      }
    }
    if (c.sections_.count(name)) fail("duplicate " + sec);
    Section s;
    s.type = type;
    s.rows = rows;
    s.cols = cols;
    s.payload.assign(d + pos, d + pos + len);
    pos += len;
    c.sections_.emplace(name, std::move(s));
  }
  if (pos != end) {
    fail(std::to_string(end - pos) + " unexpected bytes after the last of " +
         std::to_string(count) + " sections");
  }
  return c;
}

}  // namespace cemrl
