// Test fixture of check_plugin_includes.cmake: the breach it must report, another plugin's header by relative path.
#include "../camera_stage/camera_stage_node.h"

int vision_stage_value() { return camera_stage_value(); }
