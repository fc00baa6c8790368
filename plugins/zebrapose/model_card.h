#pragma once
// The model card of a trained code network (proto/pushflow/model_card.proto): read, checked and its files found.
//
// A card is protobuf text: `name`, `onnx_file`, `onnx_sha256`, `input_size`, `output_size`, `code_bits`,
// `codes_file`, and what the model was made with (`training_config`, `train_minutes`, `metric`, `notes`).

#include <pushflow/model_card.pb.h>
#include <pushflow/status.h>

#include <map>
#include <string>

namespace pushflow::zebrapose {

struct ModelCardFile {
  model::ModelCard card;
  std::string path;        // the card file
  std::string onnx_path;   // card.onnx_file resolved against the card's folder
  std::string codes_path;  // card.codes_file resolved against the card's folder, else as an asset path
  std::map<std::string, int> field_lines;  // field name -> 1-based line where it is set (first, for a repeated one)

  // "path:line" of a field as written in the card (the path alone when the field is absent), for error messages.
  std::string where(const std::string& field) const;
};

// Inputs: `path` of a .model.pbtxt card.
// Outputs: `*out` is the parsed card with its files resolved.
// Errors (each names the card, with the line where it helps): the card cannot be read, a parse error (path:line:col),
// a missing or out-of-range field (input_size and output_size positive with input_size a multiple of output_size,
// code_bits 1..24, onnx_sha256 64 hex digits), or a named file that does not exist.
// Nothing is hashed or loaded here.
Status read_model_card(const std::string& path, ModelCardFile* out);

}  // namespace pushflow::zebrapose
