#include "pnn/model_file.h"

#include <pushflow/assets.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace pushflow::pnn {
namespace {

constexpr char kMagic[8] = {'P', 'F', 'P', 'N', 'N', 0, 0, 0};
constexpr char kEndMarker[4] = {'E', 'N', 'D', 0};
constexpr uint32_t kMaxMembers = 64, kMaxHiddenLayers = 16, kMaxWidth = 4096, kMaxNoteBytes = 1 << 16;

class Writer {
 public:
  void u32(uint32_t v) { raw(&v, sizeof v); }
  void floats(const float* v, size_t n) { raw(v, n * sizeof(float)); }
  void raw(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads fields in order; the first failure records what was being read so the error names it.
class Reader {
 public:
  explicit Reader(std::string bytes) : bytes_(std::move(bytes)) {}

  bool u32(uint32_t* v, const std::string& what) { return raw(v, sizeof *v, what); }
  bool floats(float* v, size_t n, const std::string& what) {
    if (!raw(v, n * sizeof(float), what)) return false;
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(v[i])) return fail(what + " holds a non-finite value");
    }
    return true;
  }
  bool raw(void* p, size_t n, const std::string& what) {
    if (!error_.empty()) return false;
    if (bytes_.size() - offset_ < n) {
      return fail("file ends while reading " + what + " (byte " + std::to_string(offset_) + " of " +
                  std::to_string(bytes_.size()) + ")");
    }
    std::memcpy(p, bytes_.data() + offset_, n);
    offset_ += n;
    return true;
  }
  bool fail(const std::string& why) {
    if (error_.empty()) error_ = why;
    return false;
  }
  size_t remaining() const { return bytes_.size() - offset_; }
  const std::string& error() const { return error_; }

 private:
  std::string bytes_;
  size_t offset_ = 0;
  std::string error_;
};

void write_vector(Writer* w, const Eigen::VectorXf& v) { w->floats(v.data(), static_cast<size_t>(v.size())); }

bool read_vector(Reader* r, int size, const std::string& what, Eigen::VectorXf* v) {
  v->resize(size);
  return r->floats(v->data(), static_cast<size_t>(size), what);
}

std::string describe_sizes(const std::vector<int>& sizes) {
  std::string s;
  for (int size : sizes) s += (s.empty() ? "" : "-") + std::to_string(size);
  return s;
}

Status parse(Reader* r, Ensemble* model) {
  char magic[8];
  if (!r->raw(magic, sizeof magic, "the magic bytes")) return Status::Error(r->error());
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) return Status::Error("not a PNN model file (bad magic bytes)");
  uint32_t version = 0, features = 0, targets = 0, members = 0, hidden_layers = 0, activation = 0, note_bytes = 0;
  r->u32(&version, "the format version");
  if (r->error().empty() && version != 1 && version != kModelFileVersion) {
    return StatusBuilder() << "format version " << version << " is not supported (this build reads "
                           << kModelFileVersion << ")";
  }
  r->u32(&features, "the feature count");
  r->u32(&targets, "the target count");
  if (r->error().empty() && (features != kFeatureDim || targets != kTargetDim)) {
    return StatusBuilder() << "the model maps " << features << " features to " << targets << " targets, expected "
                           << kFeatureDim << " -> " << kTargetDim;
  }
  r->u32(&members, "the member count");
  if (r->error().empty() && (members == 0 || members > kMaxMembers))
    return StatusBuilder() << "member count " << members << " is outside 1.." << kMaxMembers;
  r->u32(&hidden_layers, "the hidden layer count");
  if (r->error().empty() && hidden_layers > kMaxHiddenLayers)
    return StatusBuilder() << "hidden layer count " << hidden_layers << " exceeds " << kMaxHiddenLayers;
  std::vector<int> sizes{kFeatureDim};
  for (uint32_t l = 0; l < hidden_layers && r->error().empty(); ++l) {
    uint32_t width = 0;
    if (r->u32(&width, "hidden layer widths") && (width == 0 || width > kMaxWidth))
      return StatusBuilder() << "hidden layer " << l << " width " << width << " is outside 1.." << kMaxWidth;
    sizes.push_back(static_cast<int>(width));
  }
  sizes.push_back(2 * kTargetDim);
  Activation act = Activation::kSilu;
  if (r->u32(&activation, "the activation")) {
    if (activation > 2) return StatusBuilder() << "activation code " << activation << " is not 0, 1 or 2";
    act = static_cast<Activation>(activation);
  }
  if (r->u32(&note_bytes, "the note length") && note_bytes > kMaxNoteBytes)
    return StatusBuilder() << "note length " << note_bytes << " exceeds " << kMaxNoteBytes;
  model->note.assign(note_bytes, '\0');
  if (note_bytes > 0) r->raw(model->note.data(), note_bytes, "the note");
  model->step_s = 0;
  if (version >= 2 && r->raw(&model->step_s, sizeof model->step_s, "the training step") &&
      !(std::isfinite(model->step_s) && model->step_s >= 0 && model->step_s <= 10))
    return StatusBuilder() << "training step " << model->step_s << " s is outside [0, 10] (0 = not recorded)";
  read_vector(r, kFeatureDim, "the input mean", &model->input.mean);
  read_vector(r, kFeatureDim, "the input std", &model->input.std);
  read_vector(r, kTargetDim, "the target mean", &model->target.mean);
  read_vector(r, kTargetDim, "the target std", &model->target.std);
  if (!r->error().empty()) return Status::Error(r->error());
  // The layer sizes fix the length of the rest of the file: check it before allocating the networks, so that a short
  // file claiming 64 members of 16 layers of 4096 is refused at once instead of after gigabytes of zeros.
  uint64_t floats_per_member = 2 * kTargetDim;
  for (size_t l = 0; l + 1 < sizes.size(); ++l)
    floats_per_member += static_cast<uint64_t>(sizes[l] + 1) * static_cast<uint64_t>(sizes[l + 1]);
  const uint64_t member_bytes = floats_per_member * sizeof(float);
  const uint64_t expected_bytes = members * member_bytes + sizeof kEndMarker;
  if (r->remaining() < expected_bytes) {
    const uint64_t ends_in = r->remaining() / member_bytes;
    return StatusBuilder() << "file ends in "
                           << (ends_in < members ? "member " + std::to_string(ends_in) : std::string("the end marker"))
                           << ": " << members << " members of layers " << describe_sizes(sizes) << " need "
                           << expected_bytes << " more bytes, the file has " << r->remaining();
  }
  model->members.assign(members, EnsembleMember{});
  for (uint32_t m = 0; m < members; ++m) {
    EnsembleMember& member = model->members[m];
    const std::string where = "member " + std::to_string(m);
    read_vector(r, kTargetDim, where + " max_logvar", &member.max_logvar);
    read_vector(r, kTargetDim, where + " min_logvar", &member.min_logvar);
    member.net = Mlp(sizes, act);
    auto& layers = *member.net.mutable_layers();
    for (size_t l = 0; l < layers.size(); ++l) {
      const std::string layer_where = where + " layer " + std::to_string(l);
      // Stored row-major; Eigen's default is column-major, so read into the transpose.
      Eigen::MatrixXf transposed(layers[l].weight.cols(), layers[l].weight.rows());
      r->floats(transposed.data(), static_cast<size_t>(transposed.size()), layer_where + " weights");
      layers[l].weight = transposed.transpose();
      read_vector(r, static_cast<int>(layers[l].bias.size()), layer_where + " biases", &layers[l].bias);
    }
    if (!r->error().empty()) return Status::Error(r->error());
  }
  char end[4];
  if (!r->raw(end, sizeof end, "the end marker")) return Status::Error(r->error());
  if (std::memcmp(end, kEndMarker, sizeof end) != 0)
    return Status::Error("the end marker is wrong: the layer sizes in the header do not match the data");
  if (r->remaining() != 0) return StatusBuilder() << r->remaining() << " unexpected bytes after the end marker";
  if ((model->input.std.array() <= 0.0f).any() || (model->target.std.array() <= 0.0f).any())
    return Status::Error("a normalizer has a non-positive standard deviation");
  return Status::Ok();
}

}  // namespace

