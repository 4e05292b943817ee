// pdeode's error classes (core/error.h) as Python exceptions carrying the same one-line message.
// User input is a ValueError, as Python users expect: `except ValueError` catches a bad scenario.

#include <Python.h>

#include "bindings.h"
#include "pdeode/core/error.h"
#include "pdeode/simulation/integrator.h"

namespace pdeode::python {

namespace {

/// A new exception class pdeode.<name> with the given bases (a tuple, so an InputError is both a
/// pdeode.Error and a ValueError). Owned by the module from here on.
PyObject* NewException(py::module_& module, const char* name, const py::tuple& bases, const char* doc) {
  const std::string qualified = std::string("pdeode.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  module.attr(name) = py::reinterpret_borrow<py::object>(type);
  return type;
}

}  // namespace

void BindErrors(py::module_& module) {
  PyObject* error = NewException(module, "Error", py::make_tuple(py::reinterpret_borrow<py::object>(PyExc_Exception)),
                                 "Base of every pdeode error; the message is one complete line.");
  // pdeode.<name>, a pdeode.Error and the built-in exception Python users expect for that kind.
  const auto derived = [&](const char* name, PyObject* builtin, const char* doc) {
    return NewException(module, name,
                        py::make_tuple(py::reinterpret_borrow<py::object>(error),
                                       py::reinterpret_borrow<py::object>(builtin)),
                        doc);
  };
  static PyObject* input = derived("InputError", PyExc_ValueError,
      "Bad input: a scenario, an override, a plugin parameter (names the file and line or key).");
  static PyObject* plugin = derived("PluginError", PyExc_RuntimeError,
      "A plugin that cannot be loaded or breaks its contract.");
  static PyObject* design = derived("DesignError", PyExc_ValueError,
      "A design that cannot be carried out for this plant and PDE (names the reason).");
  static PyObject* numerical = derived("NumericalError", PyExc_ArithmeticError,
      "A numerical step that failed on valid input (names the step and what to try).");
  static PyObject* io = derived("IoError", PyExc_OSError, "Reading or writing a file failed.");
  static PyObject* integration = derived("IntegrationError", PyExc_RuntimeError,
      "The time integrator failed; the run file says `failed: <reason>`.");
  static PyObject* any = error;
  // The reader names an assignment as the command line writes it ("--set key: ..."); from Python
  // it is one of the `overrides` passed.
  static const auto AsOverride = [](std::string message) {
    for (std::size_t at = message.find("--set "); at != std::string::npos; at = message.find("--set ", at)) {
      message.replace(at, 6, "override ");
    }
    return message;
  };
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const InputError& e) {
      PyErr_SetString(input, AsOverride(e.what()).c_str());
    } catch (const PluginError& e) {
      PyErr_SetString(plugin, e.what());
    } catch (const DesignError& e) {
      PyErr_SetString(design, e.what());
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(io, e.what());
    } catch (const simulation::IntegrationError& e) {
      PyErr_SetString(integration, e.what());
    } catch (const Error& e) {
      PyErr_SetString(any, e.what());
    }
  });
}

}  // namespace pdeode::python
