#pragma once
// The plugin SDK: everything a plugin author needs is in this header (and pushflow/pushflow.h, which adds the
// message types).
//
// A node is a class derived from pushflow::Node. Its constructor only *declares*: input and output ports and
// parameters, each declaring call returning a typed handle. The runtime constructs a node just to read that contract
// (for `pushflow inspect` and `pushflow validate`), so the constructor must not open files or allocate much.
//
// Lifecycle, run by the executor:
//   construct -> open(ctx) once -> process(ctx) many times -> close(ctx) once, and close runs only if open succeeded.
//
// Firing. A node whose contract is a *source* (declare_source(), e.g. a camera or the simulated world) is ticked by
// the executor: first at time 0, then at every time it asks for with ctx.schedule_tick(t). A source that schedules
// no further tick has ended its stream. A source reads its inputs as "latest arrived" (sample and hold).
// Every other node fires when its inputs align under their timestamp policies (see proto/pushflow/graph.proto).
//
// Threading. A node is thread-compatible: the executor never runs two process() calls of one node at once unless the
// graph raises its max_concurrency, in which case process() must be safe to call concurrently.
//
// Errors. open/process/close return a Status. An error from open stops the graph before it runs; an error from
// process is logged with the node's name and counted, and the graph goes on. Exceptions must not leave a plugin;
// the executor catches them at the node boundary all the same, and treats one as an error status.
//
// Timestamps. Every output packet carries the timestamp of the data it derives from (ctx.stamp_ns(), the firing
// time, by default), or the time it is valid at for predictions. Per output port, timestamps must not decrease.
//
// Parameters. A node keeps its settings in a plain options struct whose in-class initialisers are the defaults,
// and binds each parameter to a field with one declaring call (bind_param, bind_required_param, bind_choice,
// bind_range). The runtime checks the graph's values against the contract (type, count, range, choices) and writes
// them into the bound fields before open(), so open() and process() read the struct and never copy parameters by
// hand. Treat bound fields as read-only once the node runs.
//
// Inputs. An input declares its default wiring: the timestamp policy (see proto/pushflow/graph.proto), whether
// samples are interpolated, and whether the port is required. A graph states only what differs. A required EXACT
// input is never null in process(): the node fires only on a packet there, so `*ctx.input(port)` needs no check.
// The same holds for a required sampled input of a node that is not a source: the node waits for its first
// sample. Optional inputs, the inputs of a source (which may have received nothing yet), and ANY inputs (a merge:
// each firing carries the one packet that fired it, the other ANY inputs are null) can be null.
//
// Example:
//   class Scale : public pushflow::Node {
//    public:
//     struct Options {
//       double gain = 2.0;  // multiplier
//     };
//     Scale() {
//       in_ = declare_input<msg::Scalar>("in", "value to scale");
//       offset_ = declare_input<msg::Scalar>("offset", "added after scaling",
//                                            InputWiring::latest_before().optional());
//       out_ = declare_output<msg::Scalar>("out", "scaled value");
//       bind_param("gain", &options_.gain, "multiplier", {-100, 100});
//     }
//     Status process(ProcessContext& ctx) override {
//       msg::Scalar s = *ctx.input(in_);
//       s.set_value(s.value() * options_.gain);
//       if (const msg::Scalar* offset = ctx.input(offset_)) s.set_value(s.value() + offset->value());
//       ctx.emit(out_, std::move(s));
//       return Status::Ok();
//     }
//    private:
//     Options options_;
//     InputPort<msg::Scalar> in_, offset_;
//     OutputPort<msg::Scalar> out_;
//   };
//   PUSHFLOW_PLUGIN(Scale, "Multiplies a scalar stream by a gain")

#include <pushflow/port_type.h>
#include <pushflow/status.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace spdlog {
class logger;
}

