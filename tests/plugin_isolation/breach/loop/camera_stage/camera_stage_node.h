#pragma once
// Test fixture of check_plugin_includes.cmake: a plugin header that another plugin reaches into.
inline int camera_stage_value() { return 1; }
