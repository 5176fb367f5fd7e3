// The yardstick of bench/bench_python_blender.py: the same Blender::set_weights calls, made from C++ in
// the same process on the same Blender, so the ratio to the Python loop is the bindings' overhead.
#include <chrono>

#include "bindings.h"
#include "multimorph/blend/blender.h"

namespace mm::python {

void bind_bench(py::module_& m) {
  m.def(
      "_time_set_weights",
      [](Blender& blender, py::handle weights) {
        const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(weights);
        if (!a || a.ndim() != 2 || a.shape(1) != blender.num_objects())
          throw py::value_error("weights: expected an array of shape (K, N)");
        std::vector<std::vector<double>> rows;
        for (py::ssize_t k = 0; k < a.shape(0); ++k) rows.emplace_back(a.data(k, 0), a.data(k, 0) + a.shape(1));
        py::gil_scoped_release unlocked;
        const auto start = std::chrono::steady_clock::now();
        for (const auto& w : rows) blender.set_weights(w);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      py::arg("blender"), py::arg("weights"),
      "Benchmark helper (not API): seconds for blender.set_weights(w) over the K rows of weights, looped in C++.");
}

}  // namespace mm::python
