# One plugin per subfolder (see plugins/CMakeLists.txt).
pushflow_add_subfolders()
