// The exposure log and the trigger calibration: files only, no USB.

#include "rtcal/capture/exposure_log.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <locale>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "rtcal/capture/trigger_calibration.h"
#include "rtcal/core/error.h"

namespace rtcal::capture {
namespace {

class ExposureLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/rtcal-log-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  static std::string Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static ExposureRecord Record(std::int64_t counter, const std::string& camera, std::int64_t t) {
    ExposureEvent e;
    e.camera = camera;
    e.device_id = "BITFT";
    e.channel = 1;
    e.submit_ns = t;
    e.complete_ns = t + 1000;
    e.realtime_ns = 1'700'000'000'000'000'000 + t;
    e.release_ns = t + 100'000;
    e.readback = ReadBack::kOk;
    e.readback_mask = 0x01;
    return MakeExposureRecord(counter, "img-" + camera, e, {});
  }

  std::string dir_;
};

TEST_F(ExposureLogTest, AppendsAndReadsBackEveryField) {
  TriggerCalibration calibration;
  calibration.Set("left", {50'000'000, 2'000'000});
  ExposureEvent e;
  e.camera = "left";
  e.device_id = "BITFT";
  e.channel = 2;
  e.submit_ns = 100;
  e.complete_ns = 200;
  e.realtime_ns = 300;
  e.release_ns = 400;
  e.readback = ReadBack::kMismatch;
  e.readback_mask = 0xA5;
  {
    auto log = ExposureLog::Open(Path("log.tsv"));
    EXPECT_EQ(log.next_counter(), 1);
    log.Append(MakeExposureRecord(1, "img0001-left", e, calibration));
    EXPECT_EQ(log.next_counter(), 2);
  }
  const auto listed = ReadExposureLog(Path("log.tsv"));
  ASSERT_EQ(listed.records.size(), 1u);
  const ExposureRecord& r = listed.records[0];
  EXPECT_EQ(r.counter, 1);
  EXPECT_EQ(r.image_id, "img0001-left");
  EXPECT_EQ(r.event.camera, "left");
  EXPECT_EQ(r.event.device_id, "BITFT");
  EXPECT_EQ(r.event.channel, 2);
  EXPECT_EQ(r.event.submit_ns, 100);
  EXPECT_EQ(r.event.complete_ns, 200);
  EXPECT_EQ(r.event.realtime_ns, 300);
  EXPECT_EQ(r.event.release_ns, 400);
  EXPECT_EQ(r.event.readback, ReadBack::kMismatch);
  EXPECT_EQ(r.event.readback_mask, 0xA5);
  EXPECT_TRUE(r.instant.calibrated);
  EXPECT_EQ(r.instant.mid_ns, 200 + 50'000'000);
  EXPECT_EQ(r.instant.earliest_ns, 200 + 48'000'000);
  EXPECT_EQ(r.instant.latest_ns, 200 + 52'000'000);
}

TEST_F(ExposureLogTest, ReopeningAppendsAndContinuesTheCounter) {
  {
    auto log = ExposureLog::Open(Path("log.tsv"));
    log.Append(Record(1, "left", 10));
    log.Append(Record(1, "right", 10));
    log.Append(Record(2, "left", 20));
  }
  const std::string before = Slurp(Path("log.tsv"));
  {
    auto log = ExposureLog::Open(Path("log.tsv"));
    EXPECT_EQ(log.next_counter(), 3);
    log.Append(Record(3, "left", 30));
  }
  const std::string after = Slurp(Path("log.tsv"));
  EXPECT_EQ(after.compare(0, before.size(), before), 0);  // never truncated, only appended
  const auto listed = ReadExposureLog(Path("log.tsv"));
  ASSERT_EQ(listed.records.size(), 4u);
  const auto groups = GroupByExposure(listed.records);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups.at(1).size(), 2u);
  EXPECT_EQ(groups.at(3).front().event.submit_ns, 30);
}

TEST_F(ExposureLogTest, ATornLastLineIsSkippedAndNotJoinedToTheNext) {
  {
    auto log = ExposureLog::Open(Path("log.tsv"));
    log.Append(Record(1, "left", 10));
  }
  {
    std::ofstream torn(Path("log.tsv"), std::ios::app | std::ios::binary);
    torn << "2\timg-left\tleft\tBIT";  // a crash in the middle of a write
  }
  auto first = ReadExposureLog(Path("log.tsv"));
  EXPECT_EQ(first.records.size(), 1u);
  ASSERT_EQ(first.torn_lines.size(), 1u);
  EXPECT_EQ(first.torn_lines[0], 4);
  {
    auto log = ExposureLog::Open(Path("log.tsv"));
    EXPECT_EQ(log.next_counter(), 2);
    log.Append(Record(2, "left", 20));
  }
  const auto listed = ReadExposureLog(Path("log.tsv"));
  ASSERT_EQ(listed.records.size(), 2u);
  EXPECT_EQ(listed.records[1].counter, 2);
  EXPECT_EQ(listed.torn_lines.size(), 1u);
}

TEST_F(ExposureLogTest, ALastLineCutInsideItsLastFieldIsTorn) {
  {
    auto log = ExposureLog::Open(Path("log.tsv"));
    log.Append(Record(1, "left", 10));
    log.Append(Record(2, "left", 20));
  }
  // The crash took the newline and the last character of the relay mask: every field is there
  // and would parse, but the record is incomplete.
  std::string text = Slurp(Path("log.tsv"));
  ASSERT_EQ(text.back(), '\n');
  text.resize(text.size() - 2);
  std::ofstream(Path("log.tsv"), std::ios::binary | std::ios::trunc) << text;
  const auto contents = ReadExposureLog(Path("log.tsv"));
  ASSERT_EQ(contents.records.size(), 1u);
  EXPECT_EQ(contents.records[0].counter, 1);
  ASSERT_EQ(contents.torn_lines.size(), 1u);
  EXPECT_EQ(contents.torn_lines[0],
            static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1);
}

