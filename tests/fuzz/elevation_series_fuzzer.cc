// Fuzz target: the elevation-series file (rtcal/io/elevation_series_file.h); its surveys name the
// bundled 1959 surface job, which the fuzzed file sits beside in the copy of calib/.
#include "rtcal/io/elevation_series_file.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::io::ReadElevationSeriesFile(path);
}
