#include "encoder/io/quote.h"

namespace tetspray::io {

std::string printable(std::string_view s, size_t max) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  const size_t n = s.size() < max ? s.size() : max;
  out.reserve(n + 8);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (s.size() > max) out += "...";
  return out;
}

std::string quoted(std::string_view s, size_t max) {
  return "'" + printable(s, max) + "'";
}

}  // namespace tetspray::io
