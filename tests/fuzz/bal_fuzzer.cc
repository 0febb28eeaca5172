// Fuzz target: a BAL problem (text) (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/io/bal_file.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::io::ReadBalProblem(path);
}
