// Compiled with illum_core's include root only: core may not see io's headers (the layers are
// enforced by the build, cmake/IllumLayers.cmake). The test passes when this does not compile.
#include "core/text.h"
#include "io/scene_toml.h"