namespace pushflow {

// Bumped whenever this header changes in a way that breaks compiled plugins.
inline constexpr uint32_t kAbiVersion = 4;

// ---------------------------------------------------------------------------------------------------------------
// Contract: what a node declares.

// kRange and kVector2 hold two numbers, written "a,b" in a graph as a list is: [min, max] (min <= max) and (x, y).
enum class ParamType { kBool, kInt, kDouble, kString, kDoubleList, kRange, kVector2 };
const char* to_string(ParamType type);

// A list, range or 2-vector is a std::vector<double> (a range or 2-vector of two numbers, or none while unset).
using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>>;

struct ParamRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  ParamValue default_value;
  std::string doc;
  ParamRange range;                  // numbers (and each element of a list, range or 2-vector)
  std::vector<std::string> choices;  // strings: allowed values, empty means any
  bool required = false;             // no default: the graph must set it
};

// How an input is matched against the firing time; the policies of proto/pushflow/graph.proto (Policy).
enum class InputPolicy { kExact, kNearest, kLatestBefore, kWaitUntil, kAny };
const char* to_string(InputPolicy policy);  // "EXACT", "NEAREST", "LATEST_BEFORE", "WAIT_UNTIL", "ANY"

// The default wiring of an input port: what a graph gets when its `input { port: ... from: ... }` says nothing
// else. Build one with the named constructors, e.g. InputWiring::latest_before().interpolated().optional().
struct InputWiring {
  InputPolicy policy = InputPolicy::kExact;
  bool interpolate = false;   // LATEST_BEFORE only: interpolate between the samples around the firing time
  int64_t tolerance_ns = 0;   // NEAREST only: how far the nearest packet may be
  bool required = true;       // must be connected

  // The packets of this input drive the node: it fires once per matching stamp (the default).
  static InputWiring exact() { return {}; }
  // A sampled stream: the latest packet at or before the firing time (sample and hold).
  static InputWiring latest_before() { return with(InputPolicy::kLatestBefore); }
  // The packet nearest the firing time, at most tolerance_ns away.
  static InputWiring nearest(int64_t tolerance_ns) {
    InputWiring w = with(InputPolicy::kNearest);
    w.tolerance_ns = tolerance_ns;
    return w;
  }
  // A packet valid at its own stamp (a prediction): used once, by the first firing at or after it.
  static InputWiring wait_until() { return with(InputPolicy::kWaitUntil); }
  // Every packet of this input fires the node on its own, as does every packet of the node's other ANY inputs (a
  // merge); in such a firing the other ANY inputs are absent.
  static InputWiring any() { return with(InputPolicy::kAny); }

  InputWiring interpolated() const {
    InputWiring w = *this;
    w.interpolate = true;
    return w;
  }
  InputWiring optional() const {
    InputWiring w = *this;
    w.required = false;
    return w;
  }

 private:
  static InputWiring with(InputPolicy p) {
    InputWiring w;
    w.policy = p;
    return w;
  }
};

struct PortSpec {
  std::string name;
  PortType type;
  std::string doc;
  bool required = true;  // inputs only: must be connected
  InputWiring wiring;    // inputs only: the default wiring (wiring.required == required)
};

struct NodeContract {
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;
  bool is_source = false;

  const PortSpec* find_input(const std::string& name) const;
  const PortSpec* find_output(const std::string& name) const;
  const ParamSpec* find_param(const std::string& name) const;
};

// Typed handles returned by the declaring calls. They are indices into the contract, so nothing is looked up by
// string while the graph runs.
template <class T>
class InputPort {
 public:
  InputPort() = default;
  int index() const { return index_; }
 private:
  friend class Node;
  explicit InputPort(int i) : index_(i) {}
  int index_ = -1;
};

template <class T>
class OutputPort {
 public:
  OutputPort() = default;
  int index() const { return index_; }
 private:
  friend class Node;
  explicit OutputPort(int i) : index_(i) {}
  int index_ = -1;
};

// ---------------------------------------------------------------------------------------------------------------
// Contexts: how a node talks to the runtime. Implemented by the executor.