Status save_model(const Ensemble& model, const std::string& path) {
  const std::string inconsistent = model.check_consistency();
  if (!inconsistent.empty()) return Status::Error("cannot save model '" + path + "': " + inconsistent);
  Writer w;
  w.raw(kMagic, sizeof kMagic);
  w.u32(kModelFileVersion);
  w.u32(kFeatureDim);
  w.u32(kTargetDim);
  w.u32(static_cast<uint32_t>(model.members.size()));
  const auto& layers0 = model.members.front().net.layers();
  w.u32(static_cast<uint32_t>(layers0.size() - 1));
  for (size_t l = 0; l + 1 < layers0.size(); ++l) w.u32(static_cast<uint32_t>(layers0[l].weight.rows()));
  w.u32(static_cast<uint32_t>(model.members.front().net.activation()));
  w.u32(static_cast<uint32_t>(model.note.size()));
  w.raw(model.note.data(), model.note.size());
  w.raw(&model.step_s, sizeof model.step_s);
  write_vector(&w, model.input.mean);
  write_vector(&w, model.input.std);
  write_vector(&w, model.target.mean);
  write_vector(&w, model.target.std);
  for (const EnsembleMember& member : model.members) {
    if (member.net.layers().size() != layers0.size())
      return Status::Error("cannot save model '" + path + "': members have different layer counts");
    write_vector(&w, member.max_logvar);
    write_vector(&w, member.min_logvar);
    for (const DenseLayer& layer : member.net.layers()) {
      const Eigen::MatrixXf transposed = layer.weight.transpose();  // column-major transpose = row-major original
      w.floats(transposed.data(), static_cast<size_t>(transposed.size()));
      write_vector(&w, layer.bias);
    }
  }
  w.raw(kEndMarker, sizeof kEndMarker);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::Error("cannot write model file '" + path + "'");
  out.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
  if (!out) return Status::Error("writing model file '" + path + "' failed");
  return Status::Ok();
}

Status load_model(const std::string& path, Ensemble* model) {
  std::error_code no_status;
  if (std::filesystem::is_directory(path, no_status))
    return Status::Error("model file '" + path + "': is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot open model file '" + path + "'");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Reader reader(std::move(bytes));
  Ensemble parsed;
  Status status = parse(&reader, &parsed);
  if (!status.ok()) return status.prepend("model file '" + path + "': ");
  *model = std::move(parsed);
  return Status::Ok();
}

Status load_model_for_step(const std::string& model_param, double dt_s, Ensemble* model, std::string* resolved_path) {
  Status loaded = resolve_path(model_param, resolved_path);
  if (loaded.ok()) loaded = load_model(*resolved_path, model);
  if (!loaded.ok()) return loaded.prepend("parameter model: ");
  PF_CHECK(model->step_s == 0 || std::abs(dt_s - model->step_s) <= 1e-6)
      << "parameter dt_s is " << dt_s << " s, but the model " << *resolved_path << " was trained at a step of "
      << model->step_s << " s";
  return Status::Ok();
}

}  // namespace pushflow::pnn
