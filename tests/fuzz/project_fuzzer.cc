// Fuzz target: the project reader, on project.yaml and on each table a project names (tests/fuzz/CMakeLists.txt names the file it replaces).
#include "rtcal/io/project.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::io::ReadProject(path);
}
