#include "predictor_node.h"

PUSHFLOW_PLUGIN(pushflow::predictor::PredictorNode,
                "Predicts the box pose one control step ahead with the dynamics ensemble")
