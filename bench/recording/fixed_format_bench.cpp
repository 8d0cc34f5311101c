// One output field, formatted as the CSV writers do it: format_fixed (std::to_chars(fixed, d)
// and its no-negative-zero fix-up) against to_chars alone and snprintf("%.*f"), which write the
// same characters. Values as trajectory.csv holds them: positions and speeds of
// a few metres (6 decimals), the same with 9 decimals, and times (3 decimals).
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdio>
#include <vector>

#include "cmasim/spec/rng.hpp"
#include "output/fixed_format.hpp"

namespace {

std::vector<double> values() {
  cmasim::Xoshiro256 rng(20261222, 0);
  std::vector<double> v(4096);
  for (double& x : v) x = rng.uniform(-25.0, 25.0);
  return v;
}

template <typename Format>
void run(benchmark::State& state, Format format) {
  const std::vector<double> v = values();
  const int decimals = static_cast<int>(state.range(0));
  char buf[64];
  std::size_t i = 0, bytes = 0;
  for (auto _ : state) {
    bytes += static_cast<std::size_t>(format(buf, v[i++ & 4095], decimals) - buf);
    benchmark::DoNotOptimize(buf);
  }
  state.counters["bytes/field"] =
      benchmark::Counter(static_cast<double>(bytes), benchmark::Counter::kAvgIterations);
}

void BM_FormatFixed(benchmark::State& state) {
  run(state, [](char* out, double x, int d) { return cmasim::format_fixed(out, x, d); });
}
void BM_ToCharsFixed(benchmark::State& state) {
  run(state, [](char* out, double x, int d) {
    return std::to_chars(out, out + 64, x, std::chars_format::fixed, d).ptr;
  });
}
void BM_Snprintf(benchmark::State& state) {
  run(state, [](char* out, double x, int d) { return out + std::snprintf(out, 64, "%.*f", d, x); });
}

BENCHMARK(BM_FormatFixed)->Arg(3)->Arg(6)->Arg(9);
BENCHMARK(BM_ToCharsFixed)->Arg(3)->Arg(6)->Arg(9);
BENCHMARK(BM_Snprintf)->Arg(3)->Arg(6)->Arg(9);

}  // namespace
