#pragma once
// The one timing helper of the project's benchmarks (<name>_benchmark executables; not tests): a callable run N times
// after a warm-up, summarised as mean / p50 / p99 in milliseconds, and printed as rows of a markdown table so that a
// benchmark's variants, and the baseline they are compared against, come out side by side from one run.
//
//   using namespace pushflow::testing;
//   BenchmarkTable table({"path", "mean ms", "p50 ms", "p99 ms"});
//   const Timing warp = time_calls(BenchmarkOptions{}, [&](int i) { crop_roi_warp(...); });
//   table.row({"warp", ms(warp.mean_ms), ms(warp.p50_ms), ms(warp.p99_ms)});
//
// Header-only (no link needed); single-threaded; the callables run on the calling thread.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <ctime>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace pushflow::testing {

// Which clock a call is timed with.
enum class BenchmarkClock {
  kWall,       // std::chrono::steady_clock
  kThreadCpu,  // CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID): not inflated by other processes
  kProcessCpu, // CPU time of the whole process (CLOCK_PROCESS_CPUTIME_ID): counts a library's own threads too
};

struct BenchmarkOptions {
  int warmup = 3;         // untimed calls first (caches, lazy initialisation), >= 0
  int iterations = 100;   // timed calls, >= 1
  BenchmarkClock clock = BenchmarkClock::kWall;
};

// The summary of timed calls, in milliseconds. p50 and p99 are order statistics of the sorted samples:
// sorted[n / 2] and sorted[n * 99 / 100].
struct Timing {
  int iterations = 0;
  double mean_ms = 0, p50_ms = 0, p99_ms = 0, min_ms = 0, max_ms = 0;
  std::vector<double> samples_ms;  // in call order
};

// Summarises samples (ms) that a benchmark timed itself. An empty vector gives an all-zero Timing.
inline Timing summarize(std::vector<double> samples_ms) {
  Timing t;
  t.iterations = static_cast<int>(samples_ms.size());
  t.samples_ms = samples_ms;
  if (samples_ms.empty()) return t;
  std::sort(samples_ms.begin(), samples_ms.end());
  const size_t n = samples_ms.size();
  t.mean_ms = std::accumulate(samples_ms.begin(), samples_ms.end(), 0.0) / static_cast<double>(n);
  t.p50_ms = samples_ms[n / 2];
  t.p99_ms = samples_ms[n * 99 / 100];
  t.min_ms = samples_ms.front();
  t.max_ms = samples_ms.back();
  return t;
}

// Milliseconds on `clock` since some fixed point.
inline double now_ms(BenchmarkClock clock) {
  if (clock != BenchmarkClock::kWall) {
    timespec t{};
    clock_gettime(clock == BenchmarkClock::kThreadCpu ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
  }
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Calls prepare(i) untimed, then body(i) timed, for i = 0 .. warmup + iterations - 1; the first `warmup` calls are
// not recorded. prepare sets up what one call needs (a new state, a new frame) without counting its cost.
template <class Prepare, class Body>
Timing time_calls(const BenchmarkOptions& options, Prepare&& prepare, Body&& body) {
  std::vector<double> samples;
  samples.reserve(static_cast<size_t>(std::max(options.iterations, 0)));
  for (int i = 0; i < options.warmup + options.iterations; ++i) {
    prepare(i);
    const double t0 = now_ms(options.clock);
    body(i);
    const double t1 = now_ms(options.clock);
    if (i >= options.warmup) samples.push_back(t1 - t0);
  }
  return summarize(std::move(samples));
}

// time_calls without an untimed step.
template <class Body>
Timing time_calls(const BenchmarkOptions& options, Body&& body) {
  return time_calls(options, [](int) {}, std::forward<Body>(body));
}

// A number as a table cell: printf("%.*f").
inline std::string cell(double value, int decimals = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// "mean / p50 / p99" of a Timing, in ms, as one cell.
inline std::string timing_cell(const Timing& t, int decimals = 3) {
  return cell(t.mean_ms, decimals) + " / " + cell(t.p50_ms, decimals) + " / " + cell(t.p99_ms, decimals);
}

// A markdown table on stdout: the header and its rule when constructed, then one line per row().
class BenchmarkTable {
 public:
  explicit BenchmarkTable(const std::vector<std::string>& columns) : columns_(columns.size()) {
    print(columns);
    std::string rule = "|";
    for (size_t i = 0; i < columns.size(); ++i) rule += "---|";
    std::printf("%s\n", rule.c_str());
  }
  // Cells beyond the header's count are dropped, missing ones are left empty.
  void row(std::vector<std::string> cells) const {
    cells.resize(columns_);
    print(cells);
  }

 private:
  static void print(const std::vector<std::string>& cells) {
    std::string line = "|";
    for (const std::string& c : cells) line += " " + c + " |";
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
  size_t columns_;
};

}  // namespace pushflow::testing
