# Shared libraries: each subfolder builds one static library used by plugins and tools.
pushflow_add_subfolders()
