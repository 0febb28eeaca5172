#include "fuzz_support.h"

#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;

namespace rtcal::fuzz {
namespace {

#ifdef RTCAL_FUZZ_FILE_PATH
// A per-process copy of the checkout's calib/ (1 MB) and of tests/fuzz/entries/ as calib/fuzz/,
// made on the first input and removed at exit, with the fuzzed file at RTCAL_FUZZ_FILE_PATH and the
// reader pointed at RTCAL_FUZZ_ENTRY_PATH (a project or job naming a fuzzed table). A copy, not the checkout: the fuzzed bytes replace a bundled input,
// and two fuzzers may run at once.
class CalibCopy {
 public:
  CalibCopy()
      : root_(fs::temp_directory_path() / ("rtcal-fuzz-" + std::to_string(::getpid()))),
        file_(root_ / "calib" / RTCAL_FUZZ_FILE_PATH),
        entry_(root_ / "calib" / RTCAL_FUZZ_ENTRY_PATH) {
    fs::remove_all(root_);
    fs::create_directories(root_);
    fs::copy(fs::path(RTCAL_SOURCE_DIR) / "calib", root_ / "calib", fs::copy_options::recursive);
    // The fuzz entries (small projects and jobs naming one fuzzed table) as calib/fuzz/.
    fs::copy(fs::path(RTCAL_SOURCE_DIR) / "tests" / "fuzz" / "entries", root_ / "calib" / "fuzz",
             fs::copy_options::recursive);
    fs::create_directories(file_.parent_path());  // for a file no bundled input has
  }
  ~CalibCopy() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  CalibCopy(const CalibCopy&) = delete;
  CalibCopy& operator=(const CalibCopy&) = delete;

  // Writes the input; returns the file the reader reads.
  const fs::path& Write(const std::uint8_t* data, std::size_t size) const {
    std::ofstream out(file_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    // The harness's own failure, not the reader's: it must stop the run, so not an rtcal::Error.
    if (!out) throw std::runtime_error("fuzz harness: cannot write " + file_.string());
    return entry_;
  }

 private:
  fs::path root_;
  fs::path file_;
  fs::path entry_;
};
#endif

}  // namespace

bool RunOneInput(const std::uint8_t* data, std::size_t size) {
  return KeepingTheRule([&] {
#ifdef RTCAL_FUZZ_FILE_PATH
    static const CalibCopy calib;
    ReadFuzzedFile(calib.Write(data, size));
#else
    ReadFuzzedBytes(data, size);
#endif
  });
}

}  // namespace rtcal::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rtcal::fuzz::RunOneInput(data, size);
  return 0;
}
