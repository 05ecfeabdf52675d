// The extension module handeye._handeye; the package's __init__.py puts its
// public names together.
#include <exception>
#include <string>

#include <pybind11/pybind11.h>

#include "python/src/convert.h"
#include "python/src/drop_in.h"
#include "python/src/pipeline.h"

namespace py = pybind11;

PYBIND11_MODULE(_handeye, m) {
  m.doc() = "handeye: camera-to-robot calibration (A_i X = Y B_i)";
  // handeye.Error: every refusal of the toolkit, a ValueError.
  static py::exception<handeye::python::Error> error(m, "Error",
                                                     PyExc_ValueError);
  // Anything else the C++ side throws (it should not) is an Error too
  // rather than an abort of the interpreter.
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const handeye::python::Error& e) {
      error(e.what());
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::exception& e) {
      error((std::string("internal error: ") + e.what()).c_str());
    }
  });
  handeye::python::DefineDropIns(m);
  handeye::python::DefineDatasets(m);
  handeye::python::DefineCalibrate(m);
  handeye::python::DefineDiagnose(m);
}
