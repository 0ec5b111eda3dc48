// Frames per second of the OSMesa renderer (render/gl_renderer.h) at 1280x720 on a scene of
// about 20k triangles, alone and with PNG encoding on the FrameWriter's worker threads
// (render/png_writer.h). Besides fps, cpu_ms is the CPU time of the whole process per frame
// (all threads), which does not depend on what else runs on the machine.
//
//   build/bench/kytoon_render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Medians on the 2-core machine (Mesa 22.3.6, llvmpipe, LLVM 15), quiet (three runs differed
// by up to 15 % in render-only rate, 2 % with encoding):
//   BM_Render aa:2 (supersampling)            14.0 ms   71 fps   cpu 21.5 ms  (58-71 fps)
//   BM_Render aa:2 msaa:1                     21.5 ms   47 fps   cpu 38.1 ms
//   BM_RenderAndEncode aa:2 writers:0 (2)                53 fps   cpu 31.3 ms  (53-54 fps)
//   BM_RenderAndEncode aa:2 writers:1                    55 fps   cpu 31.1 ms
//   BM_RenderAndEncode aa:1 writers:0 (2)               105 fps   cpu 16.6 ms
// The 60 fps target with 2x2 supersampling is missed: at 60 fps two cores give 33 ms of CPU
// a frame, and a frame takes 31 ms of CPU (rendering 21-28 ms, llvmpipe rasterising 3.7 M
// samples; encoding 7 ms), so there is no slack for the two to overlap perfectly. Culling
// back faces of the closed meshes (which render/scene.h gives no way to ask for) measured
// 77 fps render-only and 64 fps with encoding.

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <Eigen/Geometry>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <string>

#include "render/gl_renderer.h"
#include "render/png_writer.h"

