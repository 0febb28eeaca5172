// Test support: a copy of a bundled input with one thing changed, for the tests that prove a
// reader refuses it at the right field and line.
#ifndef RTCAL_TESTS_EDITED_COPY_H_
#define RTCAL_TESTS_EDITED_COPY_H_

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

namespace rtcal::test {

/// One edit of a bundled input and the refusal it must bring: the field the error names and a
/// part of its message.
struct RefusedEdit {
  const char* find;
  const char* replace;
  const char* field;
  const char* message;
};

/// Writes the text of `from` to `to` (which may be `from` itself) with the first `find` replaced
/// by `replace`, and returns the 1-based line the replacement starts on. A `find` the file does
/// not hold fails the test (and returns 0, writing nothing).
inline int WriteEditedCopy(const std::filesystem::path& from, const std::filesystem::path& to,
                           const std::string& find, const std::string& replace) {
  std::ifstream in(from);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  in.close();
  const std::size_t at = text.find(find);
  if (at == std::string::npos) {
    ADD_FAILURE() << from << " holds no '" << find << "'";
    return 0;
  }
  text.replace(at, find.size(), replace);
  std::ofstream(to) << text;
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

}  // namespace rtcal::test

#endif  // RTCAL_TESTS_EDITED_COPY_H_
