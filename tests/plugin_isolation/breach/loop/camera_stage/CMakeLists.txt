# Test fixture of cmake/check_plugin_includes.cmake: a plugin folder (never built).
