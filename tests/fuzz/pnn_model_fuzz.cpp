// libFuzzer harness: the PNN model file reader (pnn::load_model, ".pnn"). Whatever the bytes, it returns a Status
// without allocating more than the file can fill; an accepted model is consistent, predicts for a zero input and
// saves and loads back.
#include "fuzz_util.h"

#include <pnn/ensemble.h>
#include <pnn/model_file.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = pushflow::fuzz::write_scratch(data, size, ".pnn");
  pushflow::pnn::Ensemble model;
  const pushflow::Status status = pushflow::pnn::load_model(path, &model);
  if (!status.ok()) {
    PUSHFLOW_FUZZ_CHECK(!status.message().empty());
    return 0;
  }
  PUSHFLOW_FUZZ_CHECK(model.num_members() >= 1);
  PUSHFLOW_FUZZ_CHECK(model.check_consistency().empty());
  const Eigen::MatrixXf features = Eigen::MatrixXf::Zero(pushflow::pnn::kFeatureDim, 2);
  Eigen::MatrixXf mean, variance;
  pushflow::pnn::PredictScratch scratch;
  for (int m = 0; m < model.num_members(); ++m) model.predict(m, features, &mean, &variance, &scratch);
  PUSHFLOW_FUZZ_CHECK(mean.rows() == pushflow::pnn::kTargetDim && mean.cols() == 2);

  const std::string copy = path + ".copy.pnn";
  PUSHFLOW_FUZZ_CHECK(pushflow::pnn::save_model(model, copy).ok());
  pushflow::pnn::Ensemble again;
  PUSHFLOW_FUZZ_CHECK(pushflow::pnn::load_model(copy, &again).ok());
  std::remove(copy.c_str());
  PUSHFLOW_FUZZ_CHECK(again.num_members() == model.num_members() && again.note == model.note);
  return 0;
}
