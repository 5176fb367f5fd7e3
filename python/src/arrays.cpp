// NumPy arrays in and out (bindings.h states the conventions).
#include <cstring>
#include <utility>

#include "bindings.h"

namespace mm::python {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Tri) == 3 * sizeof(int),
              "positions and triangles must be packed rows for the zero-copy arrays");

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// An ndarray as it is, or a list (or other sequence) converted with `dtype`.
py::array as_array(py::handle obj, const char* dtype) {
  if (py::isinstance<py::array>(obj)) return py::reinterpret_borrow<py::array>(obj);
  return py::module_::import("numpy").attr("asarray")(obj, dtype);
}

void require_rows3(const py::array& a, const std::string& name, const char* what, const char* rows_name, long rows) {
  const std::string expected = "(" + (rows < 0 ? std::string(rows_name) : std::to_string(rows)) + ", 3)";
  if (a.ndim() != 2 || a.shape(1) != 3 || (rows >= 0 && a.shape(0) != rows))
    throw py::value_error(name + ": expected " + what + " of shape " + expected + ", got shape " + shape_text(a));
}

template <class T>
bool is(const py::array& a) {
  return py::isinstance<py::array_t<T>>(a);  // an equivalent dtype, native byte order
}

// An array over the vector's own buffer, which a capsule owns from now on.
template <class Scalar, class Owner>
py::array_t<Scalar> take(Owner&& owner, std::vector<py::ssize_t> shape) {
  auto* heap = new Owner(std::move(owner));
  py::capsule base(heap, [](void* p) { delete static_cast<Owner*>(p); });
  return py::array_t<Scalar>(shape, reinterpret_cast<Scalar*>(heap->data()), base);
}

}  // namespace

std::vector<Vec3> positions_from(py::handle obj, const std::string& name, long rows) {
  const py::array a = as_array(obj, "float64");
  if (!is<double>(a))
    throw py::type_error(name + ": expected a float64 array of shape (n, 3), got dtype " + dtype_text(a));
  require_rows3(a, name, "a float64 array", "n", rows);
  std::vector<Vec3> out(a.shape(0));
  if (a.flags() & py::array::c_style) {
    if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), a.data(), out.size() * sizeof(Vec3));
  } else {
    const auto r = a.unchecked<double, 2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i) out[i] = Vec3(r(i, 0), r(i, 1), r(i, 2));
  }
  return out;
}

std::vector<Tri> triangles_from(py::handle obj, const std::string& name) {
  const py::array a = as_array(obj, "int64");
  if (!is<std::int32_t>(a) && !is<std::int64_t>(a) && !is<std::uint32_t>(a) && !is<std::uint64_t>(a))
    throw py::type_error(name + ": expected an int32 or int64 array of shape (m, 3), got dtype " + dtype_text(a));
  require_rows3(a, name, "an integer array", "m", -1);
  std::vector<Tri> out(a.shape(0));
  if (is<std::int32_t>(a)) {
    if (a.flags() & py::array::c_style) {
      if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), a.data(), out.size() * sizeof(Tri));
    } else {
      const auto r = a.unchecked<std::int32_t, 2>();
      for (py::ssize_t i = 0; i < r.shape(0); ++i) out[i] = {r(i, 0), r(i, 1), r(i, 2)};
    }
    return out;
  }
  // 64-bit (or unsigned 32-bit) indices: narrowed, refusing what int does not hold.
  const auto narrow = [&](auto v) {
    if (!std::in_range<int>(v))
      throw py::value_error(name + ": vertex index " + std::to_string(v) + " does not fit a 32-bit int");
    return static_cast<int>(v);
  };
  const auto fill = [&](auto r) {
    for (py::ssize_t i = 0; i < r.shape(0); ++i) out[i] = {narrow(r(i, 0)), narrow(r(i, 1)), narrow(r(i, 2))};
  };
  if (is<std::int64_t>(a))
    fill(a.unchecked<std::int64_t, 2>());
  else if (is<std::uint32_t>(a))
    fill(a.unchecked<std::uint32_t, 2>());
  else
    fill(a.unchecked<std::uint64_t, 2>());
  return out;
}

TriMesh mesh_from(py::handle vertices, py::handle faces, const std::string& v_name, const std::string& f_name) {
  return {positions_from(vertices, v_name), triangles_from(faces, f_name)};
}

std::vector<double> doubles_from(py::handle obj, const std::string& name, long size) {
  const py::array a = as_array(obj, "float64");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(name + ": expected real numbers, got dtype " + dtype_text(a));
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size))
    throw py::value_error(name + ": expected a vector of shape (" + (size < 0 ? "n" : std::to_string(size)) +
                          ",), got shape " + shape_text(a));
  const auto d = py::array_t<double, py::array::forcecast>::ensure(a);
  const auto r = d.unchecked<1>();
  std::vector<double> out(r.shape(0));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) out[i] = r(i);
  return out;
}

py::array_t<double> to_array(std::vector<Vec3>&& positions) {
  const auto n = static_cast<py::ssize_t>(positions.size());
  return take<double>(std::move(positions), {n, 3});
}

py::array_t<std::int32_t> to_array(std::vector<Tri>&& triangles) {
  const auto m = static_cast<py::ssize_t>(triangles.size());
  return take<std::int32_t>(std::move(triangles), {m, 3});
}

py::array_t<double> to_array(std::vector<double>&& values) {
  const auto n = static_cast<py::ssize_t>(values.size());
  return take<double>(std::move(values), {n});
}

py::tuple to_tuple(TriMesh&& mesh) {
  return py::make_tuple(to_array(std::move(mesh.positions)), to_array(std::move(mesh.triangles)));
}

}  // namespace mm::python
