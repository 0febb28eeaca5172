// rtcal_capture: fires camera exposures through USB relay boards and keeps the exposure log.
// All the work is in the library (rtcal/capture); this only parses, prints and exits.

#include <iostream>
#include <string>
#include <vector>

#include "capture_cli.h"
#include "run_guarded.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv, argv + argc);
  return rtcal::app::RunGuarded(
      "rtcal_capture", [&] { return rtcal::app::RunCaptureCli(args, std::cout, std::cerr); },
      std::cerr);
}
