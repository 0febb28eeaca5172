#include "rtcal/targets/image_targets.h"

#include <map>

#include <fmt/format.h>

#include "rtcal/core/error.h"

namespace rtcal::targets {

ImageTargets MeasureTargets(const GreyImage& image, const TargetField& field,
                            const TagDetector& detector) {
  if (detector.options().family != field.family) {
    throw InvalidArgumentError("detector family", "the target field's '" + field.family + "'",
                               "'" + detector.options().family + "'");
  }
  const std::vector<TagDetection> tags = detector.Detect(image);
  ImageTargets out;
  out.tags_detected = static_cast<int>(tags.size());
  for (const auto& tag : tags) out.tag_quads_px.push_back(tag.corners_px);
  if (tags.empty()) {
    out.warnings.push_back(fmt::format("no {} tags found", field.family));
    return out;
  }
  std::map<int, std::vector<const TagDetection*>> by_id;
  for (const auto& tag : tags) by_id[tag.id].push_back(&tag);
  for (const auto& [id, seen] : by_id) {
    if (seen.size() > 1) {
      std::string where;
      for (const TagDetection* t : seen)
        where += fmt::format("{}({:.1f}, {:.1f})", where.empty() ? "" : ", ", t->centre_px.x(),
                             t->centre_px.y());
      out.warnings.push_back(fmt::format(
          "tag {} is seen {} times (at px {}): ambiguous, all left out", id, seen.size(), where));
      continue;
    }
    const std::optional<FieldTag> entry = field.Tag(id);
    if (!entry) {
      out.warnings.push_back(fmt::format("tag {} is not in the target field: left out", id));
      continue;
    }
    const TagDetection& tag = *seen.front();
    if (field.measure != TagFeatures::kCorners)
      out.points.push_back({entry->centre_point, id, -1, tag.centre_px, tag.centre_sigma_px});
    if (field.measure != TagFeatures::kCentre) {
      for (int k = 0; k < 4; ++k)
        out.points.push_back({entry->corner_points[k], id, k, tag.corners_px[k], tag.sigma_px});
    }
  }
  return out;
}

}  // namespace rtcal::targets
