#include "encoder/cli/cli.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace tetspray::cli {

Args::Args(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) args_.push_back(argv[i]);
  used_.assign(args_.size(), false);
}

bool Args::flag(const std::string& name) {
  bool found = false;
  for (size_t i = 0; i < args_.size(); ++i)
    if (!used_[i] && args_[i] == "--" + name) used_[i] = found = true;
  return found;
}

bool Args::option(const std::string& name, std::string& value) {
  const std::string key = "--" + name;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (used_[i]) continue;
    if (args_[i] == key) {
      if (i + 1 >= args_.size()) throw UsageError{key + " needs a value"};
      used_[i] = used_[i + 1] = true;
      value = args_[i + 1];
      return true;
    }
    if (args_[i].compare(0, key.size() + 1, key + "=") == 0) {
      used_[i] = true;
      value = args_[i].substr(key.size() + 1);
      return true;
    }
  }
  return false;
}

std::vector<std::string> Args::positionals(size_t min, size_t max) {
  std::vector<std::string> out;
  for (size_t i = 0; i < args_.size(); ++i) {
    if (used_[i]) continue;
    if (args_[i].size() > 1 && args_[i][0] == '-') throw UsageError{"unknown option " + args_[i]};
    out.push_back(args_[i]);
  }
  if (out.size() < min) throw UsageError{"missing argument"};
  if (out.size() > max) throw UsageError{"too many arguments ('" + out[max] + "')"};
  return out;
}

Progress::Progress(bool quiet, std::string what)
    : quiet_(quiet), what_(std::move(what)), start_(std::chrono::steady_clock::now()) {}

io::ProgressFn Progress::callback() {
  if (quiet_) return nullptr;
  return [this](double fraction) {
    // Only reads that take a while are worth a line: nothing in the first half second.
    if (std::chrono::steady_clock::now() - start_ < std::chrono::milliseconds(500)) return;
    int decile = static_cast<int>(fraction * 10);
    if (decile <= lastDecile_ || decile >= 10) return;
    lastDecile_ = decile;
    std::fprintf(stderr, "tetspray: %s %d%%\n", what_.c_str(), decile * 10);
  };
}

void Progress::done() {
  if (quiet_ || lastDecile_ < 0) return;
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "tetspray: %s done in %.2f s\n", what_.c_str(), s);
}

io::ReadResult readInput(const std::string& path, bool quiet) {
  Progress reading(quiet, "reading " + path);
  io::ReadResult r = io::readMesh(path, io::Format::Auto, reading.callback());
  reading.done();
  return r;
}

std::string jsonEscape(const std::string& s) {
  std::string o;
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      case '\r':
        o += "\\r";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o;
}

void Json::prefix(const char* key) {
  if (!first_.empty()) {
    if (!first_.back()) out_ += newline_ ? "," : ", ";
    first_.back() = false;
  }
  lineBreak();
  if (key) out_ += "\"" + jsonEscape(key) + "\": ";
}

Json& Json::beginObject(const char* key) {
  prefix(key);
  out_ += "{";
  first_.push_back(true);
  return *this;
}
Json& Json::endObject() {
  lineBreak();
  out_ += "}";
  first_.pop_back();
  return *this;
}
Json& Json::beginArray(const char* key) {
  prefix(key);
  out_ += "[";
  first_.push_back(true);
  return *this;
}
Json& Json::endArray() {
  lineBreak();
  out_ += "]";
  first_.pop_back();
  return *this;
}
Json& Json::value(const char* key, const std::string& v) {
  prefix(key);
  out_ += "\"" + jsonEscape(v) + "\"";
  return *this;
}
Json& Json::value(const char* key, uint64_t v) {
  prefix(key);
  out_ += std::to_string(v);
  return *this;
}
Json& Json::value(const char* key, double v) {
  prefix(key);
  if (!std::isfinite(v)) {
    out_ += "null";
  } else {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    out_ += buf;
  }
  return *this;
}
Json& Json::value(const char* key, bool v) {
  prefix(key);
  out_ += v ? "true" : "false";
  return *this;
}

Json& Json::newline() {
  newline_ = true;
  return *this;
}

void Json::lineBreak() {
  if (newline_) out_ += "\n";
  newline_ = false;
}

}  // namespace tetspray::cli
