#pragma once

/// \file
/// The look-up of an element by one of its fields, for the lists that keep cameras, images,
/// points and epochs in their order and name them by id:
///
///     const io::ProjectCamera* camera = FindBy(project.cameras, &io::ProjectCamera::id, id);
///     if (!camera) …;

#include <algorithm>
#include <iterator>

namespace rtcal {

/// The first element of `items` whose `member` equals `value`, or null.
template <typename Items, typename Member, typename Value>
auto FindBy(Items& items, Member member, const Value& value) {
  const auto it = std::find_if(std::begin(items), std::end(items),
                               [&](const auto& item) { return item.*member == value; });
  return it == std::end(items) ? nullptr : &*it;
}

}  // namespace rtcal
