// Frame-tagged poses cost the same as the untagged groups: compose and act, tagged vs untagged.
//
// Each benchmark runs one operation over 256 independent operand pairs per iteration (so the
// compiler can neither fold them nor serialise them into one long dependency chain) and reports
// the time per operation.
#include <benchmark/benchmark.h>

#include <kinema/frames.hpp>
#include <kinema/se3.hpp>

#include <random>
#include <vector>

namespace {

struct World {};
struct Body {};
struct Camera {};

constexpr int kBatch = 256;

struct Data {
  std::vector<kinema::SE3d> a, b, out;
  std::vector<kinema::SO3d> ra, rb, rout;
  std::vector<Eigen::Vector3d> p, q;
  Data() {
    std::mt19937_64 rng(20261213);
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < kBatch; ++i) {
      a.push_back(kinema::SE3d::random(rng));
      b.push_back(kinema::SE3d::random(rng));
      ra.push_back(kinema::SO3d::random(rng));
      rb.push_back(kinema::SO3d::random(rng));
      p.emplace_back(n(rng), n(rng), n(rng));
    }
    out = a;
    rout = ra;
    q = p;
  }
};

const Data& data() {
  static const Data d;
  return d;
}

void BM_SE3_Compose_Untagged(benchmark::State& state) {
  const Data& d = data();
  std::vector<kinema::SE3d> out = d.out;
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) out[i] = d.a[i] * d.b[i];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_SE3_Compose_Tagged(benchmark::State& state) {
  const Data& d = data();
  std::vector<kinema::Pose<World, Body>> a;
  std::vector<kinema::Pose<Body, Camera>> b;
  for (int i = 0; i < kBatch; ++i) {
    a.emplace_back(d.a[i]);
    b.emplace_back(d.b[i]);
  }
  std::vector<kinema::Pose<World, Camera>> out(kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) out[i] = a[i] * b[i];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_SE3_Act_Untagged(benchmark::State& state) {
  const Data& d = data();
  std::vector<Eigen::Vector3d> out = d.q;
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) out[i] = d.a[i] * d.p[i];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_SE3_Act_Tagged(benchmark::State& state) {
  const Data& d = data();
  std::vector<kinema::Pose<World, Body>> a;
  std::vector<kinema::Point<Body>> p;
  for (int i = 0; i < kBatch; ++i) {
    a.emplace_back(d.a[i]);
    p.emplace_back(d.p[i]);
  }
  std::vector<kinema::Point<World>> out(kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) out[i] = a[i] * p[i];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_SO3_Compose_Untagged(benchmark::State& state) {
  const Data& d = data();
  std::vector<kinema::SO3d> out = d.rout;
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) out[i] = d.ra[i] * d.rb[i];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_SO3_Compose_Tagged(benchmark::State& state) {
  const Data& d = data();
  std::vector<kinema::Rotation<World, Body>> a;
  std::vector<kinema::Rotation<Body, Camera>> b;
  for (int i = 0; i < kBatch; ++i) {
    a.emplace_back(d.ra[i]);
    b.emplace_back(d.rb[i]);
  }
  std::vector<kinema::Rotation<World, Camera>> out(kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) out[i] = a[i] * b[i];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

}  // namespace

BENCHMARK(BM_SE3_Compose_Untagged);
BENCHMARK(BM_SE3_Compose_Tagged);
BENCHMARK(BM_SE3_Act_Untagged);
BENCHMARK(BM_SE3_Act_Tagged);
BENCHMARK(BM_SO3_Compose_Untagged);
BENCHMARK(BM_SO3_Compose_Tagged);

BENCHMARK_MAIN();
