#include "trajectory_plot_node.h"

PUSHFLOW_PLUGIN(pushflow::trajectory_plot::TrajectoryPlotNode,
                "Top-down trajectory PNG and saved camera frames of a push")
