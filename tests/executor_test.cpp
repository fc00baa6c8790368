// The executor on the SIM clock: each timestamp policy, each overflow policy, charged compute, stalls, errors and
// shutdown, checked deterministically through the test_recorder double.
#include "test_util.h"

#include <pushflow/pushflow.h>

#include <spdlog/sinks/ostream_sink.h>

#include <cmath>
#include <map>

namespace pushflow::testing {
namespace {

struct Record {
  int64_t stamp;
  bool has_a = false, has_b = false, has_c = false;
  int64_t a_stamp = 0, b_stamp = 0, c_stamp = 0;
  double a = 0, b = 0, c = 0;
  std::string fresh;  // the inputs whose packet was new to the firing (ProcessContext::is_new), e.g. "ab", or "-"
};

std::vector<Record> parse_records(const std::string& path) {
  std::vector<Record> out;
  for (const auto& line : read_lines(path)) {
    Record r;
    std::istringstream in(line);
    std::string a, b, c, fresh;
    in >> r.stamp >> a >> b >> c >> fresh;
    r.fresh = fresh.substr(fresh.find(':') + 1);
    auto field = [](const std::string& f, int64_t* stamp, double* value) {
      if (f.size() < 3 || f[2] == '-') return false;
      const size_t colon = f.find(':', 2);
      *stamp = std::stoll(f.substr(2, colon - 2));
      *value = std::stod(f.substr(colon + 1));
      return true;
    };
    r.has_a = field(a, &r.a_stamp, &r.a);
    r.has_b = field(b, &r.b_stamp, &r.b);
    r.has_c = field(c, &r.c_stamp, &r.c);
    out.push_back(r);
  }
  return out;
}

std::string source(const std::string& name, double rate_hz, int64_t count = 0) {
  return "node { name: \"" + name + "\" plugin: \"scalar_source\" param { key: \"rate_hz\" value: \"" +
         std::to_string(rate_hz) + "\" } param { key: \"count\" value: \"" + std::to_string(count) + "\" } }\n";
}

std::string recorder(const std::string& path, const std::string& inputs) {
  return "node { name: \"rec\" plugin: \"test_recorder\" param { key: \"path\" value: \"" + path + "\" }\n" + inputs +
         "}\n";
}

constexpr int64_t kPeriod120 = 8333333;  // ns, as scalar_source computes 1e9 / 120

TEST(Executor, ExactFiresOnlyAtCommonTimestamps) {
  const std::string path = temp_path("exact");
  const auto report = run_text("executor { clock: SIM duration_s: 2 }\n" + source("fast", 10) + source("slow", 5) +
                               recorder(path, R"(input { port: "a" from: "fast.out" } input { port: "b" from: "slow.out" })"));
  const auto records = parse_records(path);
  ASSERT_EQ(records.size(), 11u);  // 0, 0.2, ..., 2.0 s
  for (const auto& r : records) {
    ASSERT_TRUE(r.has_b);
    EXPECT_EQ(r.a_stamp, r.b_stamp);
    EXPECT_EQ(r.stamp, r.a_stamp);
  }
  EXPECT_EQ(drops(edge(report, "rec.a"), runtime::DropReason::kUnmatched), 10u);  // 0.1, 0.3, ... 1.9 s
}

TEST(Executor, AnyFiresOncePerPacketOfEitherInputOldestFirst) {
  const std::string path = temp_path("any");
  const auto report = run_text("executor { clock: SIM duration_s: 1 }\n" + source("fast", 10) + source("slow", 5) +
                               recorder(path, R"(input { port: "a" from: "fast.out" policy: ANY }
                                                 input { port: "b" from: "slow.out" policy: ANY })"));
  const auto records = parse_records(path);
  ASSERT_EQ(records.size(), 17u);  // 11 fast (0, 0.1, ..., 1.0 s) and 6 slow (0, 0.2, ..., 1.0 s) packets
  int64_t last = INT64_MIN;
  int with_a = 0, with_b = 0;
  for (const auto& r : records) {
    EXPECT_NE(r.has_a, r.has_b) << "one input per firing, at " << r.stamp;
    EXPECT_GE(r.stamp, last);  // the oldest queued stamp first
    last = r.stamp;
    with_a += r.has_a;
    with_b += r.has_b;
    EXPECT_EQ(r.has_a ? r.a_stamp : r.b_stamp, r.stamp);
  }
  EXPECT_EQ(with_a, 11);
  EXPECT_EQ(with_b, 6);
  EXPECT_EQ(edge(report, "rec.a").stats.total_drops() + edge(report, "rec.b").stats.total_drops(), 0u);
}

TEST(Executor, LatestBeforeSamplesAndHolds) {
  const std::string path = temp_path("latest");
  run_text("executor { clock: SIM duration_s: 1 }\n" + source("camera", 15) + source("pose", 120) +
           recorder(path, R"(input { port: "a" from: "camera.out" } input { port: "b" from: "pose.out" policy: LATEST_BEFORE })"));
  const auto records = parse_records(path);
  ASSERT_EQ(records.size(), 16u);  // ticks at k * 66666666 ns, k = 0..15, all within 1 s
  for (const auto& r : records) {
    ASSERT_TRUE(r.has_b);
    EXPECT_LE(r.b_stamp, r.a_stamp);
    EXPECT_LT(r.a_stamp - r.b_stamp, kPeriod120);
  }
}

TEST(Executor, IsNewTellsANewSampleFromOneHeldSinceThePreviousFiring) {
  // Frames at 10 Hz, poses at 2 Hz held over LATEST_BEFORE: the pose of 0 s is new to the frame of 0 s, then held
  // (not new) by the frames of 0.1 .. 0.4 s; the pose of 0.5 s is new to the frame of 0.5 s.
  const std::string path = temp_path("is_new");
  run_text("executor { clock: SIM duration_s: 1 }\n" + source("camera", 10) + source("pose", 2) +
           recorder(path, R"(input { port: "a" from: "camera.out" } input { port: "b" from: "pose.out" policy: LATEST_BEFORE })"));
  const auto records = parse_records(path);
  ASSERT_EQ(records.size(), 11u);
  EXPECT_EQ(records[0].fresh, "ab");
  EXPECT_EQ(records[1].fresh, "a");  // the same pose, held
  EXPECT_EQ(records[1].b_stamp, records[0].b_stamp);
  for (size_t i = 1; i < records.size(); ++i) {
    const bool new_pose = records[i].b_stamp != records[i - 1].b_stamp;
    EXPECT_EQ(records[i].fresh, new_pose ? "ab" : "a") << records[i].stamp;  // each frame (EXACT) is new
  }
}

TEST(Executor, LatestBeforeInterpolatesAtTheFrameTime) {
  const std::string path = temp_path("interp");
  run_text("executor { clock: SIM duration_s: 1 }\n" + source("camera", 15) + source("pose", 120) +
           recorder(path, R"(input { port: "a" from: "camera.out" }
                             input { port: "b" from: "pose.out" policy: LATEST_BEFORE interpolate: true })"));
  const auto records = parse_records(path);
  ASSERT_GE(records.size(), 14u);  // the last frame may wait for a pose after the end
  for (const auto& r : records) {
    ASSERT_TRUE(r.has_b);
    EXPECT_EQ(r.b_stamp, r.a_stamp);  // read at the frame's time
    // The pose counter advances by 1 every kPeriod120 ns, so its interpolated value is the time in periods.
    EXPECT_NEAR(r.b, static_cast<double>(r.a_stamp) / kPeriod120, 1e-6);
  }
}

TEST(Executor, OptionalLatestBeforeInputIsAbsentUntilItsFirstSample) {
  const std::string path = temp_path("optional");
  run_text("executor { clock: SIM duration_s: 1 }\n" + source("camera", 10) +
           R"(node { name: "late" plugin: "test_stamp_shift" param { key: "shift_ns" value: "500000000" }
                     input { port: "in" from: "camera.out" } })" +
           recorder(path, R"(input { port: "a" from: "camera.out" } input { port: "b" from: "late.out" policy: LATEST_BEFORE })"));
  const auto records = parse_records(path);
  ASSERT_EQ(records.size(), 11u);  // the recorder's b is optional: it never holds the camera back
  for (const auto& r : records) EXPECT_EQ(r.has_b, r.stamp >= 500000000) << r.stamp;
}

// Every edge records how old its packets were on arrival (graph time minus stamp): a source's own packets are
// fresh, a stream re-stamped 30 ms back arrives 30 ms old, and one stamped ahead (a prediction) counts as 0.
TEST(Executor, EachEdgeRecordsTheAgeOfItsPacketsOnArrival) {
  const std::string path = temp_path("age");
  const auto report = run_text(
      "executor { clock: SIM duration_s: 1 }\n" + source("camera", 10) +
      R"(node { name: "stale" plugin: "test_stamp_shift" param { key: "shift_ns" value: "-30000000" }
                input { port: "in" from: "camera.out" } }
         node { name: "ahead" plugin: "test_stamp_shift" param { key: "shift_ns" value: "50000000" }
                input { port: "in" from: "camera.out" } })" +
      recorder(path, R"(input { port: "a" from: "stale.out" }
                        input { port: "b" from: "ahead.out" policy: LATEST_BEFORE }
                        input { port: "c" from: "camera.out" policy: LATEST_BEFORE })"));
  const runtime::Histogram& fresh = edge(report, "stale.in").stats.age_ns;
  EXPECT_EQ(fresh.count(), 11u);
  EXPECT_EQ(fresh.max(), 0);
  const runtime::Histogram& stale = edge(report, "rec.a").stats.age_ns;
  EXPECT_EQ(stale.count(), edge(report, "rec.a").stats.received);
  EXPECT_EQ(stale.min(), 30'000'000);
  EXPECT_EQ(stale.max(), 30'000'000);
  EXPECT_EQ(edge(report, "rec.b").stats.age_ns.max(), 0);
}

TEST(Executor, NearestPicksTheClosestWithinTolerance) {
  const std::string path = temp_path("nearest");
  const auto report = run_text(
      "executor { clock: SIM duration_s: 1 }\n" + source("camera", 15) + source("pose", 120) +
      recorder(path, R"(input { port: "a" from: "camera.out" }
                        input { port: "b" from: "pose.out" policy: NEAREST tolerance_ns: 5000000 })"));
  const auto records = parse_records(path);
  ASSERT_GE(records.size(), 14u);
  for (const auto& r : records) {
    ASSERT_TRUE(r.has_b);
    EXPECT_LE(std::llabs(r.b_stamp - r.a_stamp), kPeriod120 / 2 + 1);
  }
  EXPECT_EQ(drops(edge(report, "rec.a"), runtime::DropReason::kNoMatchWithinTolerance), 0u);
}

TEST(Executor, NearestDropsFramesWithNothingWithinTolerance) {
  const std::string path = temp_path("nearest_tight");
  const auto report = run_text(
      "executor { clock: SIM duration_s: 1 }\n" + source("camera", 15) + source("pose", 50) +
      recorder(path, R"(input { port: "a" from: "camera.out" }
                        input { port: "b" from: "pose.out" policy: NEAREST tolerance_ns: 1000000 })"));
  const auto records = parse_records(path);
  const uint64_t dropped = drops(edge(report, "rec.a"), runtime::DropReason::kNoMatchWithinTolerance);
  EXPECT_GT(dropped, 0u);
  for (const auto& r : records) EXPECT_LE(std::llabs(r.b_stamp - r.a_stamp), 1000000);
  EXPECT_EQ(records.size() + edge(report, "rec.a").stats.total_drops(), edge(report, "rec.a").stats.received);
}

TEST(Executor, WaitUntilPairsEachPredictionWithTheFirstFrameAtOrAfterIt) {
  const std::string path = temp_path("wait_until");
  const auto report = run_text(
      "executor { clock: SIM duration_s: 2 }\n" + source("state", 10) + source("camera", 30) +
      R"(node { name: "predictor" plugin: "test_stamp_shift" param { key: "shift_ns" value: "50000000" }
                input { port: "in" from: "state.out" } })" +
      recorder(path, R"(input { port: "a" from: "camera.out" queue { capacity: 4 overflow: DROP_OLDEST } }
                        input { port: "b" from: "predictor.out" policy: WAIT_UNTIL })"));
  const auto records = parse_records(path);
  ASSERT_EQ(records.size(), 20u);  // one per prediction valid at 0.05, 0.15, ..., 1.95 s
  for (const auto& r : records) {
    ASSERT_TRUE(r.has_b);
    EXPECT_GE(r.a_stamp, r.b_stamp);
    EXPECT_LT(r.a_stamp - r.b_stamp, 33333334);  // the first frame at or after it
  }
  EXPECT_GT(drops(edge(report, "rec.a"), runtime::DropReason::kOlderThanWaitUntil), 0u);
}

std::string slow_consumer_graph(const std::string& overflow, int capacity, double duration_s = 1) {
  return "executor { clock: SIM duration_s: " + std::to_string(duration_s) + " }\n" + source("camera", 100) +
         R"(node { name: "slow" plugin: "test_busy_relay" charge { mode: FIXED fixed_ms: 50 }
                   input { port: "in" from: "camera.out" queue { capacity: )" +
         std::to_string(capacity) + " overflow: " + overflow + " } } }\n";
}

TEST(Executor, DropOldestKeepsTheFreshestAndCountsDrops) {
  const auto report = run_text(slow_consumer_graph("DROP_OLDEST", 2));
  const auto& e = edge(report, "slow.in");
  EXPECT_EQ(node(report, "slow").profile.invocations, 21u);  // busy 50 ms per call: fires at 0, 50, ..., 1000 ms
  EXPECT_GT(drops(e, runtime::DropReason::kOverflowDropOldest), 70u);
  EXPECT_EQ(e.stats.max_depth, 2u);
  const uint64_t accounted = node(report, "slow").profile.invocations + e.stats.total_drops();
  EXPECT_EQ(accounted, e.stats.received);
}

TEST(Executor, DropNewestRefusesNewPackets) {
  const auto report = run_text(slow_consumer_graph("DROP_NEWEST", 2));
  const auto& e = edge(report, "slow.in");
  EXPECT_GT(drops(e, runtime::DropReason::kOverflowDropNewest), 70u);
  EXPECT_EQ(drops(e, runtime::DropReason::kOverflowDropOldest), 0u);
  EXPECT_EQ(node(report, "slow").profile.invocations + e.stats.total_drops(), e.stats.received);
}

TEST(Executor, BlockThrottlesTheProducerWithoutDrops) {
  const auto report = run_text(slow_consumer_graph("BLOCK", 2));
  const auto& e = edge(report, "slow.in");
  EXPECT_EQ(e.stats.total_drops() - drops(e, runtime::DropReason::kLeftAtShutdown), 0u);
  // The camera could tick 101 times in 1 s; held back by the 50 ms consumer it ticks about 20 + capacity times.
  EXPECT_LE(node(report, "camera").profile.invocations, 24u);
  EXPECT_GE(node(report, "slow").profile.invocations, 19u);
}

TEST(Executor, ShutdownAccountsForEveryQueuedPacket) {
  const auto report = run_text(slow_consumer_graph("DROP_OLDEST", 8, 0.5));
  const auto& e = edge(report, "slow.in");
  EXPECT_EQ(report.end_reason, runtime::EndReason::kDuration);
  EXPECT_GT(drops(e, runtime::DropReason::kLeftAtShutdown), 0u);
  EXPECT_EQ(node(report, "slow").profile.invocations + e.stats.total_drops(), e.stats.received);
}

TEST(Executor, ChargedComputeDelaysOutputsInVirtualTime) {
  const auto report = run_text(R"(
executor { clock: SIM duration_s: 1 }
profiler { latency { from: "camera" to: "slow" } }
)" + source("camera", 10) + R"(
node { name: "slow" plugin: "test_busy_relay" charge { mode: FIXED fixed_ms: 30 } input { port: "in" from: "camera.out" } }
)");
  ASSERT_EQ(report.latencies.size(), 1u);
  const auto& l = report.latencies[0].latency_ns;
  EXPECT_GE(l.count(), 9u);
  EXPECT_EQ(l.min(), 30'000'000);
  EXPECT_EQ(l.max(), 30'000'000);
}

TEST(Executor, MaxRateDecimatesAFastStream) {
  const std::string path = temp_path("rate");
  const auto report = run_text("executor { clock: SIM duration_s: 1 }\n" + source("pose", 120) + R"(
node { name: "rec" plugin: "test_recorder" max_rate_hz: 10 param { key: "path" value: ")" + path + R"(" }
       input { port: "a" from: "pose.out" } }
)");
  const auto records = parse_records(path);
  ASSERT_EQ(records.size(), 11u);  // 0, 0.1, ..., 1.0 s out of 121 states
  for (size_t i = 1; i < records.size(); ++i) EXPECT_NEAR(records[i].stamp - records[i - 1].stamp, 1e8, kPeriod120);
  EXPECT_EQ(drops(edge(report, "rec.a"), runtime::DropReason::kRateLimited), 110u);
}

TEST(Executor, EndOfStreamWhenEverySourceHasFinished) {
  const std::string path = temp_path("eos");
  const auto report = run_text(source("src", 100, 5) + recorder(path, R"(input { port: "a" from: "src.out" })"));
  EXPECT_EQ(report.end_reason, runtime::EndReason::kEndOfStream);
  EXPECT_EQ(parse_records(path).size(), 5u);
}

// A node reads the running graph's figures (Context::graph_figures): its own recorded means as they grow, another
// node's firings and compute time, and the latency pairs.
TEST(Executor, ANodeReadsTheGraphsFiguresWhileItRuns) {
  const auto report = run_text("profiler { latency { from: \"src\" to: \"relay\" } }\n" + source("src", 100, 10) + R"(
node { name: "relay" plugin: "scalar_relay" input { port: "in" from: "src.out" } }
node { name: "fig" plugin: "test_figures" param { key: "watch" value: "relay" } input { port: "in" from: "relay.out" } }
)");
  EXPECT_EQ(report.metrics.at("fig.tick"), 1.0);
  EXPECT_EQ(report.metrics.at("fig.seen_tick"), 1.0);  // its own figure, from its second firing on
  EXPECT_EQ(report.metrics.at("fig.watched_invocations"), 10.0);
  EXPECT_GT(report.metrics.at("fig.watched_compute_ms"), 0.0);
  EXPECT_EQ(report.metrics.at("fig.latencies"), 1.0);
  EXPECT_EQ(report.metrics.at("fig.latency_count"), 10.0);
}

TEST(Executor, NodeErrorsAndExceptionsAreCountedAndTheGraphGoesOn) {
  const std::string path = temp_path("errors");
  const auto report = run_text(source("src", 100, 10) + R"(
node { name: "thrower" plugin: "test_busy_relay" param { key: "throw_at_value" value: "3" }
       input { port: "in" from: "src.out" } }
node { name: "rec" plugin: "test_recorder" param { key: "path" value: ")" + path +
                               R"(" } param { key: "fail_at_value" value: "7" }
       input { port: "a" from: "thrower.out" } }
)");
  EXPECT_EQ(node(report, "thrower").profile.errors, 1u);
  EXPECT_EQ(node(report, "rec").profile.errors, 1u);
  EXPECT_EQ(parse_records(path).size(), 9u);  // value 3 never got through
  EXPECT_EQ(report.node_errors(), 2u);
}

TEST(Executor, StallIsReportedWithWhatEachNodeWaitsFor) {
  const std::string path = temp_path("stall");
  Status status;
  const auto report =
      run_text("executor { clock: SIM duration_s: 10 }\n" + source("camera", 100) + source("once", 10, 1) +
                   recorder(path, R"(input { port: "a" from: "camera.out" queue { capacity: 2 overflow: BLOCK } }
                                     input { port: "b" from: "once.out" policy: WAIT_UNTIL })"),
               &status);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(report.end_reason, runtime::EndReason::kStalled);
  EXPECT_NE(status.message().find("node 'rec': input 'a' (EXACT): 2/2 queued"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("(full, BLOCK)"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("input 'b' (WAIT_UNTIL): empty"), std::string::npos) << status.message();
}

TEST(Executor, OpenFailureStopsTheGraphAndNamesTheNode) {
  Loaded g;
  ASSERT_TRUE(load_text(source("src", 10, 2) + recorder("/nonexistent/dir/x.txt", R"(input { port: "a" from: "src.out" })"), &g).ok());
  runtime::Executor executor(&g.graph);
  runtime::RunReport report;
  const Status s = executor.run({}, &report);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("node 'rec' (plugin 'test_recorder') failed to open: cannot write /nonexistent/dir/x.txt"),
            std::string::npos)
      << s.message();
}

std::string determinism_graph(const std::string& path, int threads) {
  return "executor { clock: SIM duration_s: 3 threads: " + std::to_string(threads) + " }\n" + source("camera", 15) +
         source("pose", 120) + source("state", 10) +
         R"(node { name: "predictor" plugin: "test_stamp_shift" param { key: "shift_ns" value: "40000000" }
                   input { port: "in" from: "state.out" } }
            node { name: "slow" plugin: "test_busy_relay" charge { mode: FIXED fixed_ms: 45 }
                   input { port: "in" from: "camera.out" queue { capacity: 2 overflow: DROP_OLDEST } } })" +
         recorder(path, R"(input { port: "a" from: "slow.out" }
                           input { port: "b" from: "predictor.out" policy: WAIT_UNTIL }
                           input { port: "c" from: "pose.out" policy: LATEST_BEFORE interpolate: true })");
}

TEST(Executor, SimClockIsDeterministicAcrossRunsAndThreadCounts) {
  const std::string p1 = temp_path("det1"), p2 = temp_path("det2"), p3 = temp_path("det3");
  run_text(determinism_graph(p1, 2));
  run_text(determinism_graph(p2, 2));
  run_text(determinism_graph(p3, 1));
  const auto a = read_lines(p1);
  EXPECT_GT(a.size(), 10u);
  EXPECT_EQ(a, read_lines(p2));
  EXPECT_EQ(a, read_lines(p3));
}

TEST(Executor, WallClockRunsInRealTime) {
  const std::string path = temp_path("wall");
  const auto report = run_text("executor { clock: WALL duration_s: 0.3 }\n" + source("src", 100) +
                               recorder(path, R"(input { port: "a" from: "src.out" })"));
  EXPECT_EQ(report.end_reason, runtime::EndReason::kDuration);
  EXPECT_GE(report.wall_time_ns, 300'000'000);
  const size_t n = parse_records(path).size();
  EXPECT_GE(n, 10u);  // 100 Hz for 0.3 s is 30 ticks; a loaded machine may lag behind, never run ahead
  EXPECT_LE(n, 32u);
}

// ---------------------------------------------------------------------------------------------------------------
// Behaviour no plugin shows, through nodes defined here that take the place of a test_busy_relay ("in" -> "out").

// Runs `text` with node `name` replaced by `node`; `g` keeps the graph (and its nodes) alive for the caller.
Status run_replacing(const std::string& text, const std::string& name, Node* node, Loaded* g,
                     runtime::RunReport* report) {
  const Status s = load_text(text, g);
  if (!s.ok()) return s;
  g->graph.nodes[g->graph.node_index.at(name)].node = runtime::NodePtr(node, [](Node* n) { delete n; });
  runtime::Executor executor(&g->graph);
  return executor.run({}, report);
}

std::string relay_graph(const std::string& path, const std::string& executor = "") {
  return executor + source("src", 100, 10) +
         R"(node { name: "relay" plugin: "test_busy_relay" input { port: "in" from: "src.out" } })" +
         recorder(path, R"(input { port: "a" from: "relay.out" })");
}

// Everything logged while it lives (node loggers are cloned from the default logger when a run starts).
class CapturedLog {
 public:
  CapturedLog() : previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(
        std::make_shared<spdlog::logger>("captured", std::make_shared<spdlog::sinks::ostream_sink_mt>(text_)));
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  std::string text() const { return text_.str(); }
  size_t count(const std::string& what) const {
    size_t n = 0;
    const std::string t = text();
    for (size_t at = t.find(what); at != std::string::npos; at = t.find(what, at + 1)) ++n;
    return n;
  }

 private:
  std::ostringstream text_;
  std::shared_ptr<spdlog::logger> previous_;
};

// Emits each input twice: at its stamp, then 1 ns earlier, which breaks the port's timestamp order.
class RewindingRelay : public Node {
 public:
  RewindingRelay() {
    in_ = declare_input<msg::Scalar>("in", "value");
    out_ = declare_output<msg::Scalar>("out", "the value at its stamp, then at stamp - 1 ns");
  }
  Status process(ProcessContext& ctx) override {
    ctx.emit(out_, *ctx.input(in_), ctx.stamp_ns());
    ctx.emit(out_, *ctx.input(in_), ctx.stamp_ns() - 1);
    return Status::Ok();
  }

 private:
  InputPort<msg::Scalar> in_;
  OutputPort<msg::Scalar> out_;
};

TEST(Executor, DecreasingOutputStampsAreDroppedCountedAndLoggedOncePerPort) {
  const std::string path = temp_path("rewind");
  CapturedLog log;
  Loaded g;
  runtime::RunReport report;
  const Status s = run_replacing(relay_graph(path), "relay", new RewindingRelay, &g, &report);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(parse_records(path).size(), 10u);
  const auto& e = edge(report, "rec.a");
  EXPECT_EQ(drops(e, runtime::DropReason::kStampDecreased), 10u);
  EXPECT_EQ(e.stats.received, 20u);
  EXPECT_EQ(node(report, "rec").profile.invocations + e.stats.total_drops(), e.stats.received);
  EXPECT_EQ(log.count("is older than the previous"), 1u) << log.text();
}

// Throws something that is no std::exception from one of its lifecycle calls.
class ThrowingRelay : public Node {
 public:
  enum class Where { kOpen, kProcess, kClose };
  explicit ThrowingRelay(Where where) : where_(where) {
    in_ = declare_input<msg::Scalar>("in", "value");
    out_ = declare_output<msg::Scalar>("out", "the same value");
  }
  Status open(Context&) override {
    if (where_ == Where::kOpen) throw 42;
    return Status::Ok();
  }
  Status process(ProcessContext& ctx) override {
    if (where_ == Where::kProcess && ctx.input(in_)->value() == 3) throw 42;
    ctx.emit(out_, *ctx.input(in_));
    return Status::Ok();
  }
  Status close(Context&) override {
    if (where_ == Where::kClose) throw 42;
    return Status::Ok();
  }

 private:
  Where where_;
  InputPort<msg::Scalar> in_;
  OutputPort<msg::Scalar> out_;
};

TEST(Executor, OpenThrowingANonStdExceptionFailsTheRunAndNamesTheNode) {
  Loaded g;
  runtime::RunReport report;
  const Status s =
      run_replacing(relay_graph(temp_path("throw_open")), "relay", new ThrowingRelay(ThrowingRelay::Where::kOpen), &g,
                    &report);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("node 'relay' (plugin 'test_busy_relay') failed to open: unknown exception escaped open()"),
            std::string::npos)
      << s.message();
  EXPECT_EQ(report.end_reason, runtime::EndReason::kNotRun);
}

TEST(Executor, CloseThrowingANonStdExceptionIsLoggedAndLaterNodesStillClose) {
  const std::string path = temp_path("throw_close");
  CapturedLog log;
  Loaded g;
  runtime::RunReport report;
  const Status s = run_replacing(relay_graph(path), "relay", new ThrowingRelay(ThrowingRelay::Where::kClose), &g, &report);
  ASSERT_TRUE(s.ok()) << s.message();
  // The recorder comes after the relay and flushes its file in close(); `g` still holds it, so only its close wrote.
  EXPECT_EQ(parse_records(path).size(), 10u);
  EXPECT_EQ(log.count("node 'relay' (plugin 'test_busy_relay') failed to close: unknown exception escaped close()"),
            1u)
      << log.text();
}

TEST(Executor, ProcessThrowingANonStdExceptionIsCountedAndTheGraphGoesOn) {
  const std::string path = temp_path("throw_process");
  Loaded g;
  runtime::RunReport report;
  const Status s =
      run_replacing(relay_graph(path), "relay", new ThrowingRelay(ThrowingRelay::Where::kProcess), &g, &report);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(node(report, "relay").profile.errors, 1u);
  EXPECT_EQ(report.end_reason, runtime::EndReason::kEndOfStream);
}

// Asks the executor to stop when it sees the value 3.
class StoppingRelay : public Node {
 public:
  StoppingRelay() {
    in_ = declare_input<msg::Scalar>("in", "value");
    out_ = declare_output<msg::Scalar>("out", "the same value");
  }
  Status process(ProcessContext& ctx) override {
    if (ctx.input(in_)->value() == 3) ctx.request_stop("saw 3");
    ctx.emit(out_, *ctx.input(in_));
    return Status::Ok();
  }

