// libFuzzer harness: the image codec (PortTraits<ImageFrame>::decode, msg::Image bytes as recorded and replayed).
// Whatever the bytes, decode returns true or false without allocating more than the bytes can fill; an accepted
// frame encodes and decodes back to the same pixels.
#include "fuzz_util.h"

#include <pushflow/image.h>

#include <opencv2/core.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  pushflow::ImageFrame frame;
  if (!pushflow::PortTraits<pushflow::ImageFrame>::decode(bytes, &frame)) return 0;
  PUSHFLOW_FUZZ_CHECK(frame.pixels.total() * frame.pixels.elemSize() <= size);

  std::string encoded;
  PUSHFLOW_FUZZ_CHECK(pushflow::PortTraits<pushflow::ImageFrame>::encode(frame, &encoded));
  pushflow::ImageFrame again;
  PUSHFLOW_FUZZ_CHECK(pushflow::PortTraits<pushflow::ImageFrame>::decode(encoded, &again));
  PUSHFLOW_FUZZ_CHECK(again.pixels.type() == frame.pixels.type() && again.pixels.size() == frame.pixels.size());
  const size_t n = frame.pixels.total() * frame.pixels.elemSize();
  PUSHFLOW_FUZZ_CHECK(n == 0 || std::memcmp(again.pixels.data, frame.pixels.data, n) == 0);
  return 0;
}