TEST_F(ExposureLogTest, RefusesFilesThatAreNotLogs) {
  {
    std::ofstream other(Path("notes.txt"));
    other << "precious notes\n";
  }
  EXPECT_THROW(ExposureLog::Open(Path("notes.txt")), InputError);
  EXPECT_EQ(Slurp(Path("notes.txt")), "precious notes\n");  // untouched
  EXPECT_THROW(ReadExposureLog(Path("missing.tsv")), InputError);

  {
    auto log = ExposureLog::Open(Path("log.tsv"));
    log.Append(Record(1, "left", 10));
  }
  {
    std::ofstream bad(Path("log.tsv"), std::ios::app);
    bad << "x\timg\tleft\tBITFT\t1\t1\t2\t3\t4\tok\t01\t5\t5\t5\tuncalibrated\n";
  }
  try {
    ReadExposureLog(Path("log.tsv"));
    ADD_FAILURE() << "bad counter accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 4);
    EXPECT_EQ(e.location().field, "counter");
  }
  // The largest int64 as a counter: reopening the log to append once overflowed its successor.
  {
    std::ofstream last(Path("last.tsv"));
    last << Slurp(Path("log.tsv")).substr(0, Slurp(Path("log.tsv")).rfind("x\t"))
         << "9223372036854775807\timg\tleft\tBITFT\t1\t1\t2\t3\t4\tok\t01\t5\t5\t5\tuncalibrated\n";
  }
  try {
    ExposureLog::Open(Path("last.tsv"));
    ADD_FAILURE() << "the largest counter accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 4);
    EXPECT_EQ(e.location().field, "counter");
    EXPECT_NE(std::string(e.what()).find("a counter below 2^63"), std::string::npos) << e.what();
  }
}

TEST_F(ExposureLogTest, OneWriterAtATime) {
  auto log = ExposureLog::Open(Path("log.tsv"));
  EXPECT_THROW(ExposureLog::Open(Path("log.tsv")), DeviceError);
  ExposureLog moved = std::move(log);
  moved.Append(Record(1, "left", 10));
  EXPECT_EQ(ReadExposureLog(Path("log.tsv")).records.size(), 1u);
}

TEST_F(ExposureLogTest, RejectsFieldsThatWouldBreakTheFormat) {
  auto log = ExposureLog::Open(Path("log.tsv"));
  ExposureRecord r = Record(1, "left", 10);
  r.image_id = "a\tb";
  EXPECT_THROW(log.Append(r), InvalidArgumentError);
}

TEST(TriggerCalibration, AppliesDelayWithItsInterval) {
  TriggerCalibration c;
  c.Set("left", {62'000'000, 3'000'000});
  const ExposureInstant left = c.Apply("left", 1'000'000'000);
  EXPECT_TRUE(left.calibrated);
  EXPECT_EQ(left.mid_ns, 1'062'000'000);
  EXPECT_EQ(left.earliest_ns, 1'059'000'000);
  EXPECT_EQ(left.latest_ns, 1'065'000'000);
  const ExposureInstant other = c.Apply("right", 1'000'000'000);
  EXPECT_FALSE(other.calibrated);
  EXPECT_EQ(other.mid_ns, 1'000'000'000);
  EXPECT_THROW(c.Set("left", {-1, 0}), InvalidArgumentError);
  EXPECT_THROW(c.Set("two words", {1, 0}), InvalidArgumentError);
}

TEST_F(ExposureLogTest, CalibrationFileRoundTripsAndReportsBadLines) {
  TriggerCalibration c;
  c.Set("left", {62'000'000, 3'000'000});
  c.Set("right", {58'500'500, 2'500'000});
  c.Save(Path("delays.txt"));
  const TriggerCalibration loaded = TriggerCalibration::Load(Path("delays.txt"));
  ASSERT_TRUE(loaded.Find("right").has_value());
  EXPECT_EQ(loaded.Find("right")->delay_ns, 58'500'500);
  EXPECT_EQ(loaded.Find("left")->uncertainty_ns, 3'000'000);

  {
    std::ofstream bad(Path("bad.txt"));
    bad << "# comment\nleft 62000 3000\nright 58000\n";
  }
  try {
    TriggerCalibration::Load(Path("bad.txt"));
    ADD_FAILURE() << "bad line accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 3);
  }
  EXPECT_THROW(TriggerCalibration::Load(Path("missing.txt")), InputError);

  // Under a host's comma-decimal global locale the file still reads "58500.5" as 58 500.5 µs
  // (a stream takes the global locale and stopped at the point).
  {
    const std::locale saved = std::locale::global(std::locale("de_DE.UTF-8"));
    const TriggerCalibration german = TriggerCalibration::Load(Path("delays.txt"));
    std::locale::global(saved);
    ASSERT_TRUE(german.Find("right").has_value());
    EXPECT_EQ(german.Find("right")->delay_ns, 58'500'500);
  }

  // A delay too large for a nanosecond count (and far beyond any trigger) is an error naming
  // the line, not undefined behaviour in the conversion.
  {
    std::ofstream huge(Path("huge.txt"));
    huge << "left 62000 3000\nright 1e300 10\n";
  }
  try {
    TriggerCalibration::Load(Path("huge.txt"));
    ADD_FAILURE() << "a delay of 1e300 µs accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 2);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("at most"));
  }
}

}  // namespace
}  // namespace rtcal::capture
