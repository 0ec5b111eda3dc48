// Replays fuzz inputs without libFuzzer: runs the target's LLVMFuzzerTestOneInput over every
// regular file directly inside each folder given on the command line (sub-folders are not
// read), in name order; a folder that does not exist is skipped (a target without
// regressions yet). A finding aborts, as under libFuzzer; the last "replay" line names
// the input.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::size_t n = 0;
  for (int a = 1; a < argc; ++a) {
    std::vector<fs::path> files;
    std::error_code ec;
    if (!fs::exists(argv[a], ec)) {
      std::fprintf(stderr, "replay: no folder %s\n", argv[a]);
      continue;
    }
    for (const auto& e : fs::directory_iterator(argv[a], ec))
      if (e.is_regular_file()) files.push_back(e.path());
    if (ec) {
      std::fprintf(stderr, "replay: cannot list %s: %s\n", argv[a], ec.message().c_str());
      return 1;
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::fprintf(stderr, "replay %s\n", f.c_str());
      std::ifstream in(f, std::ios::binary);
      const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++n;
    }
  }
  std::printf("replayed %zu inputs\n", n);
  return n > 0 ? 0 : 1;
}
