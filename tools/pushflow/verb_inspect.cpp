#include "cli.h"

#include <pushflow/runtime/param_parse.h>

#include <iomanip>
#include <iostream>

namespace pushflow::cli {

int inspect_verb(const Args& args) {
  runtime::PluginLoader loader(runtime::PluginLoader::default_search_path(args.plugin_paths));
  if (args.positional.empty()) {
    const auto names = loader.available();
    std::cout << names.size() << " plugins on the search path:\n";
    for (const auto& name : names) {
      const runtime::LoadedPlugin* p = nullptr;
      const Status s = loader.load(name, &p);
      std::cout << "  " << std::left << std::setw(18) << name << (s.ok() ? p->summary() : "(cannot load: " + s.message() + ")")
                << "\n";
    }
    std::cout << "search path:";
    for (const auto& d : loader.search_path()) std::cout << " " << d;
    std::cout << "\n";
    return kOk;
  }
  const runtime::LoadedPlugin* p = nullptr;
  const Status s = loader.load(args.positional[0], &p);
  if (!s.ok()) {
    std::cerr << s.message() << "\n";
    return kInvalid;
  }
  const runtime::NodePtr node = p->create();
  const NodeContract& c = node->contract();
  std::cout << p->name() << ": " << p->summary() << "\n  file: " << p->path() << "\n  kind: "
            << (c.is_source ? "source (ticked by the executor)" : "node (fires on aligned inputs)") << "\n";
  auto ports = [](const char* title, const std::vector<PortSpec>& list, bool inputs) {
    std::cout << "\n" << title << ":\n";
    if (list.empty()) std::cout << "  (none)\n";
    for (const auto& port : list) {
      std::cout << "  " << std::left << std::setw(22) << port.name << " " << std::setw(28) << port.type.name
                << (inputs ? (port.required ? "required  " : "optional  ") : "") << port.doc << "\n";
    }
  };
  ports("inputs", c.inputs, true);
  ports("outputs", c.outputs, false);
  std::cout << "\nparameters:\n";
  if (c.params.empty()) std::cout << "  (none)\n";
  for (const auto& param : c.params) {
    const std::string range = runtime::describe_range(param);
    std::cout << "  " << std::left << std::setw(22) << param.name << " " << std::setw(12) << to_string(param.type)
              << (param.required ? std::string("required") : "default " + runtime::format_param(param.default_value))
              << (range.empty() ? "" : "  " + range) << "\n      " << param.doc << "\n";
  }
  return kOk;
}

}  // namespace pushflow::cli
