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

Param<std::string> Node::declare_choice(std::string name, std::string default_value,
                                        std::vector<std::string> choices, std::string doc) {
  Param<std::string> p = declare_param<std::string>(std::move(name), std::move(default_value), std::move(doc));
  contract_.params.back().choices = std::move(choices);
  return p;
}

double Node::as_written(float f) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof(text) - 1, f).ptr;
  *end = '\0';
  return std::strtod(text, nullptr);
}

void Node::bind_choice(std::string name, std::string* field, std::vector<std::string> choices, std::string doc) {
  declare_choice(std::move(name), *field, std::move(choices), std::move(doc));
  binders_.resize(contract_.params.size());
  binders_.back() = [field](const ParamValue& v) { *field = std::get<std::string>(v); };
}

}  // namespace pushflow
