// make_hostile DIR: writes the hand-made hostile streams of tests/tools/hostile_streams.h to
// DIR/<name>.spray. tests/hostile/ holds the committed copies, which tests decode; run this only
// to add a stream (the committed ones are never regenerated).
//   make_hostile --bipyramid RING SPLITS OUT.spray: one bipyramid stream (the benchmark's).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "tests/tools/hostile_streams.h"

namespace {
bool writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  return bool(out);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace tetspray::hostile;
  if (argc == 5 && std::string(argv[1]) == "--bipyramid") {
    const std::string s = bipyramidStream(uint32_t(std::strtoul(argv[2], nullptr, 10)),
                                          uint32_t(std::strtoul(argv[3], nullptr, 10)));
    return writeFile(argv[4], s) ? 0 : 1;
  }
  if (argc != 2) {
    std::fputs("usage: make_hostile DIR | make_hostile --bipyramid RING SPLITS OUT.spray\n",
               stderr);
    return 2;
  }
  for (const NamedStream& s : allHostileStreams()) {
    const std::string path = std::string(argv[1]) + "/" + s.name + ".spray";
    if (!writeFile(path, s.bytes)) {
      std::fprintf(stderr, "make_hostile: cannot write %s\n", path.c_str());
      return 1;
    }
    std::printf("%s: %zu bytes\n", path.c_str(), s.bytes.size());
  }
  return 0;
}
