// Compiled as a source of surface, which links Eigen and Ceres only: OpenCV's headers are not on
// its include path.
#include <opencv2/core.hpp>
