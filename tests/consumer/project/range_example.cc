// Range example: how range-instrumentation software links rtcal for multi-station triangulation.
// Built against the installed package (find_package(rtcal)) and run by ctest as part of
// consumer/find_package with the installed example range, share/rtcal/calib/range/range.yaml:
//
//     rtcal_range_example PREFIX/share/rtcal/calib/range/range.yaml
//
// It reads the stations and the radar track from the range file, then works through the API
// alone: a RangeSession, per-epoch intersections, the smoothed track, the radar's evaluation —
// and two threads triangulating on the same const session at once.
#include <cmath>
#include <iostream>
#include <thread>

#include <rtcal/core/error.h>
#include <rtcal/core/units.h>
#include <rtcal/range/range.h>
#include <rtcal/range/range_file.h>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: rtcal_range_example RANGE_FILE\n";
    return 2;
  }
  try {
    // The file gives the stations; a program with its own data fills the same structs.
    const rtcal::range::RangeJob job = rtcal::range::ReadRangeFile(argv[1]);
    rtcal::range::RangeSession session(job.site_origin);
    for (const rtcal::range::TheodoliteStation& t : job.theodolites) session.AddTheodolite(t);
    for (const rtcal::range::CameraStationInput& c : job.cameras) {
      const rtcal::orient::ResectionResult r = session.AddCameraByResection(c.station, c.control);
      std::cout << c.station.id << ": resection sigma0 " << r.summary.sigma0 << '\n';
    }

    // const methods are thread-safe on one instance: two threads, one session.
    rtcal::range::Track first, second;
    std::thread a([&] { first = session.Triangulate(job.track); });
    std::thread b([&] { second = session.Triangulate(job.track); });
    a.join();
    b.join();
    if (first.points.size() != second.points.size() || first.points.empty() ||
        first.points.back().position_in_site != second.points.back().position_in_site) {
      std::cerr << "concurrent triangulations differ\n";
      return 1;
    }

    const rtcal::range::SmoothedTrack smoothed = session.Smooth(first, job.smoothing);
    const rtcal::range::SmoothedPoint& last = smoothed.points.back();
    const rtcal::geo::Geodetic where = session.GeodeticFromSite(last.position_in_site);
    std::cout << first.points.size() << " epochs; last at " << where.latitude_rad / rtcal::kDegree
              << " deg N, " << where.longitude_rad / rtcal::kDegree << " deg E, " << where.height_m
              << " m, speed " << last.velocity_in_site.norm() << " m/s\n";
    std::cout << "relative precision 1 : " << rtcal::range::TrackRelativePrecision(first).median
              << '\n';

    const rtcal::range::Evaluation radar = session.Evaluate(smoothed, job.instruments.at(0));
    for (const rtcal::range::ComponentBias& c : radar.components) {
      std::cout << radar.instrument_id << ' ' << c.name << " bias " << c.bias << " +- "
                << c.standard_error << ' ' << c.unit << (c.significant ? " (significant)" : "")
                << '\n';
    }
    // The errors cross the library boundary with their types.
    try {
      rtcal::range::RangeSession empty(job.site_origin);
      empty.Triangulate();
      std::cerr << "an empty session triangulated\n";
      return 1;
    } catch (const rtcal::GeometryError&) {
    }
    return 0;
  } catch (const rtcal::Error& e) {
    std::cerr << "rtcal error: " << e.what() << '\n';
    return 1;
  }
}
