// pushflow bench: what one message-hop costs in the executor, against the same chain written on raw oneTBB.
#include "cli.h"

#include <pushflow/messages.pb.h>
#include <pushflow/runtime/executor.h>
#include <pushflow/runtime/graph_file.h>

#include <spdlog/spdlog.h>
#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

namespace pushflow::cli {
namespace {

constexpr int kChainNodes = 5;  // relays after the source: 5 message-hops per message
constexpr int kThreads = 2;

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string chain_graph(int64_t messages, double rate_hz, int64_t burst, bool profiling) {
  std::string g = "executor { clock: WALL threads: " + std::to_string(kThreads) + " }\n";
  g += std::string("profiler { disabled: ") + (profiling ? "false" : "true") +
       " latency { from: \"src\" to: \"r" + std::to_string(kChainNodes) + "\" } }\n";
  g += "node { name: \"src\" plugin: \"scalar_source\" param { key: \"count\" value: \"" + std::to_string(messages) +
       "\" } param { key: \"rate_hz\" value: \"" + std::to_string(rate_hz) + "\" } param { key: \"burst\" value: \"" +
       std::to_string(burst) + "\" } }\n";
  std::string prev = "src";
  for (int i = 1; i <= kChainNodes; ++i) {
    const std::string name = "r" + std::to_string(i);
    g += "node { name: \"" + name + "\" plugin: \"scalar_relay\" input { port: \"in\" from: \"" + prev +
         ".out\" queue { capacity: 1024 } } }\n";
    prev = name;
  }
  return g;
}

struct ChainResult {
  double ns_per_hop = 0;
  double latency_p50_ns = 0;
};

// Runs the chain through the executor; returns an error text or "".
std::string run_chain(const Args& args, const std::string& text, runtime::RunReport* report) {
  runtime::GraphFile file;
  Status s = runtime::parse_graph_text(text, "<bench chain>", &file);
  runtime::PluginLoader loader(runtime::PluginLoader::default_search_path(args.plugin_paths));
  runtime::ResolvedGraph graph;
  if (s.ok()) s = runtime::validate_graph(file, loader, &graph);
  if (s.ok()) {
    runtime::Executor executor(&graph);
    s = executor.run({}, report);
  }
  return s.ok() ? "" : s.message();
}

// The same chain on raw oneTBB: each node copies the message into a new shared payload, as scalar_relay does.
using Payload = std::shared_ptr<const msg::Scalar>;

double raw_tbb_ns_per_hop(int64_t messages) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, kThreads + 1);
  tbb::task_arena arena(kThreads);
  double result = 0;
  arena.execute([&] {
    tbb::flow::graph g;
    std::vector<std::unique_ptr<tbb::flow::function_node<Payload, Payload>>> chain;
    for (int i = 0; i < kChainNodes; ++i) {
      chain.push_back(std::make_unique<tbb::flow::function_node<Payload, Payload>>(
          g, 1, [](const Payload& in) { return std::make_shared<const msg::Scalar>(*in); }));
      if (i > 0) tbb::flow::make_edge(*chain[i - 1], *chain[i]);
    }
    const int64_t t0 = now_ns();
    for (int64_t m = 0; m < messages; ++m) {
      auto s = std::make_shared<msg::Scalar>();
      s->mutable_header()->set_stamp_ns(m);
      s->set_value(static_cast<double>(m));
      chain.front()->try_put(s);
    }
    g.wait_for_all();
    result = static_cast<double>(now_ns() - t0) / static_cast<double>(messages * kChainNodes);
  });
  return result;
}

double raw_tbb_latency_ns(int repeats) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, kThreads + 1);
  tbb::task_arena arena(kThreads);
  std::vector<double> samples;
  arena.execute([&] {
    tbb::flow::graph g;
    std::atomic<int64_t> arrived{0};
    std::vector<std::unique_ptr<tbb::flow::function_node<Payload, Payload>>> chain;
    for (int i = 0; i < kChainNodes; ++i) {
      const bool last = i == kChainNodes - 1;
      chain.push_back(std::make_unique<tbb::flow::function_node<Payload, Payload>>(g, 1, [&arrived, last](const Payload& in) {
        auto out = std::make_shared<const msg::Scalar>(*in);
        if (last) arrived.store(now_ns());
        return out;
      }));
      if (i > 0) tbb::flow::make_edge(*chain[i - 1], *chain[i]);
    }
    for (int r = 0; r < repeats; ++r) {
      auto s = std::make_shared<msg::Scalar>();
      const int64_t t0 = now_ns();
      chain.front()->try_put(s);
      g.wait_for_all();
      samples.push_back(static_cast<double>(arrived.load() - t0));
    }
  });
  return median(samples);
}

}  // namespace

int bench_verb(const Args& args) {
  const int64_t messages = std::stoll(args.option("--messages", "200000"));
  const int repeats = std::stoi(args.option("--repeats", "3"));
  if (messages <= 0 || repeats <= 0) {
    std::cerr << "pushflow bench: --messages and --repeats must be positive\n";
    return kUsage;
  }
  spdlog::set_level(spdlog::level::warn);
  std::printf("pushflow bench: %d-node serial chain, %lld messages, %d threads, median of %d runs\n\n", kChainNodes,
              static_cast<long long>(messages), kThreads, repeats);

  std::vector<double> raw_hop;
  for (int r = 0; r < repeats; ++r) raw_hop.push_back(raw_tbb_ns_per_hop(messages));
  const double raw_latency = raw_tbb_latency_ns(2000);

  ChainResult with[2];  // [profiling off, on]
  for (int profiling = 0; profiling < 2; ++profiling) {
    std::vector<double> hop;
    for (int r = 0; r < repeats; ++r) {
      runtime::RunReport report;
      const std::string err = run_chain(args, chain_graph(messages, 0, 256, profiling), &report);
      if (!err.empty()) {
        std::cerr << "pushflow bench: " << err << "\n";
        return kRunFailed;
      }
      hop.push_back(static_cast<double>(report.wall_time_ns) / static_cast<double>(messages * kChainNodes));
    }
    with[profiling].ns_per_hop = median(hop);
    // Latency: one message at a time (1 kHz), measured along lineage from the source's emission to the last node's.
    runtime::RunReport report;
    const std::string err = run_chain(args, chain_graph(2000, 1000, 1, true), &report);
    if (!err.empty()) {
      std::cerr << "pushflow bench: " << err << "\n";
      return kRunFailed;
    }
    with[profiling].latency_p50_ns = static_cast<double>(report.latencies.at(0).latency_ns.quantile(0.5));
  }
  const double raw = median(raw_hop);
  std::printf("%-44s %14s %22s\n", "", "ns/message-hop", "1-message latency (us)");
  std::printf("%-44s %14.0f %22.2f\n", "raw oneTBB flow graph", raw, raw_latency * 1e-3);
  std::printf("%-44s %14.0f %22.2f\n", "pushflow executor, profiling off", with[0].ns_per_hop,
              with[0].latency_p50_ns * 1e-3);
  std::printf("%-44s %14.0f %22.2f\n", "pushflow executor, alignment + profiling on", with[1].ns_per_hop,
              with[1].latency_p50_ns * 1e-3);
  std::printf("\nprofiling cost: %+.0f ns per message-hop (%+.1f%%)\n", with[1].ns_per_hop - with[0].ns_per_hop,
              100.0 * (with[1].ns_per_hop - with[0].ns_per_hop) / with[0].ns_per_hop);
  std::printf("ratio to raw oneTBB: %.2f\n", with[1].ns_per_hop / raw);
  return kOk;
}

}  // namespace pushflow::cli