// A packet: an immutable payload shared between consumers, with its timestamps.
struct Packet {
  int64_t stamp_ns = 0;    // the data's timestamp
  int64_t lineage_ns = 0;  // timestamp of the source data it derives from (for end-to-end latency)
  std::shared_ptr<const void> data;
};

// The running graph's figures so far, as Context::graph_figures() gives them to a node that shows them while the
// graph runs (a live viewer): every node's firings and compute time, the profiler's latency pairs (the graph's
// `profiler { latency {...} }`), and the mean of each figure nodes have recorded.
struct GraphFigures {
  struct NodeFigures {
    std::string name;
    uint64_t invocations = 0, errors = 0;
    double compute_p50_ms = 0, compute_p99_ms = 0;  // 0 while profiling is off
  };
  struct LatencyFigures {
    std::string from, to;
    uint64_t count = 0;
    double p50_ms = 0, p99_ms = 0;
  };
  std::vector<NodeFigures> nodes;
  std::vector<LatencyFigures> latencies;
  std::map<std::string, double> metrics;  // "node.figure" -> the mean of what was recorded so far
};

class Context {
 public:
  virtual ~Context() = default;
  virtual const std::string& node_name() const = 0;
  virtual spdlog::logger& log() = 0;
  // The graph clock (virtual on the SIM clock), nanoseconds.
  virtual int64_t now_ns() const = 0;
  // The graph's seed mixed with the node's name: one reproducible stream per node.
  virtual uint64_t seed() const = 0;
  // Asks the executor to end the run (e.g. an episode is over). Queued work is drained first.
  virtual void request_stop(const std::string& reason) = 0;
  // Records a named figure of this run, e.g. "success" (0/1) or "final_error_m". Figures recorded several times are
  // averaged. `pushflow run --trials N` reports their mean and spread over the trials.
  virtual void record_metric(const std::string& name, double value) {
    (void)name;
    (void)value;
  }
  // A snapshot of the graph's figures (GraphFigures); it takes the profiler's locks briefly, so a node asks for it a
  // few times a second, not per packet. Empty outside the executor.
  virtual GraphFigures graph_figures() const { return {}; }
};

class ProcessContext : public Context {
  template <class T, class = void>
  struct has_header : std::false_type {};
  template <class T>
  struct has_header<T, std::void_t<decltype(std::declval<T&>().mutable_header()->set_stamp_ns(int64_t{}))>>
      : std::true_type {};

 public:
  // The time this firing is for: the aligned timestamp, or the tick time of a source.
  virtual int64_t stamp_ns() const = 0;

  // The aligned packet on an input, or null when none (an optional input left unconnected, or a source that has not
  // received anything yet).
  template <class T>
  const T* input(InputPort<T> port) const {
    const Packet* p = input_packet(port.index());
    return p ? static_cast<const T*>(p->data.get()) : nullptr;
  }
  template <class T>
  std::optional<int64_t> input_stamp_ns(InputPort<T> port) const {
    const Packet* p = input_packet(port.index());
    return p ? std::optional<int64_t>(p->stamp_ns) : std::nullopt;
  }
  // True when this firing's packet on the input is not the one the previous firing of this node saw. A sampled
  // input (LATEST_BEFORE, NEAREST, any input of a source) hands the same packet to every firing until a newer one
  // comes, so this tells a new sample from a held one, e.g. a command or an event to act on once. An interpolated
  // sample is new at each firing time. An EXACT or WAIT_UNTIL packet is used by one firing only: always new. False
  // when the input has no packet. The previous firing is the one aligned before this one (by stamp), also when the
  // node runs firings concurrently.
  template <class T>
  bool is_new(InputPort<T> port) const {
    return input_is_new(port.index());
  }

