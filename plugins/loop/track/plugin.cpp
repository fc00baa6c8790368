#include "track_node.h"

PUSHFLOW_PLUGIN(pushflow::track::TrackNode,
                "Track state machine: searching, tracking, lost; passes the confident poses of a track")
