// Compiled as a source of surface, which does not depend on orient: orient's public headers are
// not on its include path.
#include "rtcal/orient/resection.h"
