#pragma once
// Running a command-line program from a test: its exit code and what it printed.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace rtcal::testing {

// Runs `program args` (args already quoted for the shell) with stdout and stderr sent to files in
// `dir`; returns the exit code (−1 when it did not exit) and the two texts in *out and *err.
inline int RunCommand(const std::string& program, const std::string& args,
                      const std::filesystem::path& dir, std::string* out, std::string* err) {
  const std::string command = "'" + program + "' " + args + " >'" + (dir / "stdout").string() +
                              "' 2>'" + (dir / "stderr").string() + "'";
  const int status = std::system(command.c_str());
  for (auto [file, text] : {std::pair{"stdout", out}, std::pair{"stderr", err}}) {
    std::ifstream in(dir / file);
    std::stringstream s;
    s << in.rdbuf();
    *text = s.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace rtcal::testing
