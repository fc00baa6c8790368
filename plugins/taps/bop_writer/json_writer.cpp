#include "json_writer.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace pushflow::bop {

void JsonWriter::newline_indent(size_t depth) {
  out_ += '\n';
  out_.append(2 * depth, ' ');
}

void JsonWriter::before_value() {
  if (scopes_.empty()) {
    if (!out_.empty()) ok_ = false;  // a second top-level value
    return;
  }
  Scope& scope = scopes_.back();
  if (scope.is_object) {
    if (!scope.has_key) ok_ = false;  // a value in an object needs a key first
    scope.has_key = false;
    return;  // key() already wrote the separator
  }
  if (!scope.empty) out_ += ", ";
  scope.empty = false;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  scopes_.push_back({true, true, false});
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  if (scopes_.empty() || !scopes_.back().is_object || scopes_.back().has_key) {
    ok_ = false;
    return *this;
  }
  const bool empty = scopes_.back().empty;
  scopes_.pop_back();
  if (!empty) newline_indent(scopes_.size());
  out_ += '}';
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ += '[';
  scopes_.push_back({false, true, false});
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  if (scopes_.empty() || scopes_.back().is_object) {
    ok_ = false;
    return *this;
  }
  scopes_.pop_back();
  out_ += ']';
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (scopes_.empty() || !scopes_.back().is_object || scopes_.back().has_key) {
    ok_ = false;
    return *this;
  }
  Scope& scope = scopes_.back();
  if (!scope.empty) out_ += ',';
  scope.empty = false;
  scope.has_key = true;
  newline_indent(scopes_.size());
  write_string(name);
  out_ += ": ";
  return *this;
}

JsonWriter& JsonWriter::value(double v) {
  before_value();
  if (!std::isfinite(v)) {
    ok_ = false;
    out_ += "null";
    return *this;
  }
  char buffer[32];
  // Shortest round-trip text; integral values keep a ".0"-free form such as 1000, which JSON readers accept.
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  out_.append(buffer, result.ptr);
  return *this;
}

JsonWriter& JsonWriter::value(int64_t v) {
  before_value();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::value(bool v) {
  before_value();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view v) {
  before_value();
  write_string(v);
  return *this;
}

JsonWriter& JsonWriter::number_array(const std::vector<double>& values) {
  begin_array();
  for (double v : values) value(v);
  return end_array();
}

JsonWriter& JsonWriter::int_array(const std::vector<int64_t>& values) {
  begin_array();
  for (int64_t v : values) value(v);
  return end_array();
}

void JsonWriter::write_string(std::string_view s) { out_ += json_quote(s); }

std::string json_quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof(escaped), "\\u%04x", static_cast<unsigned>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

}  // namespace pushflow::bop
