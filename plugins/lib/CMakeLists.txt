# Shared libraries: each subfolder builds one static library used by plugins and tools, all on one scheme:
# folder plugins/lib/<lib>, target pushflow_<lib> with the alias pushflow::<lib>, headers in <lib>/include/<lib>/
# (included as "<lib>/x.h"; nothing else is exported), namespace pushflow::<lib>.
pushflow_add_subfolders()
