#include "encoder/io/xml_lite.h"

#include <algorithm>
#include <cstdint>

#include "encoder/io/mesh_io.h"
#include "encoder/io/quote.h"

namespace tetspray::io::xml {

namespace {

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}
bool isNameEnd(char c) {
  return isSpace(c) || c == '>' || c == '/' || c == '=' || c == '<';
}

void appendUtf8(uint32_t cp, std::string& out) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Decodes the predefined entities and character references (XML 1.0 sections 4.1 and 4.6). An
// '&' that starts none of them is kept as it is: such files are not well-formed XML, but the
// intended text is clear.
std::string decodeEntities(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    size_t semi = s.find(';', i);
    if (semi == std::string_view::npos || semi - i > 12) {
      out += '&';
      continue;
    }
    std::string_view ent = s.substr(i + 1, semi - i - 1);
    if (ent == "amp")
      out += '&';
    else if (ent == "lt")
      out += '<';
    else if (ent == "gt")
      out += '>';
    else if (ent == "quot")
      out += '"';
    else if (ent == "apos")
      out += '\'';
    else if (ent.size() >= 2 && ent[0] == '#') {
      bool hex = ent[1] == 'x' || ent[1] == 'X';
      std::string_view digits = ent.substr(hex ? 2 : 1);
      uint32_t cp = 0;
      bool ok = !digits.empty();
      for (char c : digits) {
        int d = (c >= '0' && c <= '9')          ? c - '0'
                : (hex && c >= 'a' && c <= 'f') ? c - 'a' + 10
                : (hex && c >= 'A' && c <= 'F') ? c - 'A' + 10
                                                : -1;
        if (d < 0 || cp > 0x10FFFF) {
          ok = false;
          break;
        }
        cp = cp * (hex ? 16 : 10) + static_cast<uint32_t>(d);
      }
      if (!ok || cp > 0x10FFFF) {
        out += '&';
        continue;
      }
      appendUtf8(cp, out);
    } else {
      out += '&';
      continue;
    }
    i = semi;
  }
  return out;
}

// True if a tag can go on at `p`, just after the quote that would close an attribute value:
// blanks, then '>', "/>", "?>" or another attribute ("name=").
bool tagContinuesAt(std::string_view d, size_t p) {
  const size_t n = d.size();
  size_t q = p;
  while (q < n && isSpace(d[q])) ++q;
  if (q >= n || d[q] == '>') return true;
  if ((d[q] == '/' || d[q] == '?') && q + 1 < n && d[q + 1] == '>') return true;
  if (q == p) return false;  // attributes are separated by blanks
  size_t nameStart = q;
  while (q < n && !isNameEnd(d[q]) && d[q] != '"' && d[q] != '\'') ++q;
  if (q == nameStart) return false;
  while (q < n && isSpace(d[q])) ++q;
  return q < n && d[q] == '=';
}

}  // namespace

const std::string* Tag::find(std::string_view attributeName) const {
  for (const Attribute& a : attributes)
    if (a.name == attributeName) return &a.value;
  return nullptr;
}

Scanner::Scanner(const std::string& name, std::string_view data) : name_(name), data_(data) {}

void Scanner::fail(size_t line, const std::string& message) const {
  throw MeshIoError(name_ + ":" + std::to_string(line) + ": " + message);
}

void Scanner::advanceTo(size_t pos) {
  line_ += static_cast<size_t>(std::count(data_.begin() + static_cast<ptrdiff_t>(pos_),
                                          data_.begin() + static_cast<ptrdiff_t>(pos), '\n'));
  pos_ = pos;
}

void Scanner::skipPast(std::string_view terminator, const char* what) {
  size_t e = data_.find(terminator, pos_ + 1);
  if (e == std::string_view::npos)
    fail(line_, std::string(what) + " is not closed with '" + std::string(terminator) +
                    "' before the end of the file");
  advanceTo(e + terminator.size());
}

