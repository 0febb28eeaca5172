#include "rtcal/core/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"

namespace rtcal {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rtcal_atomic_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesAndReplaces) {
  const fs::path file = dir_ / "results.json";
  WriteFileAtomically(file, "first");
  EXPECT_EQ(ReadAll(file), "first");
  WriteFileAtomically(file, "second, longer");
  EXPECT_EQ(ReadAll(file), "second, longer");
  // No temporary files are left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(AtomicFileTest, FailureLeavesEarlierFileIntactAndNamesPath) {
  const fs::path file = dir_ / "report.md";
  WriteFileAtomically(file, "earlier result");
  // A directory where the destination should be: the rename fails after the data was written.
  const fs::path blocked = dir_ / "blocked";
  fs::create_directories(blocked / "child");
  try {
    WriteFileAtomically(blocked, "new");
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), blocked.string());
    EXPECT_NE(std::string(e.what()).find("rename"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadAll(file), "earlier result");
  EXPECT_TRUE(fs::is_directory(blocked / "child"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

TEST_F(AtomicFileTest, MissingDirectoryIsAnOutputError) {
  EXPECT_THROW(WriteFileAtomically(dir_ / "no" / "such" / "dir.json", "x"), OutputError);
}

}  // namespace
}  // namespace rtcal
