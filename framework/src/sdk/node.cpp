#include <pushflow/node.h>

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

}  // namespace pushflow
