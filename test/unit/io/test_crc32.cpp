// CRC-32 (IEEE) against published check values, so checkpoints stay readable by any
// standard CRC-32 implementation (zlib.crc32, `python -c 'import zlib'`, ...).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "cemrl/io/crc32.h"

namespace cemrl {
namespace {

uint32_t crcOf(const std::string& s) { return crc32(s.data(), s.size()); }

TEST(Crc32, MatchesKnownCheckValues) {
  EXPECT_EQ(crcOf(""), 0x00000000u);
  EXPECT_EQ(crcOf("a"), 0xE8B7BE43u);
  EXPECT_EQ(crcOf("123456789"), 0xCBF43926u);
  EXPECT_EQ(crcOf("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  const std::vector<unsigned char> zeros(32, 0);
  EXPECT_EQ(crc32(zeros.data(), zeros.size()), 0x190A55ADu);
  const std::vector<unsigned char> ones(32, 0xFF);
  EXPECT_EQ(crc32(ones.data(), ones.size()), 0xFF6CAB0Bu);
}

TEST(Crc32, ContinuesOverPieces) {
  const std::string text = "The quick brown fox jumps over the lazy dog";
  for (std::size_t cut = 0; cut <= text.size(); ++cut) {
    const uint32_t first = crc32(text.data(), cut);
    EXPECT_EQ(crc32(text.data() + cut, text.size() - cut, first), crcOf(text)) << cut;
  }
}

TEST(Crc32, EverySingleBitFlipChangesTheValue) {
  std::string text = "checkpoint payload";
  const uint32_t good = crcOf(text);
  for (std::size_t i = 0; i < text.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      text[i] = static_cast<char>(text[i] ^ (1 << bit));
      EXPECT_NE(crcOf(text), good) << "byte " << i << " bit " << bit;
      text[i] = static_cast<char>(text[i] ^ (1 << bit));
    }
  }
}

}  // namespace
}  // namespace cemrl
