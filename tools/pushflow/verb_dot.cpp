#include "cli.h"

#include <fstream>
#include <iostream>

namespace pushflow::cli {

int dot_verb(const Args& args) {
  LoadedGraph g;
  const int rc = load_graph(args, &g);
  if (rc != kOk) return rc;
  std::ofstream file;
  const std::string& out_path = args.out_path;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) {
      std::cerr << "pushflow dot: cannot write " << out_path << "\n";
      return kUsage;
    }
  }
  std::ostream& out = out_path.empty() ? std::cout : file;
  out << "digraph pushflow {\n  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\", fontsize=10];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=8];\n";
  for (const auto& n : g.graph.nodes) {
    out << "  \"" << n.name << "\" [label=\"{" << n.name << "|" << n.plugin->name() << "}\""
        << (n.contract().is_source ? ", style=filled, fillcolor=\"#dde8f5\"" : "") << "];\n";
  }
  for (const auto& n : g.graph.nodes) {
    const NodeContract& c = n.contract();
    for (size_t p = 0; p < n.inputs.size(); ++p) {
      const auto& in = n.inputs[p];
      if (!in.connected) continue;
      const auto& from = g.graph.nodes[in.from_node];
      out << "  \"" << from.name << "\" -> \"" << n.name << "\" [label=\"" << from.contract().outputs[in.from_port].name
          << " -> " << c.inputs[p].name << "\\n" << graph::Policy_Name(in.spec.policy()) << "\""
          << (in.spec.back_edge() ? ", style=dashed, constraint=false" : "") << "];\n";
    }
  }
  out << "}\n";
  return kOk;
}

}  // namespace pushflow::cli