  // Sends a packet on an output, stamped with the firing time or an explicit timestamp.
  template <class T>
  void emit(OutputPort<T> port, T value) {
    emit(port, std::move(value), stamp_ns());
  }
  // A message with a `header` gets the packet's stamp written into header.stamp_ns: one stamp, set by the runtime.
  template <class T>
  void emit(OutputPort<T> port, T value, int64_t stamp_ns) {
    if constexpr (has_header<T>::value) value.mutable_header()->set_stamp_ns(stamp_ns);
    emit_packet(port.index(), stamp_ns, std::make_shared<const T>(std::move(value)));
  }

  // Sources only: tick again at graph time t_ns (> now). Without it, the source's stream ends after this tick.
  virtual void schedule_tick(int64_t t_ns) = 0;

 protected:
  virtual const Packet* input_packet(int index) const = 0;
  virtual bool input_is_new(int index) const = 0;
  virtual void emit_packet(int index, int64_t stamp_ns, std::shared_ptr<const void> data) = 0;
};

// ---------------------------------------------------------------------------------------------------------------
// How Node::bind_param keeps a field of each supported type as a ParamValue: the parameter type, the field's value
// (the default) and the write-back of a value the runtime has checked.

namespace param_field {

// The double nearest the shortest decimal that reads back as `f`, so that a float default of 0.1f shows as 0.1,
// not 0.100000001.
double float_as_written(float f);

template <class Number>
double number(Number n) {
  if constexpr (std::is_same_v<Number, float>) return float_as_written(n);
  else return static_cast<double>(n);
}
template <class Number>
ParamValue pair_value(Number first, Number second) {
  return std::vector<double>{number(first), number(second)};
}
// Writes a range or 2-vector, two numbers once checked, into two fields.
template <class Number>
void assign_pair(const ParamValue& value, Number* first, Number* second) {
  const auto& pair = std::get<std::vector<double>>(value);
  PUSHFLOW_DEMAND(pair.size() == 2);
  *first = static_cast<Number>(pair[0]);
  *second = static_cast<Number>(pair[1]);
}

template <class Field, class = void>
struct Codec {
  static_assert(sizeof(Field) == 0, "unsupported parameter field type (see Node::bind_param)");
};
template <>
struct Codec<bool> {
  static constexpr ParamType kType = ParamType::kBool;
  static ParamValue value_of(bool b) { return b; }
  static void assign(const ParamValue& v, bool* field) { *field = std::get<bool>(v); }
};
template <class Int>
struct Codec<Int, std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, bool>>> {
  static constexpr ParamType kType = ParamType::kInt;
  static ParamValue value_of(Int i) { return static_cast<int64_t>(i); }
  static void assign(const ParamValue& v, Int* field) { *field = static_cast<Int>(std::get<int64_t>(v)); }
};
template <class Real>
struct Codec<Real, std::enable_if_t<std::is_floating_point_v<Real>>> {
  static constexpr ParamType kType = ParamType::kDouble;
  static ParamValue value_of(Real r) { return number(r); }
  static void assign(const ParamValue& v, Real* field) { *field = static_cast<Real>(std::get<double>(v)); }
};
template <>
struct Codec<std::string> {
  static constexpr ParamType kType = ParamType::kString;
  static ParamValue value_of(const std::string& s) { return s; }
  static void assign(const ParamValue& v, std::string* field) { *field = std::get<std::string>(v); }
};
template <>
struct Codec<std::vector<double>> {
  static constexpr ParamType kType = ParamType::kDoubleList;
  static ParamValue value_of(const std::vector<double>& list) { return list; }
  static void assign(const ParamValue& v, std::vector<double>* field) { *field = std::get<std::vector<double>>(v); }
};
template <class Real>
struct Codec<Eigen::Matrix<Real, 2, 1>> {
  static constexpr ParamType kType = ParamType::kVector2;
  static ParamValue value_of(const Eigen::Matrix<Real, 2, 1>& v) { return pair_value(v.x(), v.y()); }
  static void assign(const ParamValue& v, Eigen::Matrix<Real, 2, 1>* field) {
    assign_pair(v, &field->x(), &field->y());
  }
};
template <class Real>
struct Codec<std::optional<Eigen::Matrix<Real, 2, 1>>> {
  using Vector = Eigen::Matrix<Real, 2, 1>;
  static constexpr ParamType kType = ParamType::kVector2;
  static ParamValue value_of(const std::optional<Vector>& v) {
    return v ? Codec<Vector>::value_of(*v) : ParamValue(std::vector<double>{});
  }
  static void assign(const ParamValue& v, std::optional<Vector>* field) {
    if (std::get<std::vector<double>>(v).empty()) return field->reset();
    Vector set;
    Codec<Vector>::assign(v, &set);
    *field = set;
  }
};

}  // namespace param_field

