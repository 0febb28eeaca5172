// Compiled as a source of adjust: its own private header and a public header of a module it
// depends on are on its include path. The control for the probes that must not compile.
#include "rtcal/camera/collinearity_model.h"

#include "adjust/datum.h"
