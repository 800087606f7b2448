// Text taken from an input file, made safe to put in a message: a hostile or broken file must
// not be able to write control sequences or invalid UTF-8 to the user's terminal, nor to bury the
// message under a megabyte-long "token".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace tetspray::io {

// How many bytes of a file's text a message quotes before it cuts.
inline constexpr size_t kQuoteMax = 40;

// `s` with printable ASCII kept and every other byte written as \xNN; when `s` is longer than
// `max` bytes, its first `max` bytes and "...".
std::string printable(std::string_view s, size_t max = kQuoteMax);
// printable(s, max) in single quotes: how messages quote a token, name or value from a file.
std::string quoted(std::string_view s, size_t max = kQuoteMax);

}  // namespace tetspray::io
