// Fuzz target: the panel layout file (rtcal/io/panel_layout.h), rings × sectors or panels one by one.
#include "rtcal/io/panel_layout.h"

#include "fuzz_support.h"

void rtcal::fuzz::ReadFuzzedFile(const std::filesystem::path& path) {
  rtcal::io::ReadPanelLayout(path);
}
