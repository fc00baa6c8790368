#include <pushflow/node.h>

#include <charconv>
#include <cstdlib>

namespace pushflow {

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kDoubleList: return "double list";
    case ParamType::kRange: return "range min,max";
    case ParamType::kVector2: return "vector x,y";
  }
  return "?";
}

const char* to_string(InputPolicy policy) {
  switch (policy) {
    case InputPolicy::kExact: return "EXACT";
    case InputPolicy::kNearest: return "NEAREST";
    case InputPolicy::kLatestBefore: return "LATEST_BEFORE";
    case InputPolicy::kWaitUntil: return "WAIT_UNTIL";
    case InputPolicy::kAny: return "ANY";
  }
  return "?";
}

namespace {
template <class Spec>
const Spec* find_by_name(const std::vector<Spec>& specs, const std::string& name) {
  for (const Spec& s : specs)
    if (s.name == name) return &s;
  return nullptr;
}
}  // namespace

const PortSpec* NodeContract::find_input(const std::string& name) const { return find_by_name(inputs, name); }
const PortSpec* NodeContract::find_output(const std::string& name) const { return find_by_name(outputs, name); }
const ParamSpec* NodeContract::find_param(const std::string& name) const { return find_by_name(params, name); }

double param_field::float_as_written(float f) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof(text) - 1, f).ptr;
  *end = '\0';
  return std::strtod(text, nullptr);
}

void Node::add_param(std::string name, ParamType type, ParamValue default_value, std::string doc, ParamRange range,
                     Assign assign) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.default_value = std::move(default_value);
  spec.doc = std::move(doc);
  spec.range = range;
  contract_.params.push_back(std::move(spec));
  binders_.push_back(std::move(assign));
}

void Node::bind_choice(std::string name, std::string* field, std::vector<std::string> choices, std::string doc) {
  bind_param(std::move(name), field, std::move(doc));
  contract_.params.back().choices = std::move(choices);
}

}  // namespace pushflow
