#include "rtcal/image_codecs/image_codecs.h"

#include <filesystem>
#include <mutex>

#include <dlfcn.h>
#include <fmt/format.h>

#include "rtcal/core/error.h"

#include "image_codecs/plugin_interface.h"

namespace rtcal::image_codecs {
namespace {

struct Plugin {
  RtcalImageDecode decode = nullptr;
  RtcalImageEncode encode = nullptr;
};

// The directory librtcal itself was loaded from: the plug-in is installed and built beside it.
std::filesystem::path OwnDirectory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&OwnDirectory), &info) == 0 || info.dli_fname == nullptr) {
    return {};
  }
  return std::filesystem::path(info.dli_fname).parent_path();
}

Plugin Open() {
  const std::filesystem::path beside = OwnDirectory() / internal::kPluginFile;
  void* handle = dlopen(beside.c_str(), RTLD_NOW | RTLD_LOCAL);
  std::string reason = handle == nullptr ? dlerror() : "";
  // Elsewhere on the loader's path, for a librtcal copied without it.
  if (handle == nullptr) handle = dlopen(internal::kPluginFile, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw InternalError(
        fmt::format("cannot load {} (rtcal's image codecs, installed beside "
                    "librtcal): {}",
                    beside.string(), reason));
  }
  Plugin plugin;
  plugin.decode = reinterpret_cast<RtcalImageDecode>(dlsym(handle, internal::kDecodeSymbol));
  plugin.encode = reinterpret_cast<RtcalImageEncode>(dlsym(handle, internal::kEncodeSymbol));
  if (plugin.decode == nullptr || plugin.encode == nullptr) {
    throw InternalError(fmt::format("{} lacks {} or {}: not the plug-in of this librtcal",
                                    beside.string(), internal::kDecodeSymbol,
                                    internal::kEncodeSymbol));
  }
  return plugin;  // the handle stays open for the life of the process
}

const Plugin& Loaded() {
  static std::mutex mutex;
  static Plugin plugin;
  const std::lock_guard<std::mutex> lock(mutex);
  if (plugin.decode == nullptr) plugin = Open();  // a failed load is tried again next time
  return plugin;
}

constexpr std::size_t kMessageSize = 512;

}  // namespace

bool Decode(const std::vector<char>& bytes, int flags, cv::Mat* image, std::string* error) {
  char message[kMessageSize] = "";
  if (Loaded().decode(bytes.data(), bytes.size(), flags, image, message, kMessageSize) != 0) {
    return true;
  }
  *error = message;
  return false;
}

bool Encode(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>* bytes,
            std::string* error) {
  char message[kMessageSize] = "";
  if (Loaded().encode(extension.c_str(), &image, bytes, message, kMessageSize) != 0) return true;
  *error = message;
  return false;
}

}  // namespace rtcal::image_codecs
