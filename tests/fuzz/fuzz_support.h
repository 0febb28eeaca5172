#pragma once

/// \file
/// What every fuzz target of rtcal shares: the one rule a reader must keep, and the copy of the
/// bundled inputs a fuzzed file is read among.
///
/// The rule: whatever bytes a file holds, a reader returns a value or throws an `rtcal::Error` that
/// is not an internal error. Anything else is a finding: a crash, a sanitizer report, a leak, a
/// hang, another exception type (it escapes `LLVMFuzzerTestOneInput` and aborts), or an
/// `InternalError` (a broken invariant: rtcal's bug, not the input's).
///
/// A target is one source file that defines the reader's call, one of
///
///     void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) { io::ReadProject(path); }
///     void rtcal::fuzz::ReadFuzzedBytes(const std::uint8_t* data, std::size_t size) { … }
///
/// A file target's bytes are written as `RTCAL_FUZZ_FILE_PATH` (a path relative to calib/, set by
/// tests/fuzz/CMakeLists.txt) inside a per-process copy of the checkout's calib/ folder, and the
/// reader is given `RTCAL_FUZZ_ENTRY_PATH` there: the same file, or the project or job that names a
/// fuzzed table. So a fuzzed project still finds the cameras and tables it refers to, and a fuzzed
/// table is read the way a real run reads it. A table's entry is one of tests/fuzz/entries/ (in
/// the copy as calib/fuzz/): the smallest project or range job that names it, so that each input
/// does not re-read every other bundled table.
///
/// The same source builds two ways: with libFuzzer's main in the fuzz preset, and with
/// tests/fuzz/replay_main.cc everywhere else, where it replays the seeds and every input a fuzzer
/// ever found (tests/fuzz/regressions/<target>/) as an ordinary test.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "rtcal/core/error.h"

namespace rtcal::fuzz {

/// The reader's call of a file target (one built with a FILE in tests/fuzz/CMakeLists.txt).
void ReadFuzzedFile(const std::filesystem::path& path);
/// The reader's call of a memory target (one built without).
void ReadFuzzedBytes(const std::uint8_t* data, std::size_t size);

/// Calls `read` keeping the rule above: an `rtcal::Error` other than an internal error is the
/// expected answer to bad bytes and is swallowed (false; shown on stderr when the environment sets
/// RTCAL_FUZZ_SHOW_REFUSALS); anything else propagates. True when `read` returned.
template <typename Read>
bool KeepingTheRule(Read&& read) {
  try {
    read();
    return true;
  } catch (const InternalError&) {
    throw;  // rtcal's bug, whatever the input: a finding
  } catch (const Error& e) {
    if (std::getenv("RTCAL_FUZZ_SHOW_REFUSALS")) std::fprintf(stderr, "refused: %s\n", e.what());
    return false;  // the expected answer to bad bytes
  }
}

/// One input through the target's reader, keeping the rule; true when the reader accepted it.
bool RunOneInput(const std::uint8_t* data, std::size_t size);

}  // namespace rtcal::fuzz
