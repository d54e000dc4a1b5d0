#pragma once

#include <cstddef>
#include <cstdint>

namespace cemrl {

// CRC-32 as used by zlib, PNG and Ethernet (IEEE 802.3: reflected polynomial 0xEDB88320,
// initial value and final xor 0xFFFFFFFF); crc32("123456789") == 0xCBF43926. Written
// here because zlib is not a dependency. Pass the previous result as `crc` to continue
// over data that arrives in pieces: crc32(b, nb, crc32(a, na)) == crc32(a + b).
uint32_t crc32(const void* data, std::size_t size, uint32_t crc = 0);

}  // namespace cemrl
