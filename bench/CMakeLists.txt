# Google Benchmark programs: one executable per bench_*.cpp (-DMM_BUILD_BENCHMARKS=ON, or
# `cmake --preset bench`). Run them from the build tree, e.g. build/bench/bench/bench_io.
find_package(benchmark REQUIRED)

file(GLOB MM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${MM_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  # benchmark_main supplies main() unless the program defines its own.
  target_link_libraries(${name} PRIVATE multimorph_internal mm_truth benchmark::benchmark benchmark::benchmark_main TBB::tbb)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endforeach()
# bench_rigid measures the substitution against CHOLMOD's own solve on one factor.
target_link_libraries(bench_rigid PRIVATE SuiteSparse::CHOLMOD)
