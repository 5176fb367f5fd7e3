// Reading a ~1M-triangle closed mesh as OBJ and binary PLY: the native readers against the
// bare cost of getting the same bytes into memory (the yardstick) and against Assimp on the
// same file. bytes_per_second is the file size over the time: compare the three per format.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "multimorph/io/detail/readers.h"
#include "multimorph/io/read_mesh.h"
#include "multimorph/io/write_mesh.h"

namespace fs = std::filesystem;

namespace {

// A bumpy latitude-longitude sphere: 1000 x 500 vertices, 998 000 triangles, closed, genus 0.
mm::TriMesh bumpy_sphere(int segments = 1000, int rings = 500) {
  mm::TriMesh m;
  const double pi = std::numbers::pi;
  m.positions.push_back({0, 0, 1});
  for (int r = 1; r < rings; ++r) {
    const double theta = pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * pi * s / segments;
      const double radius = 1 + 0.05 * std::sin(7 * phi) * std::sin(5 * theta);
      m.positions.push_back(radius * mm::Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                              std::cos(theta)));
    }
  }
  m.positions.push_back({0, 0, -1});
  const int south = m.num_vertices() - 1;
  const auto at = [&](int r, int s) { return 1 + (r - 1) * segments + s % segments; };
  for (int s = 0; s < segments; ++s) m.triangles.push_back({0, at(1, s), at(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  }
  for (int s = 0; s < segments; ++s) m.triangles.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
  return m;
}

// The test files, written once, removed at exit.
struct Files {
  fs::path dir = fs::temp_directory_path() / ("mm_bench_io_" + std::to_string(::getpid()));
  fs::path obj = dir / "sphere.obj";
  fs::path ply = dir / "sphere.ply";
  Files() {
    fs::create_directories(dir);
    const mm::TriMesh mesh = bumpy_sphere();
    mm::write_mesh(obj, mesh);
    mm::write_mesh(ply, mesh);
  }
  ~Files() { fs::remove_all(dir); }
  [[nodiscard]] const fs::path& get(const std::string& ext) const { return ext == "obj" ? obj : ply; }
};
const Files& files() {
  static const Files f;
  return f;
}

void report(benchmark::State& state, const fs::path& path, int faces) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(fs::file_size(path)));
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  state.counters["faces"] = faces;
}

void BM_ReadBytes(benchmark::State& state, const std::string& ext) {
  const fs::path& path = files().get(ext);
  for (auto _ : state) {
    const mm::detail::FileBytes bytes = mm::detail::read_file(path);
    benchmark::DoNotOptimize(bytes.data.get());
  }
  report(state, path, 0);
}

void BM_Native(benchmark::State& state, const std::string& ext) {
  const fs::path& path = files().get(ext);
  int faces = 0;
  for (auto _ : state) {
    const mm::TriMesh mesh = mm::read_mesh(path);
    faces = mesh.num_faces();
    benchmark::DoNotOptimize(mesh.positions.data());
  }
  report(state, path, faces);
}

void BM_Assimp(benchmark::State& state, const std::string& ext) {
  const fs::path& path = files().get(ext);
  int faces = 0;
  for (auto _ : state) {
    const mm::TriMesh mesh = mm::detail::read_mesh_with_assimp(path);
    faces = mesh.num_faces();
    benchmark::DoNotOptimize(mesh.positions.data());
  }
  report(state, path, faces);
}

BENCHMARK_CAPTURE(BM_ReadBytes, obj, std::string("obj"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Native, obj, std::string("obj"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Assimp, obj, std::string("obj"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadBytes, ply, std::string("ply"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Native, ply, std::string("ply"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Assimp, ply, std::string("ply"))->Unit(benchmark::kMillisecond);

}  // namespace
