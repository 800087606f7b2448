// Shared pieces of the tetspray command-line tool: argument parsing, progress, JSON output.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "encoder/io/mesh_io.h"

namespace tetspray::cli {

// Thrown for bad command lines; main() prints it with the command's usage and exits 2.
struct UsageError {
  std::string message;
};

// Minimal option parsing: flags (--quiet), valued options (--lod 3 or --lod=3), positionals.
class Args {
 public:
  Args(int argc, char** argv, int first);
  bool flag(const std::string& name);                        // consumes --name
  bool option(const std::string& name, std::string& value);  // consumes --name V / --name=V
  // After all flags and options are taken: the positionals; throws UsageError on leftovers.
  std::vector<std::string> positionals(size_t min, size_t max);

 private:
  std::vector<std::string> args_;
  std::vector<bool> used_;
};

// Progress lines on stderr ("tetspray: reading FILE 40%"), at most every 10%, silenced by --quiet.
class Progress {
 public:
  Progress(bool quiet, std::string what);
  io::ProgressFn callback();
  void done();

 private:
  bool quiet_;
  std::string what_;
  int lastDecile_ = -1;
  std::chrono::steady_clock::time_point start_;
};

// Reads a mesh in any format, with progress on stderr unless quiet.
io::ReadResult readInput(const std::string& path, bool quiet);

// A small JSON writer: objects and arrays nest; commas are handled for the caller.
class Json {
 public:
  Json& beginObject(const char* key = nullptr);
  Json& endObject();
  Json& beginArray(const char* key = nullptr);
  Json& endArray();
  Json& value(const char* key, const std::string& v);
  Json& value(const char* key, const char* v) { return value(key, std::string(v)); }
  Json& value(const char* key, uint64_t v);
  Json& value(const char* key, int v) { return value(key, static_cast<uint64_t>(v)); }
  Json& value(const char* key, double v);
  Json& value(const char* key, bool v);
  Json& newline();  // a line break before the next value or closing bracket
  const std::string& str() const { return out_; }

 private:
  void prefix(const char* key);
  void lineBreak();
  std::string out_;
  std::vector<bool> first_;
  bool newline_ = false;
};
std::string jsonEscape(const std::string& s);

// The commands.
int runInfo(Args& args);
int runConvert(Args& args);
int runEncode(Args& args);
int runDecode(Args& args);
int runQuality(Args& args);

}  // namespace tetspray::cli
