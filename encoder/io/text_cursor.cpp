#include "encoder/io/text_cursor.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "encoder/io/quote.h"
namespace tetspray::io {

namespace {
bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
std::string shown(std::string_view t) {
  return t.empty() ? "end of file" : quoted(t);
}
}  // namespace

bool parseInt64(std::string_view s, int64_t& out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

bool parseDouble(std::string_view s, double& out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  if (r.ec == std::errc() && r.ptr == s.data() + s.size()) return true;
  // Fortran-style exponents ("1.0D+03") appear in some FE exports.
  std::string t(s);
  for (char& c : t)
    if (c == 'd' || c == 'D') c = 'e';
  r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

TextCursor::TextCursor(const std::string& name, std::string_view data, char commentChar)
    : name_(name), data_(data), comment_(commentChar) {}

bool TextCursor::skipSpace() {
  while (pos_ < data_.size()) {
    char c = data_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (isSpace(c)) {
      ++pos_;
    } else if (comment_ && c == comment_) {
      while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
    } else {
      return true;
    }
  }
  return false;
}

std::string_view TextCursor::token(const char* what) {
  if (!skipSpace()) fail(std::string("expected ") + what + ", got end of file");
  size_t start = pos_;
  while (pos_ < data_.size() && !isSpace(data_[pos_]) && !(comment_ && data_[pos_] == comment_))
    ++pos_;
  return data_.substr(start, pos_ - start);
}

std::string_view TextCursor::peek() {
  size_t p = pos_, l = line_;
  if (!skipSpace()) return {};
  size_t start = pos_;
  size_t e = pos_;
  while (e < data_.size() && !isSpace(data_[e]) && !(comment_ && data_[e] == comment_)) ++e;
  pos_ = p;
  line_ = l;
  return data_.substr(start, e - start);
}

std::string_view TextCursor::restOfLine() {
  while (pos_ < data_.size() && (data_[pos_] == ' ' || data_[pos_] == '\t')) ++pos_;
  size_t start = pos_;
  while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  size_t end = pos_;
  if (end > start && data_[end - 1] == '\r') --end;
  if (pos_ < data_.size()) {
    ++pos_;
    ++line_;
  }
  return data_.substr(start, end - start);
}

void TextCursor::skipLine() {
  restOfLine();
}

int64_t TextCursor::integer(const char* what) {
  std::string_view t = token(what);
  int64_t v;
  if (!parseInt64(t, v)) fail(std::string("expected ") + what + " (an integer), got " + shown(t));
  return v;
}

uint64_t TextCursor::unsignedInteger(const char* what) {
  std::string_view t = token(what);
  int64_t v;
  if (!parseInt64(t, v) || v < 0)
    fail(std::string("expected ") + what + " (a non-negative integer), got " + shown(t));
  return static_cast<uint64_t>(v);
}

double TextCursor::real(const char* what) {
  std::string_view t = token(what);
  double v;
  if (!parseDouble(t, v)) fail(std::string("expected ") + what + " (a number), got " + shown(t));
  return v;
}

void TextCursor::expect(std::string_view word, bool ignoreCase) {
  std::string w(word);
  std::string_view t = token(w.c_str());
  if (ignoreCase ? !equalsIgnoreCase(t, word) : t != word)
    fail("expected '" + w + "', got " + shown(t));
}

void TextCursor::seek(size_t offset) {
  if (offset > data_.size()) offset = data_.size();
  if (offset >= pos_) {
    for (size_t i = pos_; i < offset; ++i)
      if (data_[i] == '\n') ++line_;
  } else {
    line_ = 1;
    for (size_t i = 0; i < offset; ++i)
      if (data_[i] == '\n') ++line_;
  }
  pos_ = offset;
}

void TextCursor::fail(const std::string& message) const {
  throw MeshIoError(name_ + ":" + std::to_string(line_) + ": " + message);
}

}  // namespace tetspray::io
