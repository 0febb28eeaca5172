// The bundled simulated range (calib/range): read from its files as a user would, triangulated,
// smoothed and evaluated; the relative precision of the network as 1 : N and the radar's known
// bias.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/range/range_file.h"
#include "rtcal/range/range_simulation.h"

#include "edited_copy.h"

namespace rtcal::range {
namespace {

namespace fs = std::filesystem;

const fs::path kExample = fs::path(RTCAL_SOURCE_DIR) / "calib" / "range";

TEST(RangeExample, FilesRunAndGiveTheNetworksRelativePrecision) {
  const RangeJob job = ReadRangeFile(kExample / "range.yaml");
  ASSERT_EQ(job.theodolites.size(), 2u);
  ASSERT_EQ(job.cameras.size(), 2u);
  ASSERT_EQ(job.instruments.size(), 1u);
  ASSERT_FALSE(job.truth.empty());
  // T2 is given in UTM, so its position went through GeographicLib's UTM as well.
  EXPECT_EQ(job.theodolites[1].position.system, SurveyedPosition::System::kUtmUps);
  const RangeRun run = RunRangeJob(job);
  ASSERT_TRUE(run.smoothed && run.truth && run.smoothed_truth);
  EXPECT_GT(run.track.points.size(), 500u);
  int interpolated = 0;
  for (const TrackPoint& p : run.track.points) interpolated += p.interpolated;
  EXPECT_GT(interpolated, 0);  // T2 and C2 are not simultaneous with the epochs

  // The relative precision: computed, recorded, not compared with a number no code computed.
  const double n = run.precision.median;
  EXPECT_TRUE(std::isfinite(n) && n > 1.0);
  EXPECT_GT(run.smoothed_precision->median, n);  // smoothing averages the random part down
  RecordProperty("relative_precision_per_epoch_1_to_N", std::to_string(n));
  RecordProperty("relative_precision_smoothed_1_to_N",
                 std::to_string(run.smoothed_precision->median));
  std::printf(
      "calib/range: relative precision 1 : %.0f per epoch (worst 1 : %.0f, best 1 : %.0f), "
      "1 : %.0f smoothed; against the truth RMS %.4f m (predicted %.4f m), smoothed "
      "%.4f m (predicted %.4f m)\n",
      n, run.precision.worst, run.precision.best, run.smoothed_precision->median,
      run.truth->rms_error_m, run.truth->rms_predicted_m, run.smoothed_truth->rms_error_m,
      run.smoothed_truth->rms_predicted_m);

  // The radar's bias, known from the scenario that generated the files, within three of its
  // standard errors (a 99.7 % check of one realisation; TrackMonteCarlo checks the standard
  // error itself over many).
  const RangeScenario scenario = ReadRangeScenario(kExample.parent_path() / "range.yaml");
  const Evaluation& radar = run.evaluations.front();
  for (int axis = 0; axis < 3; ++axis) {
    const ComponentBias& c = radar.components[axis];
    std::printf("  radar %s bias %.4g ± %.2g %s (true %.4g)\n", c.name.c_str(), c.bias,
                c.standard_error, c.unit.c_str(), scenario.instrument->bias[axis]);
    EXPECT_LT(std::abs(c.bias - scenario.instrument->bias[axis]), 3.0 * c.standard_error) << c.name;
    EXPECT_TRUE(c.significant) << c.name;  // the bias is many standard errors from zero
  }

  const fs::path out = fs::temp_directory_path() / "rtcal-range-example-test";
  fs::remove_all(out);
  const std::vector<fs::path> written = WriteRangeReport(job, run, out);
  for (const char* name :
       {"report.md", "track.csv", "plan.svg", "errors-radar.svg", "evaluation-radar.csv"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  EXPECT_EQ(written.size(), 5u);
  fs::remove_all(out);
}

TEST(RangeExample, SimulationRegeneratesTheCommittedFiles) {
  // The committed range files are the scenario's simulation with its seed: regenerating them
  // gives the same tables, byte for byte.
  // C1's exposure log (one fsync per record, by design of capture::ExposureLog) is left out to
  // keep the test fast; its tables are compared instead (C1.csv then holds times, not ids).
  RangeScenario scenario = ReadRangeScenario(kExample.parent_path() / "range.yaml");
  for (SimulatedStation& s : scenario.stations) s.exposure_log = false;
  const fs::path out = fs::temp_directory_path() / "rtcal-range-regenerate-test" / "range";
  fs::remove_all(out.parent_path());
  WriteSimulatedRange(scenario, SimulateRange(scenario, scenario.seed), out);
  for (const char* name : {"T1.csv", "T2.csv", "C2.csv", "C1-control.csv", "C2-control.csv",
                           "radar.csv", "truth.csv"}) {
    std::ifstream a(out / name), b(kExample / name);
    const std::string generated((std::istreambuf_iterator<char>(a)), {});
    const std::string committed((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(generated, committed) << name;
  }
  fs::remove_all(out.parent_path());
}

TEST(RangeFile, MissingAndWrongFieldsNameTheFileAndField) {
  const fs::path dir = fs::temp_directory_path() / "rtcal-range-file-test";
  fs::create_directories(dir);
  const fs::path file = dir / "range.yaml";
  {
    std::ofstream f(file);
    f << "rtcal_range: 1\nunits: {length: ft, angle: deg, time: s}\n";
  }
  try {
    ReadRangeFile(file);
    ADD_FAILURE() << "feet were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().field, "units.length");
    EXPECT_EQ(e.location().line, 2);
  }
  fs::remove_all(dir);
}

TEST(RangeFile, BadRowsAndRepeatedIdsNameFileLineAndField) {
  // A copy of the example with one thing broken: refused where it is, not carried into the track
  // as NaN or a wrapped angle (an elevation of 1e23° once gave -nan in track.csv, 400° an RMS of
  // 1.9e19 m), nor reported later by the station model with a 0-based sample index and no file,
  // nor (a repeated control id) taken silently.
  const fs::path root = fs::temp_directory_path() / "rtcal-range-domain-test";
  const fs::path dir = root / "range";  // beside a copy of calib/cameras, as in the checkout
  struct Case {
    const char* file;
    const char* find;
    const char* replace;
    const char* field;
    int line;
    const char* message;
  };
  for (const Case& c :
       {Case{"T1.csv", ",2.8888200322\n", ",1e23\n", "elevation_deg", 3, "is outside ["},
        Case{"T1.csv", "0.05,357.674632538,", "0.05,400,", "azimuth_deg", 3, "is outside ["},
        Case{"radar.csv", ",7639.23986382\n", ",-7639.2\n", "range_m", 3, "is outside ["},
        Case{"radar.csv", "0.137,340.650293022,2.3808959461,", "0.137,340.650293022,91,",
             "elevation_deg", 3, "is outside ["},
        Case{"T1.csv", "0.05,357.674632538,", "0,357.674632538,", "time_s", 3,
             "is not after the previous row's 0 s"},
        Case{"radar.csv", "0.137,340.650293022,", "0.037,340.650293022,", "time_s", 3,
             "is not after the previous row's"},
        Case{"C1-control.csv", "\nC1-2,", "\nC1-1,", "id", 3,
             "control point 'C1-1' is given twice"},
        Case{"range.yaml", "id: T2\n", "id: T1\n", "stations[1].id", 17,
             "station or instrument id 'T1' is given twice"},
        // 1e12 ns − (1 − 2⁶³ ns) overflowed the 64-bit difference (UB).
        Case{"range.yaml", "exposure_log_origin_ns: 1000000000000",
             "exposure_log_origin_ns: -9223372036854775807", "stations[2].exposure_log_origin_ns",
             33, "is too far from image 'C1-00001''s exposure at 1000000000000 ns"}}) {
    fs::remove_all(root);
    fs::create_directories(dir);
    fs::copy(kExample, dir, fs::copy_options::recursive);
    fs::copy(kExample.parent_path() / "cameras", root / "cameras", fs::copy_options::recursive);
    test::WriteEditedCopy(dir / c.file, dir / c.file, c.find, c.replace);
    try {
      ReadRangeFile(dir / "range.yaml");
      ADD_FAILURE() << c.replace << " in " << c.file << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(fs::path(e.location().file).filename().string(), c.file) << e.what();
      EXPECT_EQ(e.location().line, c.line) << e.what();
      EXPECT_EQ(e.location().field, c.field) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  fs::remove_all(root);
}

}  // namespace
TEST(RangeScenario, RunawayRatesAndCountsAreRefusedAtTheirField) {
  // A scenario whose rate, duration or control count would simulate for hours (or overflow the
  // sample index) is refused where the number is, before anything is simulated.
  const fs::path root = fs::temp_directory_path() / "rtcal-range-scenario-bounds-test";
  using Case = test::RefusedEdit;
  for (const Case& c : {
           Case{"rate_hz: 20, time_offset_s: 0.0, sigma", "rate_hz: 1e9, time_offset_s: 0.0, sigma",
                "stations[0].rate_hz", "samples over the target's 30 s"},
           Case{"time_offset_s: 0.0, sigma", "time_offset_s: -1e9, sigma", "stations[0].rate_hz",
                "at most 1000000"},
           Case{"control_points: 10,\n     control_distance_m: [300.0, 1200.0], exposure_log",
                "control_points: 2000000000,\n     control_distance_m: [300.0, 1200.0], "
                "exposure_log",
                "stations[2].control_points", "must be at most 10000"},
           Case{"rate_hz: 10\n  time_offset_s: 0.037", "rate_hz: 1e7\n  time_offset_s: 0.037",
                "instrument.rate_hz", "at most 1000000"},
           Case{"truth_rate_hz: 100\n", "truth_rate_hz: 1e6\n", "truth_rate_hz", "at most 1000000"},
           Case{"truth_rate_hz: 100\n", "", "target.duration_s", "1e+08 samples"},
           Case{"duration_s: 30.0", "duration_s: 1e7", "target.duration_s",
                "must be at most 1000000 s"},
       }) {
    fs::remove_all(root);
    fs::create_directories(root);
    fs::copy(kExample.parent_path() / "cameras", root / "cameras", fs::copy_options::recursive);
    const fs::path file = root / "range.yaml";
    const int line =
        test::WriteEditedCopy(kExample.parent_path() / "range.yaml", file, c.find, c.replace);
    const bool truth_rate_removed = std::string(c.replace).empty();
    if (truth_rate_removed) {
      // Without a truth rate (100 Hz by default), a long duration is refused at the duration.
      test::WriteEditedCopy(file, file, "duration_s: 30.0", "duration_s: 1e6");
    }
    try {
      ReadRangeScenario(file);
      ADD_FAILURE() << c.replace << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.location().field, c.field) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      if (!truth_rate_removed) {
        EXPECT_EQ(e.location().line, line) << e.what();
      }
    }
  }
  fs::remove_all(root);

  // A scenario built in memory has not been through the reader: the simulation refuses the same
  // rate itself.
  RangeScenario scenario = ReadRangeScenario(kExample.parent_path() / "range.yaml");
  scenario.stations[0].rate_hz = 1e9;
  EXPECT_THROW(SimulateRange(scenario, scenario.seed), InvalidArgumentError);
}

}  // namespace rtcal::range
