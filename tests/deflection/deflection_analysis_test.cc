#include "rtcal/deflection/deflection_analysis.h"

#include <cmath>

#include <gtest/gtest.h>

#include "rtcal/core/statistics.h"
#include "rtcal/core/units.h"
#include "rtcal/deflection/deflection_report.h"
#include "rtcal/deflection/epoch_set.h"
#include "rtcal/deflection/wing_simulation.h"
#include "rtcal/io/text_table.h"

#include "wing_test_util.h"

namespace rtcal::deflection {
namespace {

using testing::TestScenario;
using testing::TrueDisplacements;

// One simulated load case against the reference: the deflections are found, within their
// standard errors, and the undeflected control stays congruent.
TEST(DeflectionAnalysis, RecoversSimulatedDeflectionsWithinTheirStandardErrors) {
  const SimulatedWing wing = SimulateWing(TestScenario({{"ref", 0.0}, {"P", -1.0e-3}}, 11));
  const DeflectionAnalysis analysis = AnalyseDeflection(wing.set);
  ASSERT_EQ(analysis.comparisons.size(), 1u);
  const EpochComparison& comparison = analysis.comparisons.front();
  EXPECT_TRUE(comparison.congruence.congruent) << comparison.congruence.f_statistic;
  EXPECT_TRUE(comparison.congruence.moved.empty());
  const auto truth = TrueDisplacements(wing, 1);
  double sum_w2 = 0.0;
  int n = 0;
  int displaced_tip = 0;
  for (const PointDisplacement& d : comparison.points) {
    const Eigen::Vector3d error = d.displacement_m - truth.at(d.point_id);
    const Eigen::Vector3d sigma = d.StandardErrors();
    for (int axis = 0; axis < 3; ++axis) {
      // 4σ per coordinate: with ~120 coordinates one beyond 4σ has a probability below 1 %.
      EXPECT_LT(std::abs(error[axis]), 4.0 * sigma[axis]) << d.point_id << " axis " << axis;
      sum_w2 += error[axis] * error[axis] / (sigma[axis] * sigma[axis]);
      ++n;
    }
    // The two outer rows deflect by 0.78 mm or more, above 8σ of a displacement: every one
    // must be displaced (the test's power there is 1 to many digits).
    if (truth.at(d.point_id).z() < -0.7e-3) {
      EXPECT_TRUE(d.significant) << d.point_id;
      ++displaced_tip;
    }
  }
  EXPECT_EQ(displaced_tip, 10);
  // Mean squared standardised error ≈ 1: its χ²(n)/n 99.9 % interval.
  const double mean_w2 = sum_w2 / n;
  EXPECT_GT(mean_w2, ChiSquareQuantile(0.0005, n) / n);
  EXPECT_LT(mean_w2, ChiSquareQuantile(0.9995, n) / n);
}

// Epoch and point ids are free text: displacements.csv quotes one with a comma, a quote or a
// leading '#', so that io's reader gives every row its twelve fields and the ids as they were.
TEST(DeflectionReport, DisplacementsCsvReadsBackWithIdsThatNeedQuoting) {
  const SimulatedWing wing = SimulateWing(TestScenario({{"ref", 0.0}, {"P", -1.0e-3}}, 11));
  DeflectionAnalysis analysis = AnalyseDeflection(wing.set);
  ASSERT_EQ(analysis.comparisons.size(), 1u);
  EpochComparison& comparison = analysis.comparisons.front();
  ASSERT_FALSE(comparison.points.empty());
  const std::string epoch = "P, 1 g";
  const std::string point = "#tip \"left\"";
  for (EpochSummary& summary : analysis.epochs) {
    if (summary.id == comparison.epoch_id) summary.id = epoch;
  }
  comparison.epoch_id = epoch;
  comparison.points.front().point_id = point;
  std::string csv;
  for (const report::OutputFile& file : DeflectionReportFiles(analysis)) {
    if (file.name == "displacements.csv") csv = file.content;
  }
  ASSERT_FALSE(csv.empty());
  const io::TextTable table = io::ParseTextTable(csv, "displacements.csv", "displacements");
  ASSERT_EQ(table.columns.size(), 12u);
  ASSERT_EQ(table.rows.size(), comparison.points.size());
  for (const io::TextTable::Row& row : table.rows) {
    ASSERT_EQ(row.fields.size(), 12u) << row.line;
    EXPECT_EQ(row.fields[0], epoch);
  }
  EXPECT_EQ(table.rows.front().fields[1], point);
  EXPECT_NEAR(table.Number(table.rows.front(), 4) * 1e-3,
              comparison.points.front().displacement_m.z(), 1e-9);  // dz_mm to 6 decimals
}

TEST(DeflectionAnalysis, CongruenceTestCatchesAndLocalisesAMovedControlPoint) {
  WingScenario scenario = TestScenario({{"ref", 0.0}, {"P", -0.5e-3}}, 12);
  // 1 mm up, a corner of the board that lifted: ~10σ of a control point's height difference
  // between two free networks, which raises the global statistic's mean (h = 77) by ~100.
  scenario.moved_control.push_back({"P", "G1-5", Eigen::Vector3d(0.0, 0.0, 1.0e-3)});
  const SimulatedWing wing = SimulateWing(scenario);
  const DeflectionAnalysis analysis = AnalyseDeflection(wing.set);
  const CongruenceTest& test = analysis.comparisons.front().congruence;
  EXPECT_FALSE(test.congruent) << test.f_statistic << " ≤ " << test.critical;
  ASSERT_EQ(test.moved.size(), 1u);
  EXPECT_EQ(test.moved.front(), "G1-5");
  EXPECT_LE(
      test.remaining_f_statistic,
      FisherQuantile(1.0 - analysis.alpha, test.remaining_degrees_of_freedom, test.redundancy));
  EXPECT_EQ(test.stable.size() + 1, static_cast<std::size_t>(test.control_points));
  EXPECT_NE(analysis.comparisons.front().datum.find("G1-5"), std::string::npos);
}

TEST(DeflectionAnalysis, DynamicSeriesTakesTimesAndSimultaneityFromTheLog) {
  WingScenario scenario = TestScenario({{"ref", 0.0}, {"P", -0.5e-3}}, 13, true);
  scenario.dynamic->samples = 3;
  const SimulatedWing wing = SimulateWing(scenario);
  const DeflectionAnalysis analysis = AnalyseDeflection(wing.set);
  ASSERT_EQ(analysis.series.size(), 3u);
  ASSERT_TRUE(analysis.simultaneity.has_value());
  for (std::size_t i = 0; i < analysis.series.size(); ++i) {
    const SeriesSample& sample = analysis.series[i];
    // The log's instants: pair i's first exposure at i·interval, its second Δt later.
    const double dt = 1e-9 * static_cast<double>(wing.exposures[2 * i + 1].instant.mid_ns -
                                                 wing.exposures[2 * i].instant.mid_ns);
    EXPECT_NEAR(sample.simultaneity_s, dt, 1e-12);
    EXPECT_NEAR(sample.time_s,
                i * scenario.dynamic->interval_s + 0.5 * dt -
                    0.5 * (1e-9 * static_cast<double>(wing.exposures[1].instant.mid_ns -
                                                      wing.exposures[0].instant.mid_ns)),
                1e-9);
    ASSERT_FALSE(analysis.series_points.empty());
    // The tip row's deflection is the truth's of the first exposure within 4σ plus the motion
    // during Δt (the bound the analysis states).
    const auto truth = TrueDisplacements(wing, 2 + i);
    for (std::size_t p = 0; p < analysis.series_points.size(); ++p) {
      const double true_dz = truth.at(analysis.series_points[p]).z();
      EXPECT_LT(std::abs(sample.dz_m[p] - true_dz),
                4.0 * sample.sigma_m[p] + analysis.simultaneity->error_bound_m)
          << sample.epoch_id << " " << analysis.series_points[p];
    }
  }
  EXPECT_NEAR(analysis.simultaneity->error_bound_m,
              analysis.simultaneity->max_speed_m_per_s * analysis.simultaneity->max_offset_s,
              1e-15);
}

// One gross blunder in a load epoch (a point's x off by 24 mm in one image of the stereo pair):
// mostly x-parallax, so it moves the point along its ray by decimetres and tilts the pair. The
// epoch's σ0 hardly rises (its χ² test passes), but its w-test is far beyond the family-wise
// critical value: snooping removes the point, and every other displacement stays within its
// standard errors. Without snooping the analysis warns of the residual it left.
TEST(DeflectionAnalysis, ABlunderInOneEpochIsRemovedNotReportedAsADisplacement) {
  SimulatedWing wing = SimulateWing(TestScenario({{"ref", 0.0}, {"P", -1.0e-3}}, 14));
  Epoch& loaded = wing.set.epochs[1];
  io::ProjectImage& image = loaded.project.images.back();
  ASSERT_FALSE(image.points.empty());
  const std::string blundered = image.points.front().point_id;
  image.points.front().xy.x() += 24e-3;

  const DeflectionAnalysis analysis = AnalyseDeflection(wing.set);
  const EpochSummary& summary = analysis.epochs[1];
  ASSERT_FALSE(summary.removed.empty());
  EXPECT_NE(summary.removed.front().description.find(blundered), std::string::npos)
      << summary.removed.front().description;
  EXPECT_EQ(summary.dropped_points, std::vector<std::string>{blundered});
  ASSERT_EQ(analysis.warnings.size(), 1u);
  EXPECT_NE(analysis.warnings.front().find(blundered), std::string::npos);
  const EpochComparison& comparison = analysis.comparisons.front();
  const auto truth = TrueDisplacements(wing, 1);
  for (const PointDisplacement& d : comparison.points) {
    EXPECT_NE(d.point_id, blundered);
    const Eigen::Vector3d error = d.displacement_m - truth.at(d.point_id);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_LT(std::abs(error[axis]), 4.0 * d.StandardErrors()[axis]) << d.point_id;
    }
  }

