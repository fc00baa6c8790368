// Writes the binary seeds of the fuzz corpus with the project's own writers, so that each seed is a real file of
// its format, small enough for the fuzzer to mutate: a PNN model with one member and one hidden layer of width 2,
// code books of 1 and 3 levels, msg::Image frames of a few types and sizes, and MCAP files of three chunks in each
// compression, one of them cut short.
//   fuzz_make_seeds <corpus folder>   (tests/fuzz/corpus)
#include <mcap/writer.h>
#include <pnn/ensemble.h>
#include <pnn/model_file.h>
#include <pushflow/image.h>
#include <surface_codes/code_book.h>

#include <cstdio>
#include <fstream>
#include <random>

namespace {

bool write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

bool write_image(const std::string& path, int rows, int cols, int type) {
  pushflow::ImageFrame frame;
  frame.pixels = cv::Mat(rows, cols, type);
  if (!frame.pixels.empty()) cv::randu(frame.pixels, 0, 255);
  frame.camera.set_fx(52.1);
  frame.camera.set_fy(52.1);
  frame.camera.set_cx(cols / 2.0);
  frame.camera.set_cy(rows / 2.0);
  std::string bytes;
  return pushflow::PortTraits<pushflow::ImageFrame>::encode(frame, &bytes) && write_bytes(path, bytes);
}

// Two channels, six small messages, chunks of 40 bytes (three of them); `cut` drops the summary and half a chunk.
bool write_mcap(const std::string& path, pushflow::mcap::Compression compression, bool cut) {
  pushflow::mcap::WriterOptions options;
  options.compression = compression;
  options.chunk_size = 40;
  std::unique_ptr<pushflow::mcap::Writer> w;
  if (!pushflow::mcap::Writer::open(path, options, &w).ok()) return false;
  const uint16_t schema = w->add_schema("pushflow.msg.Scalar", "protobuf", "");
  const uint16_t a = w->add_channel(schema, "/a", "protobuf", {{"port", "confidence"}});
  const uint16_t b = w->add_channel(schema, "/b", "protobuf");
  bool ok = true;
  for (uint64_t i = 0; i < 6; ++i) ok &= w->write(i % 2 ? a : b, 1000 * i, std::string(8 + i, 'x')).ok();
  ok &= w->close().ok();
  if (cut) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ok &= write_bytes(path, bytes.substr(0, bytes.size() / 2));
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds <corpus folder>\n");
    return 1;
  }
  const std::string corpus = argv[1];
  bool ok = true;

  std::mt19937 rng(1);
  pushflow::pnn::Ensemble model = pushflow::pnn::Ensemble::random(1, {2}, pushflow::pnn::Activation::kTanh, rng);
  model.note = "seed";
  ok &= pushflow::pnn::save_model(model, corpus + "/pnn_model/one_member.pnn").ok();
  pushflow::pnn::Ensemble two = pushflow::pnn::Ensemble::random(2, {3, 2}, pushflow::pnn::Activation::kRelu, rng);
  ok &= pushflow::pnn::save_model(two, corpus + "/pnn_model/two_members.pnn").ok();

  for (int levels : {1, 3}) {
    std::vector<Eigen::Vector3f> points;
    std::vector<uint32_t> classes;
    for (uint32_t c = 0; c + 1 < (1u << levels); ++c) {  // the last class stays empty
      points.emplace_back(0.01f * c, -0.02f * c, 0.03f);
      classes.push_back(c);
    }
    const auto book = pushflow::surface_codes::CodeBook::from_assignment(levels, points, classes, 42);
    ok &= book.write(corpus + "/code_book/levels_" + std::to_string(levels) + ".pfcodes").ok();
  }

  ok &= write_image(corpus + "/image_codec/rgb_4x3.pb", 3, 4, CV_8UC3);
  ok &= write_image(corpus + "/image_codec/gray16_2x2.pb", 2, 2, CV_16UC1);
  ok &= write_image(corpus + "/image_codec/float_1x5.pb", 1, 5, CV_32FC1);
  ok &= write_image(corpus + "/image_codec/empty.pb", 0, 0, CV_8UC3);
  ok &= write_mcap(corpus + "/mcap_file/zstd.mcap", pushflow::mcap::Compression::kZstd, false);
  ok &= write_mcap(corpus + "/mcap_file/lz4.mcap", pushflow::mcap::Compression::kLz4, false);
  ok &= write_mcap(corpus + "/mcap_file/none.mcap", pushflow::mcap::Compression::kNone, false);
  ok &= write_mcap(corpus + "/mcap_file/cut.mcap", pushflow::mcap::Compression::kNone, true);
  if (!ok) std::fprintf(stderr, "fuzz_make_seeds: a seed could not be written under %s\n", corpus.c_str());
  return ok ? 0 : 1;
}
