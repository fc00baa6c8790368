#include <pushflow/runtime/graph_file.h>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <fstream>
#include <sstream>

namespace pushflow::runtime {
namespace pb = google::protobuf;

namespace {

class CollectErrors : public pb::io::ErrorCollector {
 public:
  explicit CollectErrors(std::string file) : file_(std::move(file)) {}
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    errors_ << file_ << ":" << line + 1 << ":" << column + 1 << ": " << message << "\n";
  }
  void AddWarning(int line, pb::io::ColumnNumber column, const std::string& message) override {
    AddError(line, column, "warning: " + message);
  }
  std::string text() const { return errors_.str(); }

 private:
  std::string file_;
  std::ostringstream errors_;
};

SourceLocation location_of(const pb::TextFormat::ParseInfoTree* tree, const pb::Message& m, const char* field,
                           int index, const std::string& file) {
  const pb::FieldDescriptor* fd = m.GetDescriptor()->FindFieldByName(field);
  if (!tree || !fd) return {file, 0};
  const pb::TextFormat::ParseLocation loc = tree->GetLocation(fd, index);
  return {file, loc.line >= 0 ? loc.line + 1 : 0};
}

const pb::TextFormat::ParseInfoTree* nested(const pb::TextFormat::ParseInfoTree* tree, const pb::Message& m,
                                            const char* field, int index) {
  const pb::FieldDescriptor* fd = m.GetDescriptor()->FindFieldByName(field);
  return tree && fd ? tree->GetTreeForNested(fd, index) : nullptr;
}

}  // namespace

Status parse_graph_text(const std::string& text, const std::string& name, GraphFile* out) {
  pb::TextFormat::Parser parser;
  pb::TextFormat::ParseInfoTree tree;
  CollectErrors errors(name);
  parser.WriteLocationsTo(&tree);
  parser.RecordErrorsTo(&errors);
  *out = GraphFile();
  out->path = name;
  out->file_location = {name, 0};
  if (!parser.ParseFromString(text, &out->graph)) {
    return StatusBuilder() << errors.text() << "(graph files are protobuf text format of pushflow.graph.Graph, see "
                              "proto/pushflow/graph.proto)";
  }
  const graph::Graph& g = out->graph;
  for (int i = 0; i < g.node_size(); ++i) {
    out->node_locations.push_back(location_of(&tree, g, "node", i, name));
    const auto* node_tree = nested(&tree, g, "node", i);
    const graph::Node& n = g.node(i);
    std::vector<SourceLocation> inputs, params;
    for (int j = 0; j < n.input_size(); ++j) inputs.push_back(location_of(node_tree, n, "input", j, name));
    for (int k = 0; k < n.param_size(); ++k) params.push_back(location_of(node_tree, n, "param", k, name));
    out->input_locations.push_back(std::move(inputs));
    out->param_locations.push_back(std::move(params));
  }
  const auto* profiler_tree = nested(&tree, g, "profiler", -1);
  for (int i = 0; i < g.profiler().latency_size(); ++i)
    out->latency_locations.push_back(location_of(profiler_tree, g.profiler(), "latency", i, name));
  return Status::Ok();
}

Status load_graph_file(const std::string& path, GraphFile* out) {
  std::ifstream in(path);
  if (!in) return StatusBuilder() << "cannot read graph file " << path;
  std::stringstream text;
  text << in.rdbuf();
  return parse_graph_text(text.str(), path, out);
}

Status apply_override(const std::string& assignment, GraphFile* file) {
  const SourceLocation where{"--set " + assignment, 0};
  const size_t eq = assignment.find('=');
  const size_t dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
    return StatusBuilder() << where.str() << ": expected NODE.PARAM=VALUE, NODE.plugin=NAME or executor.FIELD=VALUE";
  }
  const std::string target = assignment.substr(0, dot);
  const std::string key = assignment.substr(dot + 1, eq - dot - 1);
  const std::string value = assignment.substr(eq + 1);
  graph::Graph& g = file->graph;

  if (target == "executor") {
    graph::ExecutorOptions* ex = g.mutable_executor();
    pb::TextFormat::Parser parser;
    graph::ExecutorOptions patch;
    CollectErrors errors(where.str());
    parser.RecordErrorsTo(&errors);
    if (!parser.ParseFromString(key + ": " + value, &patch)) {
      return StatusBuilder() << where.str() << ": not a valid executor option (clock, threads, duration_s, seed, "
                                "stall_timeout_s): "
                             << errors.text();
    }
    ex->MergeFrom(patch);
    return Status::Ok();
  }
  for (int i = 0; i < g.node_size(); ++i) {
    graph::Node* n = g.mutable_node(i);
    if (n->name() != target) continue;
    if (key == "plugin") {
      n->set_plugin(value);
      file->node_locations[i] = where;
      return Status::Ok();
    }
    for (int k = 0; k < n->param_size(); ++k) {
      if (n->param(k).key() == key) {
        n->mutable_param(k)->set_value(value);
        file->param_locations[i][k] = where;
        return Status::Ok();
      }
    }
    graph::Param* p = n->add_param();
    p->set_key(key);
    p->set_value(value);
    file->param_locations[i].push_back(where);
    return Status::Ok();
  }
  std::ostringstream names;
  for (const auto& n : g.node()) names << (names.tellp() > 0 ? ", " : "") << n.name();
  return StatusBuilder() << where.str() << ": no node named '" << target << "' in " << file->path
                         << " (nodes: " << names.str() << ")";
}

}  // namespace pushflow::runtime
