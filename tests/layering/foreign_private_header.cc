// Compiled as a source of surface: another module's private header is not on its include path.
#include "io/project_tables.h"
