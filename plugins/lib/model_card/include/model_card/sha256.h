#pragma once
// SHA-256 (FIPS 180-4) of bytes and of files, as lower-case hex: what a model card's onnx_sha256 holds
// (`sha256sum file` prints the same digest).

#include <pushflow/status.h>

#include <string>

namespace pushflow::model_card {

// The digest of `bytes`, 64 lower-case hex digits.
std::string sha256_hex(const std::string& bytes);

// The digest of the file's bytes. Errors: the file cannot be read (the message names it).
Status sha256_file_hex(const std::string& path, std::string* hex);

}  // namespace pushflow::model_card
