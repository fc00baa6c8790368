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
// and binds each parameter to a field with one declaring call. The runtime writes the graph's values into the bound
// fields before open(), so open() and process() read the struct and never copy parameters by hand. Treat bound
// fields as read-only once the node runs.
//
// Inputs. An input declares its default wiring: the timestamp policy (see proto/pushflow/graph.proto), whether
// samples are interpolated, and whether the port is required. A graph states only what differs.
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

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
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
inline constexpr uint32_t kAbiVersion = 2;

// ---------------------------------------------------------------------------------------------------------------
// Contract: what a node declares.

enum class ParamType { kBool, kInt, kDouble, kString, kDoubleList };
const char* to_string(ParamType type);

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
  ParamRange range;                  // numbers (and each element of a list)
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

template <class T>
class Param {
 public:
  Param() = default;
  int index() const { return index_; }
 private:
  friend class Node;
  explicit Param(int i) : index_(i) {}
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

  template <class T>
  const T& param(Param<T> p) const {
    return std::get<T>(param_value(p.index()));
  }

 protected:
  virtual const ParamValue& param_value(int index) const = 0;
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
  virtual void emit_packet(int index, int64_t stamp_ns, std::shared_ptr<const void> data) = 0;
};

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
    if (i < binders_.size() && binders_[i]) binders_[i](value);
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
  // runtime writes the graph's value into the field before open(). Field types: bool, any integer type (declared
  // as int), float or double, std::string, std::vector<double>. The default must satisfy the range.
  template <class Field>
  void bind_param(std::string name, Field* field, std::string doc, ParamRange range = {}) {
    using T = param_value_type_of<Field>;
    T default_value = static_cast<T>(*field);
    if constexpr (std::is_same_v<Field, float>) default_value = as_written(*field);  // 0.1f is 0.1, not 0.100000001
    declare_param<T>(std::move(name), std::move(default_value), std::move(doc), range);
    binders_.resize(contract_.params.size());
    binders_.back() = [field](const ParamValue& v) { *field = static_cast<Field>(std::get<T>(v)); };
  }
  // A bound parameter the graph must set (no default; the field's value is ignored).
  template <class Field>
  void bind_required_param(std::string name, Field* field, std::string doc, ParamRange range = {}) {
    bind_param(std::move(name), field, std::move(doc), range);
    contract_.params.back().required = true;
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
    declare_choice(std::move(name), default_name, std::move(names), std::move(doc));
    binders_.resize(contract_.params.size());
    binders_.back() = [field, table](const ParamValue& v) {
      for (const auto& [choice, value] : table)
        if (choice == std::get<std::string>(v)) *field = value;
    };
  }

  // An unbound parameter, read with ctx.param(handle): T is bool, int64_t, double, std::string or
  // std::vector<double>. Prefer bind_param; this form suits a value read in one place only.
  template <class T>
  Param<T> declare_param(std::string name, T default_value, std::string doc, ParamRange range = {}) {
    ParamSpec s;
    s.name = std::move(name);
    s.type = param_type_of<T>();
    s.default_value = std::move(default_value);
    s.doc = std::move(doc);
    s.range = range;
    contract_.params.push_back(std::move(s));
    return Param<T>(static_cast<int>(contract_.params.size()) - 1);
  }
  // A string parameter restricted to a set of choices.
  Param<std::string> declare_choice(std::string name, std::string default_value, std::vector<std::string> choices,
                                    std::string doc);
  // A parameter the graph must set (no default).
  template <class T>
  Param<T> declare_required_param(std::string name, std::string doc, ParamRange range = {}) {
    Param<T> p = declare_param<T>(std::move(name), T{}, std::move(doc), range);
    contract_.params.back().required = true;
    return p;
  }

  // Marks this node as a source: the executor ticks it (see the header comment).
  void declare_source() { contract_.is_source = true; }

 private:
  // The double nearest the shortest decimal that reads back as `f`.
  static double as_written(float f);
  // The parameter type that holds a field of type F.
  template <class F>
  using param_value_type_of = std::conditional_t<
      std::is_same_v<F, bool>, bool,
      std::conditional_t<std::is_integral_v<F>, int64_t, std::conditional_t<std::is_floating_point_v<F>, double, F>>>;

  template <class T>
  static constexpr ParamType param_type_of() {
    if constexpr (std::is_same_v<T, bool>) return ParamType::kBool;
    else if constexpr (std::is_same_v<T, int64_t>) return ParamType::kInt;
    else if constexpr (std::is_same_v<T, double>) return ParamType::kDouble;
    else if constexpr (std::is_same_v<T, std::string>) return ParamType::kString;
    else {
      static_assert(std::is_same_v<T, std::vector<double>>, "unsupported parameter type");
      return ParamType::kDoubleList;
    }
  }
  NodeContract contract_;
  std::vector<std::function<void(const ParamValue&)>> binders_;  // [param index]; empty for unbound parameters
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
