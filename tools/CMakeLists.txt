# Every subfolder with a CMakeLists.txt is one tool (the `pushflow` CLI, trainers, dataset and metrics tools).
pushflow_add_subfolders()
