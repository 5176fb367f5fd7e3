# Ground-truth copies for correspondence tests and benchmarks (CGAL's remeshing and simplification,
# header-only, used here only).
add_library(mm_truth STATIC ground_truth.cpp)
target_include_directories(mm_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mm_truth PUBLIC multimorph_internal PRIVATE CGAL::CGAL)
target_compile_options(mm_truth PRIVATE -Wall -Wextra)
