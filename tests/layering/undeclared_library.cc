// Compiled as a source of geo, which does not link OpenCV: OpenCV's headers are not on its path.
#include <opencv2/core.hpp>
