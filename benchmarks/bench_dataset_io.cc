// Dataset reader and writer: throughput (MB/s of CSV) and, for a million rows,
// the reader's peak heap use relative to the bytes of the numbers it holds.
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include <benchmark/benchmark.h>

#include "benchmarks/bench_main.h"
#include "core/dataset_io.h"
#include "datasets/simulator.h"

// Counting allocator: current and peak heap bytes of this program.
namespace {
std::atomic<long long> g_current{0}, g_peak{0};
void Track(long long delta) {
  const long long now = g_current.fetch_add(delta) + delta;
  long long peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n + 16);
  if (!p) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = n;
  Track(static_cast<long long>(n));
  return static_cast<char*>(p) + 16;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  char* base = static_cast<char*>(p) - 16;
  Track(-static_cast<long long>(*reinterpret_cast<std::size_t*>(base)));
  std::free(base);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace mubench {
namespace {

const std::string& Dir() {
  static const std::string dir = [] {
    auto d = std::filesystem::temp_directory_path() / "mubench-bench-io";
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

const Dataset& PaperDataset() {
  static const Dataset ds = [] {
    SimulationConfig cfg;
    cfg.roads = {{"dry", 0.9}, {"wet", 0.6}, {"snow", 0.2}, {"ice", 0.05}};
    cfg.mode = RoadMode::kConcat;
    return Simulate(cfg);
  }();
  return ds;
}

void BM_WriteDataset(benchmark::State& state) {
  const Dataset& ds = PaperDataset();
  const std::string stem = Dir() + "/write";
  for (auto _ : state) WriteDataset(ds, stem);
  state.SetBytesProcessed(state.iterations() * static_cast<long long>(std::filesystem::file_size(stem + ".csv")));
  state.counters["rows"] = static_cast<double>(ds.rows());
}

void BM_ReadDataset(benchmark::State& state) {
  const std::string stem = Dir() + "/read";
  WriteDataset(PaperDataset(), stem);
  for (auto _ : state) {
    const Dataset back = ReadDataset(stem);
    benchmark::DoNotOptimize(back.rows());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<long long>(std::filesystem::file_size(stem + ".csv")));
}

// One million rows (fewer in the CTest smoke run) of the simulator's columns.
void BM_ReadMillionRows(benchmark::State& state) {
  const bool smoke = std::getenv("MUBENCH_BENCH_SMOKE") != nullptr;
  const std::size_t rows = smoke ? 20000 : 1000000;
  const std::string stem = Dir() + "/million";
  {
    const Dataset& src = PaperDataset();
    Dataset big;
    big.meta = src.meta;
    big.meta.segments.clear();
    const double dt = 1.0 / 426.0;
    for (std::size_t c = 0; c < src.num_columns(); ++c) {
      std::vector<double> col(rows);
      for (std::size_t r = 0; r < rows; ++r)
        col[r] = src.names()[c] == "t" ? static_cast<double>(r) * dt : src.column(c)[r % src.rows()];
      big.AddColumn(src.names()[c], std::move(col));
    }
    WriteDataset(big, stem);
  }
  const double number_bytes = static_cast<double>(rows) * static_cast<double>(PaperDataset().num_columns()) * sizeof(double);
  double ratio = 0;
  for (auto _ : state) {
    const long long before = g_current.load();
    g_peak.store(before);
    {
      const Dataset back = ReadDataset(stem);
      benchmark::DoNotOptimize(back.rows());
    }
    ratio = static_cast<double>(g_peak.load() - before) / number_bytes;
  }
  state.SetBytesProcessed(state.iterations() * static_cast<long long>(std::filesystem::file_size(stem + ".csv")));
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["peak_heap_over_numbers"] = ratio;
  std::filesystem::remove(stem + ".csv");
}

BENCHMARK(BM_WriteDataset)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadDataset)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadMillionRows)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace mubench

MUBENCH_BENCHMARK_MAIN();
