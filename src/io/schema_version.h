#pragma once

// The schema-version check of the YAML readers of the main job's formats (private header).

#include <string>

#include <fmt/format.h>

#include "rtcal/io/yaml_field.h"

namespace rtcal::io {

// Fails at `root[key]` unless it is the whole number `version`: "rtcal_project must be 1 (the
// schema this rtcal reads), got 2".
inline void RequireSchemaVersion(const Field& root, const std::string& key, int version) {
  const Field field = root[key];
  const int found = field.Int(fmt::format("the schema version {}", version).c_str());
  if (found != version) {
    field.Fail(fmt::format("must be {} (the schema this rtcal reads), got {}", version, found));
  }
}

}  // namespace rtcal::io