// ---------------------------------------------------------------------------------------------------------------
// The node base class.

class Node {
 public:
  virtual ~Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // Acquire resources (files, models, threads). Parameters are readable here.
  virtual Status open(Context& ctx) {
    (void)ctx;
    return Status::Ok();
  }
  virtual Status process(ProcessContext& ctx) = 0;
  virtual Status close(Context& ctx) {
    (void)ctx;
    return Status::Ok();
  }

  const NodeContract& contract() const { return contract_; }

  // Called by the runtime (and the test fake) before open(): writes the values, by the contract's parameter index,
  // into the bound fields. The values have been checked against the contract.
  void assign_params(const std::vector<ParamValue>& values) {
    for (size_t i = 0; i < values.size() && i < binders_.size(); ++i) assign_param(static_cast<int>(i), values[i]);
  }
  void assign_param(int index, const ParamValue& value) {
    const auto i = static_cast<size_t>(index);
    if (i < binders_.size()) binders_[i](value);
  }

 protected:
  Node() = default;

  // An input port with its default wiring (see InputWiring); exact and required unless said otherwise.
  template <class T>
  InputPort<T> declare_input(std::string name, std::string doc, InputWiring wiring = {}) {
    contract_.inputs.push_back({std::move(name), port_type_of<T>(), std::move(doc), wiring.required, wiring});
    return InputPort<T>(static_cast<int>(contract_.inputs.size()) - 1);
  }
  template <class T>
  OutputPort<T> declare_output(std::string name, std::string doc) {
    contract_.outputs.push_back({std::move(name), port_type_of<T>(), std::move(doc), false, {}});
    return OutputPort<T>(static_cast<int>(contract_.outputs.size()) - 1);
  }

