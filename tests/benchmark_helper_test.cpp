// pushflow/testing/benchmark.h: the order statistics, the warm-up and the untimed step.
#include <pushflow/testing/benchmark.h>

#include <gtest/gtest.h>

#include <vector>

namespace pushflow::testing {
namespace {

TEST(BenchmarkHelper, SummarizeGivesMeanMedianAndP99) {
  std::vector<double> samples;
  for (int i = 100; i >= 1; --i) samples.push_back(i);  // 1 .. 100 ms, in reverse order
  const Timing t = summarize(samples);
  EXPECT_EQ(t.iterations, 100);
  EXPECT_DOUBLE_EQ(t.mean_ms, 50.5);
  EXPECT_DOUBLE_EQ(t.p50_ms, 51);  // sorted[50]
  EXPECT_DOUBLE_EQ(t.p99_ms, 100);  // sorted[99]
  EXPECT_DOUBLE_EQ(t.min_ms, 1);
  EXPECT_DOUBLE_EQ(t.max_ms, 100);
  EXPECT_EQ(t.samples_ms, samples);
  EXPECT_EQ(summarize({}).iterations, 0);
}

TEST(BenchmarkHelper, TimeCallsWarmsUpThenTimesOnlyTheBody) {
  std::vector<int> prepared, called;
  BenchmarkOptions options;
  options.warmup = 2;
  options.iterations = 5;
  const Timing t = time_calls(
      options, [&](int i) { prepared.push_back(i); }, [&](int i) { called.push_back(i); });
  EXPECT_EQ(t.iterations, 5);
  EXPECT_EQ(prepared, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(called, prepared);
  EXPECT_GE(t.min_ms, 0.0);
}

TEST(BenchmarkHelper, CellsFormatMilliseconds) {
  Timing t;
  t.mean_ms = 1.23456;
  t.p50_ms = 1.2;
  t.p99_ms = 3;
  EXPECT_EQ(cell(1.23456, 2), "1.23");
  EXPECT_EQ(timing_cell(t, 1), "1.2 / 1.2 / 3.0");
}

}  // namespace
}  // namespace pushflow::testing