 private:
  InputPort<msg::Scalar> in_;
  OutputPort<msg::Scalar> out_;
};

TEST(Executor, StopRequestIsTheEndReasonAndNamesTheNode) {
  Loaded g;
  runtime::RunReport report;
  const std::string text = "executor { clock: SIM duration_s: 10 }\n" + source("src", 100) +
                           R"(node { name: "relay" plugin: "test_busy_relay" input { port: "in" from: "src.out" } })" +
                           recorder(temp_path("stop"), R"(input { port: "a" from: "relay.out" })");
  ASSERT_TRUE(run_replacing(text, "relay", new StoppingRelay, &g, &report).ok());
  EXPECT_EQ(report.end_reason, runtime::EndReason::kStopRequested);
  EXPECT_EQ(report.stop_request, "relay: saw 3");
  EXPECT_EQ(report.end_text(), "stopped by relay: saw 3");
  EXPECT_LT(report.graph_time_ns, 1'000'000'000);  // long before the 10 s duration
}

TEST(Executor, EndReasonsHaveStableNames) {
  using runtime::EndReason;
  EXPECT_STREQ(runtime::to_string(EndReason::kNotRun), "not_run");
  EXPECT_STREQ(runtime::to_string(EndReason::kDuration), "duration");
  EXPECT_STREQ(runtime::to_string(EndReason::kEndOfStream), "end_of_stream");
  EXPECT_STREQ(runtime::to_string(EndReason::kStopRequested), "stop_requested");
  EXPECT_STREQ(runtime::to_string(EndReason::kInterrupted), "interrupted");
  EXPECT_STREQ(runtime::to_string(EndReason::kStalled), "stalled");
  runtime::RunReport report;
  EXPECT_EQ(report.end_reason, EndReason::kNotRun);
  report.end_reason = EndReason::kStalled;
  EXPECT_EQ(report.end_text(), "stalled");
}

TEST(Executor, InterruptIsTheEndReason) {
  Loaded g;
  ASSERT_TRUE(load_text("executor { clock: SIM duration_s: 10 }\n" + source("src", 100), &g).ok());
  const std::atomic<bool> interrupt{true};
  runtime::RunOptions options;
  options.interrupt = &interrupt;
  runtime::Executor executor(&g.graph);
  runtime::RunReport report;
  ASSERT_TRUE(executor.run(options, &report).ok());
  EXPECT_EQ(report.end_reason, runtime::EndReason::kInterrupted);
  EXPECT_EQ(report.end_text(), "interrupted");
}

}  // namespace
}  // namespace pushflow::testing
