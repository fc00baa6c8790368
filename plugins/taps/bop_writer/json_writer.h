#pragma once
// A small streaming JSON writer, enough for the BOP annotation files (objects, arrays, numbers, strings).
//
//   JsonWriter w;
//   w.begin_object().key("fx").value(260.8).key("cam_K").number_array(k).end_object();
//   std::string text = w.str();
//
// Object members go on their own lines (indented); arrays stay on one line, which keeps the files small and easy to
// read. Numbers are written with the shortest text that reads back to the same double. JSON has no NaN or infinity,
// so a non-finite number is written as null and marks the writer as failed (ok() == false); callers check ok().

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pushflow::bop {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  // Starts an object member; the next value (or begin_*) is its value.
  JsonWriter& key(std::string_view name);

  JsonWriter& value(double v);
  JsonWriter& value(int64_t v);
  JsonWriter& value(int v) { return value(static_cast<int64_t>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view v);
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }
  JsonWriter& number_array(const std::vector<double>& values);
  JsonWriter& int_array(const std::vector<int64_t>& values);

  // False once a non-finite number was written or the nesting was broken (e.g. a value in an object without key).
  bool ok() const { return ok_; }
  // The text so far; complete once every begin_* has its end_*.
  const std::string& str() const { return out_; }
  bool complete() const { return scopes_.empty() && !out_.empty(); }

 private:
  struct Scope {
    bool is_object = false;
    bool empty = true;
    bool has_key = false;  // objects: a key was written and waits for its value
  };
  // Writes the separator and indentation a new value needs in the current scope.
  void before_value();
  void newline_indent(size_t depth);
  void write_string(std::string_view s);

  std::string out_;
  std::vector<Scope> scopes_;
  bool ok_ = true;
};

// Escapes a string for JSON (quotes included).
std::string json_quote(std::string_view s);

}  // namespace pushflow::bop