  // A parameter bound to a field of the node's options struct: the field's current value is the default, and the
  // runtime writes the graph's value into the field before open(). The field's type gives the parameter's:
  //   field                                   parameter   in a graph
  //   bool                                    bool        true, false
  //   any integer type                        int         42
  //   float, double                           double      0.25
  //   std::string                             string      any text
  //   std::vector<double>                     double list 1,2,3 (one number or more)
  //   Eigen::Vector2d, Eigen::Vector2f        vector x,y  1.5,-2 (two numbers; the range bounds each)
  //   std::optional of those 2-vectors        vector x,y  the same, or not set: nullopt (the default)
  // The default must satisfy the range.
  template <class Field>
  void bind_param(std::string name, Field* field, std::string doc, ParamRange range = {}) {
    using Codec = param_field::Codec<Field>;
    add_param(std::move(name), Codec::kType, Codec::value_of(*field), std::move(doc), range,
              [field](const ParamValue& v) { Codec::assign(v, field); });
  }
  // A bound parameter the graph must set (no default; the field's value is ignored).
  template <class Field>
  void bind_required_param(std::string name, Field* field, std::string doc, ParamRange range = {}) {
    bind_param(std::move(name), field, std::move(doc), range);
    contract_.params.back().required = true;
  }
  // A range [min, max], written "min,max" in a graph: the runtime checks that min <= max and that both lie in
  // `bounds`. Bound to two number fields (the defaults are their values) ...
  template <class Number>
  void bind_range(std::string name, Number* min, Number* max, std::string doc, ParamRange bounds = {}) {
    static_assert(std::is_arithmetic_v<Number> && !std::is_same_v<Number, bool>, "a range binds number fields");
    add_param(std::move(name), ParamType::kRange, param_field::pair_value(*min, *max), std::move(doc), bounds,
              [min, max](const ParamValue& v) { param_field::assign_pair(v, min, max); });
  }
  // ... or to a struct with number fields `min` and `max` ...
  template <class Range>
  void bind_range(std::string name, Range* range, std::string doc, ParamRange bounds = {}) {
    bind_range(std::move(name), &range->min, &range->max, std::move(doc), bounds);
  }
  // ... or to a std::optional of one, which stays nullopt unless the graph sets it (a default shows as unset).
  template <class Range>
  void bind_range(std::string name, std::optional<Range>* range, std::string doc, ParamRange bounds = {}) {
    const ParamValue unset_or_default =
        *range ? param_field::pair_value((*range)->min, (*range)->max) : ParamValue(std::vector<double>{});
    add_param(std::move(name), ParamType::kRange, unset_or_default, std::move(doc), bounds,
              [range](const ParamValue& v) {
                if (std::get<std::vector<double>>(v).empty()) return range->reset();
                Range r{};
                param_field::assign_pair(v, &r.min, &r.max);
                *range = r;
              });
  }
  // A string parameter restricted to `choices`, bound to a std::string field.
  void bind_choice(std::string name, std::string* field, std::vector<std::string> choices, std::string doc);
  // A string parameter whose choices name the values of an enum field: {{"kf", Filter::kKf}, {"ukf", Filter::kUkf}}.
  template <class Enum>
  void bind_choice(std::string name, Enum* field, std::initializer_list<std::pair<const char*, Enum>> choices,
                   std::string doc) {
    static_assert(std::is_enum_v<Enum>, "bind_choice with a value table needs an enum field");
    std::vector<std::pair<std::string, Enum>> table(choices.begin(), choices.end());
    std::vector<std::string> names;
    std::string default_name;
    for (const auto& [choice, value] : table) {
      names.push_back(choice);
      if (value == *field) default_name = choice;
    }
    add_param(std::move(name), ParamType::kString, default_name, std::move(doc), {},
              [field, table](const ParamValue& v) {
                for (const auto& [choice, value] : table)
                  if (choice == std::get<std::string>(v)) *field = value;
              });
    contract_.params.back().choices = std::move(names);
  }

  // Marks this node as a source: the executor ticks it (see the header comment).
  void declare_source() { contract_.is_source = true; }

 private:
  using Assign = std::function<void(const ParamValue&)>;
  // Every bind_ call ends here: the parameter joins the contract, and `assign` writes a checked value into its
  // field.
  void add_param(std::string name, ParamType type, ParamValue default_value, std::string doc, ParamRange range,
                 Assign assign);

  NodeContract contract_;
  std::vector<Assign> binders_;  // [param index]
};

// ---------------------------------------------------------------------------------------------------------------
// Plugin entry point. A plugin library libpushflow_<name>.so exports one function, made by PUSHFLOW_PLUGIN.

struct PluginEntry {
  uint32_t abi_version;
  const char* summary;
  Node* (*create)();
  void (*destroy)(Node*);
};

}  // namespace pushflow

#define PUSHFLOW_PLUGIN_ENTRY_SYMBOL "pushflow_plugin_entry"

#define PUSHFLOW_PLUGIN(NodeClass, summary_text)                                                      \
  extern "C" __attribute__((visibility("default"))) const ::pushflow::PluginEntry* pushflow_plugin_entry() { \
    static const ::pushflow::PluginEntry entry{                                                       \
        ::pushflow::kAbiVersion, summary_text, []() -> ::pushflow::Node* { return new NodeClass(); }, \
        [](::pushflow::Node* n) { delete n; }};                                                       \
    return &entry;                                                                                    \
  }