  EpochSet unscreened = wing.set;
  unscreened.analysis.data_snooping = false;
  const DeflectionAnalysis blind = AnalyseDeflection(unscreened);
  EXPECT_TRUE(blind.epochs[1].removed.empty());
  ASSERT_EQ(blind.warnings.size(), 1u);
  EXPECT_NE(blind.warnings.front().find("beyond the family-wise critical value"),
            std::string::npos);
  EXPECT_NE(blind.warnings.front().find(blundered), std::string::npos) << blind.warnings.front();

  // A project that snoops itself keeps its level; one too strict for this blunder (|w| 6.6
  // against 6.8 at 1e-11) leaves it, and the warning says whose level that was.
  EpochSet strict = wing.set;
  strict.epochs[1].project.adjustment.data_snooping.enabled = true;
  strict.epochs[1].project.adjustment.data_snooping.alpha = 1e-11;
  const DeflectionAnalysis own = AnalyseDeflection(strict);
  EXPECT_TRUE(own.epochs[1].removed.empty());
  ASSERT_EQ(own.warnings.size(), 1u);
  EXPECT_NE(own.warnings.front().find("the project's own data snooping at α0 = 1e-11 kept it"),
            std::string::npos)
      << own.warnings.front();
}

// The bundled example: the plugs' heights within their predicted precision.
TEST(DeflectionAnalysis, BundledExamplePlugHeightsWithinPredictedPrecision) {
  EpochSet set = ReadEpochSet(RTCAL_SOURCE_DIR "/calib/wing/epochs.yaml");
  // The static epochs suffice for the plugs (the dynamic ones are the CLI test's).
  set.epochs.erase(std::remove_if(set.epochs.begin(), set.epochs.end(),
                                  [](const Epoch& e) { return e.exposure.has_value(); }),
                   set.epochs.end());
  const DeflectionAnalysis analysis = AnalyseDeflection(set);
  ASSERT_EQ(analysis.plugs.size(), 3 * set.epochs.size());
  for (const PlugCheck& plug : analysis.plugs) {
    EXPECT_TRUE(plug.within) << plug.epoch_id << " " << plug.point_id << " w " << plug.w;
    EXPECT_GT(plug.sigma_m, 0.0);
    EXPECT_LT(plug.sigma_m, 0.1e-3);  // the design's ~40 µm, far below the plugs' steps
  }
}

}  // namespace
}  // namespace rtcal::deflection
