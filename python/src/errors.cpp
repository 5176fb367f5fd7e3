// The library's exception hierarchy as Python classes (core/errors.h), each also a subclass of the
// built-in exception a Python caller would catch for it.
#include "multimorph/core/errors.h"

#include "bindings.h"

namespace mm::python {
namespace {

// Owned for the interpreter's lifetime (never released: the translator may run until exit).
PyObject* g_error = nullptr;
PyObject* g_invalid_input = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_topology_error = nullptr;
PyObject* g_solver_error = nullptr;

PyObject* make_class(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  py::dict ns;
  ns["__module__"] = "multimorph";
  ns["__doc__"] = doc;
  py::object cls = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(&PyType_Type))(name, bases, ns);
  m.attr(name) = cls;
  return cls.release().ptr();
}

}  // namespace

void bind_errors(py::module_& m) {
  g_error = make_class(m, "Error", py::make_tuple(py::handle(PyExc_Exception)),
                       "Base of every multimorph error (mm::Error); str() is one line fit for a user.");
  const py::handle base(g_error);
  g_invalid_input = make_class(m, "InvalidInput", py::make_tuple(base, py::handle(PyExc_ValueError)),
                               "A bad argument or option (mm::InvalidInput): a caller's mistake, not the data's.");
  g_io_error = make_class(m, "IoError", py::make_tuple(base, py::handle(PyExc_OSError)),
                          "A file that cannot be read or written (mm::IoError): missing, unreadable, malformed, "
                          "unsupported format.");
  g_topology_error = make_class(m, "TopologyError", py::make_tuple(base, py::handle(PyExc_ValueError)),
                                "A mesh whose topology or geometry does not suit the operation (mm::TopologyError): "
                                "open, genus 1, NaN, ...");
  g_solver_error = make_class(m, "SolverError", py::make_tuple(base, py::handle(PyExc_RuntimeError)),
                              "A numerical method that failed on valid input (mm::SolverError).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(g_invalid_input, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(g_io_error, e.what());
    } catch (const TopologyError& e) {
      PyErr_SetString(g_topology_error, e.what());
    } catch (const SolverError& e) {
      PyErr_SetString(g_solver_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });
}

ProgressCallback progress_from(py::object callable) {
  if (callable.is_none()) return {};
  // The library copies the callback: share one reference, dropped with the GIL held.
  auto fn = std::shared_ptr<py::object>(new py::object(std::move(callable)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  return [fn](std::string_view stage, double fraction) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    (*fn)(std::string(stage), fraction);
  };
}

}  // namespace mm::python
