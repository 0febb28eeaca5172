#include "rtcal/deflection/epoch_set.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"

namespace rtcal::deflection {
namespace {

const std::filesystem::path kWing = RTCAL_SOURCE_DIR "/calib/wing";

std::filesystem::path TempDir() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("rtcal-epoch-set-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  return dir;
}

// Replaces every `from` in `text` by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// Writes `text` as an epoch file in a temporary folder, its paths pointing into the bundled
// example.
std::filesystem::path EpochFile(const std::string& name, const std::string& text) {
  const std::filesystem::path path = TempDir() / (name + ".yaml");
  const std::string wing = kWing.string() + "/";
  std::ofstream(path) << Replaced(Replaced(text, "project: ", "project: " + wing),
                                  "exposure_log: ", "exposure_log: " + wing);
  return path;
}

// Reads `text` and returns the InputError's message; fails when it reads.
std::string ErrorOf(const std::string& name, const std::string& text) {
  const std::filesystem::path path = EpochFile(name, text);
  std::string message;
  try {
    ReadEpochSet(path);
    ADD_FAILURE() << "read without error: " << text;
  } catch (const InputError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}

TEST(EpochSet, ReadsTheBundledExample) {
  const EpochSet set = ReadEpochSet(kWing / "epochs.yaml");
  EXPECT_EQ(set.reference_id, "ref");
  ASSERT_GE(set.epochs.size(), 4u);
  EXPECT_EQ(set.Find("P1").project.images.size(), 2u);
  EXPECT_FALSE(set.exposures.empty());
  EXPECT_EQ(set.model.span_axis, 1);
  EXPECT_EQ(set.model.outline_m.size(), 4u);
  EXPECT_THROW(set.Find("nope"), InvalidArgumentError);
}

TEST(EpochSet, WriteThenReadGivesTheSameSet) {
  EpochSet set = ReadEpochSet(kWing / "epochs.yaml");
  ASSERT_TRUE(set.analysis.data_snooping);  // the default, so the copy must write the change
  set.analysis.data_snooping = false;
  const std::filesystem::path copy = TempDir() / "roundtrip.yaml";
  WriteEpochSet(set, copy);
  const EpochSet again = ReadEpochSet(copy);
  std::filesystem::remove(copy);
  ASSERT_EQ(again.epochs.size(), set.epochs.size());
  for (std::size_t k = 0; k < set.epochs.size(); ++k) {
    EXPECT_EQ(again.epochs[k].id, set.epochs[k].id);
    EXPECT_EQ(again.epochs[k].load, set.epochs[k].load);
    EXPECT_EQ(again.epochs[k].project_path, set.epochs[k].project_path);
    EXPECT_EQ(again.epochs[k].exposure, set.epochs[k].exposure);
  }
  EXPECT_EQ(again.analysis.alpha, set.analysis.alpha);
  EXPECT_EQ(again.analysis.data_snooping, set.analysis.data_snooping);
  for (std::size_t k = 0; k < set.model.outline_m.size(); ++k) {
    EXPECT_LT((again.model.outline_m[k] - set.model.outline_m[k]).norm(), 1e-12);
  }
}

TEST(EpochSet, MalformedFilesNameTheField) {
  const std::string head = "rtcal_epochs: 1\nname: t\n";
  const std::string two =
      "epochs:\n  - {id: ref, project: ref/project.yaml}\n  - {id: P1, project: P1/project.yaml}\n";
  {
    EXPECT_NE(
        ErrorOf("version", "rtcal_epochs: 2\nname: t\nreference: ref\n" + two).find("rtcal_epochs"),
        std::string::npos);
    EXPECT_NE(ErrorOf("reference", head + "reference: nope\n" + two).find("reference"),
              std::string::npos);
    EXPECT_NE(ErrorOf("unknown", head + "reference: ref\ncolour: red\n" + two).find("colour"),
              std::string::npos);
    EXPECT_NE(ErrorOf("duplicate", head + "reference: ref\nepochs:\n  - {id: ref, project: "
                                          "ref/project.yaml}\n  - {id: ref, project: "
                                          "P1/project.yaml}\n")
                  .find("epochs[1].id"),
              std::string::npos);
    EXPECT_NE(ErrorOf("one", head + "reference: ref\nepochs:\n  - {id: ref, project: "
                                    "ref/project.yaml}\n")
                  .find("epochs"),
              std::string::npos);
    EXPECT_NE(ErrorOf("nolog", head + "reference: ref\nepochs:\n  - {id: ref, project: "
                                      "ref/project.yaml}\n  - {id: T, project: T01/project.yaml, "
                                      "exposure: 1}\n")
                  .find("epochs[1].exposure"),
              std::string::npos);
    EXPECT_NE(ErrorOf("counter", head + "reference: ref\nexposure_log: exposures.tsv\nepochs:\n  "
                                        "- {id: ref, project: ref/project.yaml}\n  - {id: T, "
                                        "project: T01/project.yaml, exposure: 99}\n")
                  .find("exposure 99"),
              std::string::npos);
    EXPECT_NE(ErrorOf("alpha", head + "reference: ref\nanalysis: {alpha: 0.7}\n" + two)
                  .find("analysis.alpha"),
              std::string::npos);
    EXPECT_NE(ErrorOf("snooping", head + "reference: ref\nanalysis: {data_snooping: maybe}\n" + two)
                  .find("analysis.data_snooping"),
              std::string::npos);
    EXPECT_NE(
        ErrorOf("outline", head + "reference: ref\nmodel: {unit: in, outline: [[0, 1]]}\n" + two)
            .find("model.outline"),
        std::string::npos);
    EXPECT_NE(
        ErrorOf("unit", head + "reference: ref\nmodel: {unit: furlong}\n" + two).find("model.unit"),
        std::string::npos);
    EXPECT_NE(ErrorOf("project", head + "reference: ref\nepochs:\n  - {id: ref, project: "
                                        "ref/project.yaml}\n  - {id: X, project: "
                                        "missing/project.yaml}\n")
                  .find("missing/project.yaml"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace rtcal::deflection
