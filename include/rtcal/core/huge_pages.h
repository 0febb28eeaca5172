#pragma once

/// \file
/// Large buffers backed by huge pages where the system allows it.
///
/// The first write to a fresh 4 KiB page of memory is a page fault; on the virtual machines rtcal
/// is measured on one costs about 9 µs, so that merely filling 100 MB — the results of a surface
/// fit of 10⁶ points — takes 0.2 s, more than the fit's arithmetic. A transparent huge page (2 MiB)
/// costs one fault for 512 small ones. Linux backs memory with huge pages only where asked when its
/// policy is "madvise" (the default of Debian's kernels), so the passes over millions of points
/// ask for it on their large buffers before first writing them. Elsewhere, or below 2 MiB, the
/// request does nothing; it never changes what the memory holds.

#include <cstddef>
#include <vector>

#include "rtcal/export.h"

namespace rtcal {

/// Asks for huge pages behind the whole pages of [data, data + bytes). Call before first writing
/// them; a no-op where the system has no such advice.
RTCAL_EXPORT void AdviseHugePages(void* data, std::size_t bytes);

/// `vector` resized to `size` copies of `value`, its storage advised first when it is new.
template <typename T>
void AssignLarge(std::vector<T>& vector, std::size_t size, const T& value = T()) {
  if (vector.capacity() < size) {
    std::vector<T>().swap(vector);
    vector.reserve(size);
    AdviseHugePages(vector.data(), size * sizeof(T));
  }
  vector.assign(size, value);
}

/// `vector` resized to `size` default-constructed elements, its storage advised first when it is
/// new: for element types whose default constructor leaves them unwritten (Eigen's fixed-size
/// matrices), so that the threads that then fill the elements are the first to touch their pages
/// (a serial fill of zeros first would fault every page on one thread).
template <typename T>
void ResizeLarge(std::vector<T>& vector, std::size_t size) {
  if (vector.capacity() < size) {
    std::vector<T>().swap(vector);
    vector.reserve(size);
    AdviseHugePages(vector.data(), size * sizeof(T));
  }
  vector.resize(size);
}

}  // namespace rtcal
