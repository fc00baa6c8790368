#include "cli.h"

#include <pushflow/runtime/param_parse.h>

#include <algorithm>
#include <iomanip>
#include <iostream>

namespace pushflow::cli {
namespace {

// A table cell: "|" escaped, line breaks as spaces.
std::string cell(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '|') out += "\\|";
    else out += (ch == '\n' ? ' ' : ch);
  }
  return out;
}

std::string code(const std::string& text) { return text.empty() ? "" : "`" + cell(text) + "`"; }

// "LATEST_BEFORE, interpolated", "NEAREST, tolerance 20000000 ns", "EXACT".
std::string describe_wiring(const InputWiring& w) {
  std::string text = to_string(w.policy);
  if (w.policy == InputPolicy::kNearest) text += ", tolerance " + std::to_string(w.tolerance_ns) + " ns";
  if (w.interpolate) text += ", interpolated";
  return text;
}

// The contract as Markdown tables, the block plugins/<name>/README.md holds between its
// "<!-- pushflow inspect --markdown begin -->" and "... end -->" markers (tools/update_plugin_readmes.sh).
void print_contract_markdown(const NodeContract& c, std::ostream& out) {
  out << "**Inputs**";
  if (c.inputs.empty()) {
    out << ": none\n";
  } else {
    out << "\n\n| name | type | default wiring | required | doc |\n|---|---|---|---|---|\n";
    for (const auto& port : c.inputs) {
      out << "| " << code(port.name) << " | " << code(port.type.name) << " | " << describe_wiring(port.wiring)
          << " | " << (port.required ? "yes" : "no") << " | " << cell(port.doc) << " |\n";
    }
  }
  out << "\n**Outputs**";
  if (c.outputs.empty()) {
    out << ": none\n";
  } else {
    out << "\n\n| name | type | doc |\n|---|---|---|\n";
    for (const auto& port : c.outputs)
      out << "| " << code(port.name) << " | " << code(port.type.name) << " | " << cell(port.doc) << " |\n";
  }
  out << "\n**Parameters**";
  if (c.params.empty()) {
    out << ": none\n";
  } else {
    out << "\n\n| name | type | default | range or choices | doc |\n|---|---|---|---|---|\n";
    for (const auto& param : c.params) {
      out << "| " << code(param.name) << " | " << to_string(param.type) << " | "
          << (param.required ? std::string("required") : code(runtime::format_param(param.default_value))) << " | "
          << cell(runtime::describe_range(param)) << " | " << cell(param.doc) << " |\n";
    }
  }
}

}  // namespace

int inspect_verb(const Args& args) {
  runtime::PluginLoader loader(runtime::PluginLoader::default_search_path(args.plugin_paths));
  if (args.target.empty()) {
    if (args.markdown) {
      std::cerr << "pushflow inspect: --markdown needs PLUGIN; see pushflow inspect --help\n";
      return kUsage;
    }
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
  const Status s = loader.load(args.target, &p);
  if (!s.ok()) {
    std::cerr << s.message() << "\n";
    return kInvalid;
  }
  const runtime::NodePtr node = p->create();
  const NodeContract& c = node->contract();
  if (args.markdown) {
    print_contract_markdown(c, std::cout);
    return kOk;
  }
  std::cout << p->name() << ": " << p->summary() << "\n  file: " << p->path() << "\n  kind: "
            << (c.is_source ? "source (ticked by the executor)" : "node (fires on aligned inputs)") << "\n";
  // Every column at least as wide as its longest entry, and a space after it.
  auto ports = [](const char* title, const std::vector<PortSpec>& list, bool inputs) {
    std::cout << "\n" << title << ":\n";
    if (list.empty()) std::cout << "  (none)\n";
    size_t name_width = 22, type_width = 28, wiring_width = 14;
    for (const auto& port : list) {
      name_width = std::max(name_width, port.name.size());
      type_width = std::max(type_width, port.type.name.size());
      wiring_width = std::max(wiring_width, describe_wiring(port.wiring).size());
    }
    for (const auto& port : list) {
      std::cout << "  " << std::left << std::setw(static_cast<int>(name_width)) << port.name << " "
                << std::setw(static_cast<int>(type_width)) << port.type.name << " ";
      if (inputs) {
        std::cout << std::setw(static_cast<int>(wiring_width)) << describe_wiring(port.wiring) << " "
                  << (port.required ? "required  " : "optional  ");
      }
      std::cout << port.doc << "\n";
    }
  };
  ports("inputs", c.inputs, true);
  ports("outputs", c.outputs, false);
  std::cout << "\nparameters:\n";
  if (c.params.empty()) std::cout << "  (none)\n";
  for (const auto& param : c.params) {
    const std::string range = runtime::describe_range(param);
    std::cout << "  " << std::left << std::setw(22) << param.name << " " << std::setw(12) << to_string(param.type)
              << " " << (param.required ? std::string("required") : "default " + runtime::format_param(param.default_value))
              << (range.empty() ? "" : "  " + range) << "\n      " << param.doc << "\n";
  }
  return kOk;
}

}  // namespace pushflow::cli
