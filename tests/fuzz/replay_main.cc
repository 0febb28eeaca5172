// The main of a fuzz target outside the fuzz preset: replays files through the target's reader, so
// that the seeds and every input a fuzzer found run as an ordinary test in every build tree.
//
//     fuzz_project SEED_OR_DIRECTORY…
//
// A directory is replayed file by file in name order. Exit status 0 when every input kept the
// rule of fuzz_support.h; otherwise 1, naming the input and what escaped (a crash is a crash).

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_support.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> InputsOf(const fs::path& argument) {
  std::vector<fs::path> inputs;
  if (fs::is_directory(argument)) {
    for (const auto& entry : fs::recursive_directory_iterator(argument)) {
      if (entry.is_regular_file()) inputs.push_back(entry.path());
    }
    std::sort(inputs.begin(), inputs.end());
  } else {
    inputs.push_back(argument);
  }
  return inputs;
}

}  // namespace

int main(int argc, char** argv) {
  int read = 0;
  int refused = 0;
  for (int i = 1; i < argc; ++i) {
    for (const fs::path& input : InputsOf(argv[i])) {
      std::ifstream in(input, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "cannot read %s\n", input.c_str());
        return 1;
      }
      const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
      try {
        const bool accepted = rtcal::fuzz::RunOneInput(
            reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        ++(accepted ? read : refused);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: escaped the reader: %s\n", input.c_str(), e.what());
        return 1;
      }
    }
  }
  // Both counts are shown: a target whose every seed is refused is wired wrong.
  std::printf("replayed %d inputs: %d read, %d refused with an rtcal::Error\n", read + refused,
              read, refused);
  return read + refused > 0 ? 0 : 1;
}