bool Scanner::next(Tag& tag) {
  size_t textStart = pos_, textStartLine = line_;
  size_t firstMarkup = std::string_view::npos;
  while (true) {
    size_t lt = data_.find('<', pos_);
    if (lt == std::string_view::npos) {
      advanceTo(data_.size());
      textBegin_ = textStart;
      textEnd_ = firstMarkup == std::string_view::npos ? data_.size() : firstMarkup;
      textLine_ = textStartLine;
      return false;
    }
    advanceTo(lt);
    if (firstMarkup == std::string_view::npos) firstMarkup = lt;
    std::string_view rest = data_.substr(lt);
    if (rest.compare(0, 4, "<!--") == 0) {
      skipPast("-->", "comment");
    } else if (rest.compare(0, 9, "<![CDATA[") == 0) {
      skipPast("]]>", "CDATA section");
    } else if (rest.compare(0, 2, "<?") == 0) {
      skipPast("?>", "processing instruction");
    } else if (rest.compare(0, 2, "<!") == 0) {
      skipPast(">", "declaration");
    } else {
      textBegin_ = textStart;
      textEnd_ = firstMarkup;
      textLine_ = textStartLine;
      parseTag(tag);
      return true;
    }
  }
}

void Scanner::parseTag(Tag& tag) {
  tag = Tag();
  tag.line = line_;
  tag.begin = pos_;
  const size_t n = data_.size();
  size_t p = pos_ + 1;
  // Line of offset p (> pos_), for messages about the inside of a tag.
  auto lineAt = [&](size_t q) {
    return line_ + static_cast<size_t>(std::count(data_.begin() + static_cast<ptrdiff_t>(pos_),
                                                  data_.begin() + static_cast<ptrdiff_t>(q), '\n'));
  };
  if (p < n && data_[p] == '/') {
    tag.closing = true;
    ++p;
  }
  size_t nameStart = p;
  while (p < n && !isNameEnd(data_[p])) ++p;
  if (p == nameStart) fail(line_, "expected an element name after '<'");
  tag.name.assign(data_.substr(nameStart, p - nameStart));
  while (true) {
    while (p < n && isSpace(data_[p])) ++p;
    if (p >= n)
      fail(tag.line, "tag <" + printable(tag.name) + " is not closed before the end of the file");
    char c = data_[p];
    if (c == '>') {
      ++p;
      break;
    }
    if (c == '/' && !tag.closing && p + 1 < n && data_[p + 1] == '>') {
      tag.selfClosing = true;
      p += 2;
      break;
    }
    if (tag.closing) fail(lineAt(p), "expected '>' to end </" + printable(tag.name) + ">");
    size_t attrStart = p;
    while (p < n && !isNameEnd(data_[p]) && data_[p] != '"' && data_[p] != '\'') ++p;
    if (p == attrStart)
      fail(lineAt(p), "unexpected character " + quoted(std::string_view(&c, 1)) + " in tag <" +
                          printable(tag.name) + ">");
    Attribute attr;
    attr.name.assign(data_.substr(attrStart, p - attrStart));
    while (p < n && isSpace(data_[p])) ++p;
    if (p >= n || data_[p] != '=')
      fail(lineAt(p), "expected '=' after attribute " + quoted(attr.name) + " in <" +
                          printable(tag.name) + ">");
    ++p;
    while (p < n && isSpace(data_[p])) ++p;
    if (p >= n || (data_[p] != '"' && data_[p] != '\''))
      fail(lineAt(p), "expected a quoted value for attribute " + quoted(attr.name) + " in <" +
                          printable(tag.name) + ">");
    char quote = data_[p++];
    size_t close = data_.find(quote, p);
    if (close == std::string_view::npos)
      fail(lineAt(p), "value of attribute " + quoted(attr.name) + " in <" + printable(tag.name) +
                          "> is not closed before the end of the file");
    // Some writers (VTK 9.1's among them) put names into attributes unescaped, quotes included:
    // Name="a "b" c". A quote after which the tag cannot go on is then taken as part of the
    // value if a later quote, on the same line and not far away, can end it.
    if (!tagContinuesAt(data_, close + 1)) {
      const size_t limit = std::min({n, data_.find('\n', close), close + 4096});
      for (size_t c = data_.find(quote, close + 1); c < limit; c = data_.find(quote, c + 1)) {
        if (tagContinuesAt(data_, c + 1)) {
          close = c;
          break;
        }
      }
    }
    attr.value = decodeEntities(data_.substr(p, close - p));
    p = close + 1;
    tag.attributes.push_back(std::move(attr));
  }
  advanceTo(p);
  tag.end = p;
}

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace tetspray::io::xml
