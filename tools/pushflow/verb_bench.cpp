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
#include <thread>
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

// One message at a time (1 kHz), put in from a thread outside the arena as the executor's source scheduler does;
// latency from the put to the last node's body.
double raw_tbb_latency_ns(int messages) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, kThreads + 1);
  tbb::task_arena arena(kThreads, 0);
  std::vector<double> samples;
  std::unique_ptr<tbb::flow::graph> g;
  std::vector<std::unique_ptr<tbb::flow::function_node<Payload, Payload>>> chain;
  arena.execute([&] {
    g = std::make_unique<tbb::flow::graph>();
    for (int i = 0; i < kChainNodes; ++i) {
      const bool last = i == kChainNodes - 1;
      chain.push_back(std::make_unique<tbb::flow::function_node<Payload, Payload>>(
          *g, 1, [&samples, last](const Payload& in) {
            auto out = std::make_shared<const msg::Scalar>(*in);
            if (last) samples.push_back(static_cast<double>(now_ns() - in->header().stamp_ns()));
            return out;
          }));
      if (i > 0) tbb::flow::make_edge(*chain[i - 1], *chain[i]);
    }
  });
  for (int m = 0; m < messages; ++m) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    auto s = std::make_shared<msg::Scalar>();
    s->mutable_header()->set_stamp_ns(now_ns());
    chain.front()->try_put(s);
  }
  arena.execute([&] { g->wait_for_all(); });
  return median(samples);
}

}  // namespace

int bench_verb(const Args& args) {
  const int64_t messages = args.messages;  // main.cpp checked both are positive
  const int repeats = args.repeats;
  spdlog::set_level(spdlog::level::warn);
  std::printf("pushflow bench: %d-node serial chain, %lld messages, %d threads, median of %d runs\n\n", kChainNodes,
              static_cast<long long>(messages), kThreads, repeats);

  // Interleaved repeats (raw, off, on, raw, off, on, ...), so a noisy machine hits all three alike.
  std::vector<double> raw_hop, hop[2], ratio;
  for (int r = 0; r < repeats; ++r) {
    raw_hop.push_back(raw_tbb_ns_per_hop(messages));
    for (int profiling = 0; profiling < 2; ++profiling) {
      runtime::RunReport report;
      const std::string err = run_chain(args, chain_graph(messages, 0, 256, profiling), &report);
      if (!err.empty()) {
        std::cerr << "pushflow bench: " << err << "\n";
        return kRunFailed;
      }
      hop[profiling].push_back(static_cast<double>(report.wall_time_ns) / static_cast<double>(messages * kChainNodes));
    }
    ratio.push_back(hop[1].back() / raw_hop.back());
  }
  const double raw_latency = raw_tbb_latency_ns(2000);
  // Latency: one message at a time (1 kHz), measured by the profiler along lineage from the source's emission to the
  // last node's (so only with profiling on).
  runtime::RunReport latency_report;
  const std::string err = run_chain(args, chain_graph(2000, 1000, 1, true), &latency_report);
  if (!err.empty()) {
    std::cerr << "pushflow bench: " << err << "\n";
    return kRunFailed;
  }
  const double latency_ns = static_cast<double>(latency_report.latencies.at(0).latency_ns.quantile(0.5));
  const double off = median(hop[0]), on = median(hop[1]);
  const double raw = median(raw_hop);
  std::printf("%-44s %14s %22s\n", "", "ns/message-hop", "1-message latency p50 (us)");
  std::printf("%-44s %14.0f %22.2f\n", "raw oneTBB flow graph", raw, raw_latency * 1e-3);
  std::printf("%-44s %14.0f %22s\n", "pushflow executor, profiling off", off, "-");
  std::printf("%-44s %14.0f %22.2f\n", "pushflow executor, alignment + profiling on", on, latency_ns * 1e-3);
  std::printf("(throughput: medians of interleaved runs; latency: 2000 messages at 1 kHz put in from outside)\n");
  std::printf("\nprofiling cost: %+.0f ns per message-hop (%+.1f%%)\n", on - off, 100.0 * (on - off) / off);
  std::printf("ratio to raw oneTBB: %.2f\n", median(ratio));
  return kOk;
}

}  // namespace pushflow::cli