namespace {

using namespace kytoon::render;

constexpr int kWidth = 1280, kHeight = 720;

// An ellipsoid of semi-axes `radii` about `centre`: `slices` around x, `stacks` along x.
Mesh ellipsoid(const Vec3f& centre, const Vec3f& radii, int slices, int stacks, Rgb colour,
               float alpha = 1.0f) {
  Mesh m;
  m.colour = colour;
  m.alpha = alpha;
  const float pi = std::numbers::pi_v<float>;
  for (int i = 0; i <= stacks; ++i) {
    const float theta = pi * static_cast<float>(i) / static_cast<float>(stacks);  // from +x
    for (int j = 0; j <= slices; ++j) {
      const float phi = 2.0f * pi * static_cast<float>(j) / static_cast<float>(slices);
      const Vec3f u(std::cos(theta), std::sin(theta) * std::cos(phi),
                    std::sin(theta) * std::sin(phi));
      m.positions.push_back(centre + radii.cwiseProduct(u));
      m.normals.push_back(u.cwiseQuotient(radii).normalized());
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (slices + 1) + j); };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// An open cylinder of `radius` from a to b, `segments` around.
Mesh cylinder(const Vec3f& a, const Vec3f& b, float radius, int segments, Rgb colour) {
  Mesh m;
  m.colour = colour;
  const Vec3f axis = (b - a).normalized();
  const Vec3f e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  for (int j = 0; j <= segments; ++j) {
    const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(j) /
                      static_cast<float>(segments);
    const Vec3f n = std::cos(phi) * e1 + std::sin(phi) * e2;
    m.positions.push_back(a + radius * n);
    m.positions.push_back(b + radius * n);
    m.normals.push_back(n);
    m.normals.push_back(n);
  }
  for (int j = 0; j < segments; ++j) {
    const auto k = static_cast<std::uint32_t>(2 * j);
    m.indices.insert(m.indices.end(), {k, k + 2, k + 3, k, k + 3, k + 1});
  }
  return m;
}

// CPU time of the whole process (all threads: the caller, llvmpipe's rasteriser threads and
// the PNG workers), s. Per frame it shows what a frame costs whatever else runs on the machine:
// on 2 cores, 60 frames/s needs at most 2 / 60 s = 33 ms of CPU a frame.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::size_t triangle_count(const Frame3d& f) {
  std::size_t n = 0;
  for (const Mesh& m : f.meshes) n += m.indices.size() / 3;
  return n;
}

// A balloon (ellipsoid, 12k triangles), three fins, a payload, a translucent envelope round
// it, a tether and a ground grid: 19.6k triangles, the balloon filling about a third of the
// frame.
Frame3d bench_scene() {
  Frame3d f;
  const Vec3f c(0, 0, -20);
  f.meshes.push_back(ellipsoid(c, {6, 3, 3}, 96, 64, {0.85f, 0.35f, 0.2f}));
  for (int k = 0; k < 3; ++k) {
    const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(k) / 3.0f;
    const Vec3f off(-5.5f, 2.2f * std::cos(phi), 2.2f * std::sin(phi));
    f.meshes.push_back(ellipsoid(c + off, {1.5f, 0.3f + 1.2f * std::abs(std::sin(phi)),
                                           0.3f + 1.2f * std::abs(std::cos(phi))},
                                 32, 16, {0.3f, 0.3f, 0.35f}));
  }
  f.meshes.push_back(cylinder(c + Vec3f(0, 0, 3.0f), c + Vec3f(0, 0, 4.5f), 0.6f, 48,
                              {0.2f, 0.4f, 0.8f}));
  f.meshes.push_back(ellipsoid(c, {7.5f, 4, 4}, 64, 32, {0.6f, 0.8f, 1.0f}, 0.3f));
  Polyline tether;
  tether.colour = {0.1f, 0.1f, 0.1f};
  tether.width_px = 2.0f;
  for (int i = 0; i <= 50; ++i) {
    const float s = static_cast<float>(i) / 50.0f;
    tether.points.emplace_back(-30.0f * (1 - s), 0, -17.0f * s * s);  // winch to payload
  }
  f.lines.push_back(tether);
  for (int i = -5; i <= 5; ++i) {
    Polyline g;
    g.colour = {0.6f, 0.6f, 0.6f};
    g.points = {Vec3f(-40, 8.0f * static_cast<float>(i), 0), Vec3f(40, 8.0f * static_cast<float>(i), 0)};
    f.lines.push_back(g);
    g.points = {Vec3f(8.0f * static_cast<float>(i), -40, 0), Vec3f(8.0f * static_cast<float>(i), 40, 0)};
    f.lines.push_back(g);
  }
  f.camera.eye = {-14, -26, -12};
  f.camera.target = {-6, 0, -15};
  f.camera.fov_y_deg = 40;
  f.light.direction = {-0.4f, -0.5f, -0.75f};  // from above, behind the camera
  f.background = {0.93f, 0.95f, 0.97f};
  return f;
}

void BM_Render(benchmark::State& state) {
  const Frame3d frame = bench_scene();
  OffscreenRenderer renderer(kWidth, kHeight, static_cast<int>(state.range(0)),
                             static_cast<AntialiasMethod>(state.range(1)));
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    Image image = renderer.render(frame);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["cpu_ms"] =
      1e3 * (process_cpu_seconds() - cpu0) / static_cast<double>(state.iterations());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(triangle_count(frame));
  state.SetLabel(renderer.renderer_info());
}
// aa: OffscreenRenderer's antialias; msaa: 0 supersampling, 1 multisampling.
BENCHMARK(BM_Render)
    ->ArgNames({"aa", "msaa"})
    ->ArgsProduct({{1, 2, 3, 4}, {0}})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One write_png on the calling thread, at compression level range(0).
void BM_EncodePng(benchmark::State& state) {
  OffscreenRenderer renderer(kWidth, kHeight, 2);
  const Image image = renderer.render(bench_scene());
  const auto dir = std::filesystem::temp_directory_path() /
                   ("kytoon_render_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (auto _ : state) write_png(dir / "frame.png", image, static_cast<int>(state.range(0)));
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(dir / "frame.png"));
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_EncodePng)->ArgName("level")->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Render and write kBatch frames through one FrameWriter, finish() included, so every frame
// counted is on disk (the time column is per batch; fps is per frame). The renderer runs on
// this thread and llvmpipe's, the encoding on the writer's `writers` threads (0: one per core).
void BM_RenderAndEncode(benchmark::State& state) {
  constexpr int kBatch = 60;
  const Frame3d frame = bench_scene();
  OffscreenRenderer renderer(kWidth, kHeight, static_cast<int>(state.range(0)),
                             static_cast<AntialiasMethod>(state.range(1)));
  const auto dir = std::filesystem::temp_directory_path() /
                   ("kytoon_render_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  int threads = 0;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    FrameWriter writer(static_cast<int>(state.range(2)));
    threads = writer.threads();
    for (int i = 0; i < kBatch; ++i)
      writer.submit(dir / ("frame_" + std::to_string(i) + ".png"), renderer.render(frame));
    writer.finish();
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations() * kBatch),
                                             benchmark::Counter::kIsRate);
  state.counters["cpu_ms"] = 1e3 * (process_cpu_seconds() - cpu0) /
                            static_cast<double>(state.iterations() * kBatch);
  state.counters["writers"] = threads;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_RenderAndEncode)
    ->ArgNames({"aa", "msaa", "writers"})
    ->Args({2, 0, 0})
    ->Args({2, 0, 1})
    ->Args({2, 1, 0})
    ->Args({1, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
