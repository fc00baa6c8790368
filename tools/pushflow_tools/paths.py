"""Where pushflow's graphs, models and CLI are: the source tree this package sits in, or the prefix it was installed
to (`cmake --install`: the package in <prefix>/lib/pushflow/python, graphs and assets in <prefix>/share/pushflow).

Runs execute with ROOT as their working folder, so the graphs' relative paths (graphs/..., plugins/.../assets/...)
resolve in both layouts.
"""

import os

_HERE = os.path.dirname(os.path.realpath(__file__))
_SOURCE_ROOT = os.path.dirname(os.path.dirname(_HERE))  # tools/pushflow_tools -> the repository


def _installed_prefix():
    """The prefix above <prefix>/<libdir>/pushflow/python/pushflow_tools: the first folder up that holds
    share/pushflow/graphs (libdir may be lib or lib/<multiarch>)."""
    d = _HERE
    while os.path.dirname(d) != d:
        d = os.path.dirname(d)
        if os.path.isdir(os.path.join(d, "share", "pushflow", "graphs")):
            return d
    return None


if os.path.isfile(os.path.join(_SOURCE_ROOT, "graphs", "push_vision.pbtxt")):
    ROOT = _SOURCE_ROOT
    DEFAULT_PUSHFLOW = os.path.join(ROOT, "build", "release", "bin", "pushflow")
    INSTALLED = False
else:
    _prefix = _installed_prefix() or _SOURCE_ROOT
    ROOT = os.path.join(_prefix, "share", "pushflow")
    DEFAULT_PUSHFLOW = os.path.join(_prefix, "bin", "pushflow")
    INSTALLED = True

OUTPUT_DIR = os.path.join(ROOT if not INSTALLED else os.getcwd(), "experiments_output")


def relative_to_root(path):
    """path as the README writes it: relative to ROOT when it lies inside."""
    path = os.path.abspath(path)
    return os.path.relpath(path, ROOT) if path.startswith(ROOT + os.sep) else path
