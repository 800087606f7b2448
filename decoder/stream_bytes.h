// Little-endian reads of the stream's fixed-size fields (docs/FORMAT.md §1).
#pragma once

#include <cstdint>
#include <cstring>

namespace tetspray {

inline uint16_t le16(const uint8_t* p) {
  return uint16_t(p[0] | (p[1] << 8));
}
inline uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
inline uint64_t le64(const uint8_t* p) {
  return uint64_t(le32(p)) | (uint64_t(le32(p + 4)) << 32);
}
inline double leDouble(const uint8_t* p) {
  uint64_t u = le64(p);
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}
inline float leFloat(const uint8_t* p) {
  uint32_t u = le32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline uint64_t bytesForBits(uint64_t bits) {
  return (bits + 7) / 8;
}

}  // namespace tetspray
