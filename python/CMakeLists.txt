# The Python module `handeye` (pybind11, numpy in and out): the package is
# assembled in <build>/python/handeye (its pure-Python files and the compiled
# extension `_handeye`), so that PYTHONPATH=<build>/python imports it.
#
# The interpreter is Debian's /usr/bin/python3 when it exists (it is the one
# python3-numpy, python3-pytest and python3-opencv install into; a python3
# earlier on PATH, e.g. a pyenv shim, usually has none of them). Another one:
# -DHANDEYE_PYTHON=/path/to/python3.
if(EXISTS /usr/bin/python3)
  set(handeye_default_python /usr/bin/python3)
else()
  set(handeye_default_python "")
endif()
set(HANDEYE_PYTHON "${handeye_default_python}" CACHE FILEPATH
    "Python interpreter the module is built for (empty: CMake's search)")
if(HANDEYE_PYTHON)
  set(Python_EXECUTABLE "${HANDEYE_PYTHON}")
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
if(NOT Python_Development.Module_FOUND)
  message(FATAL_ERROR "the Python module needs Python's headers for "
          "${Python_EXECUTABLE} (Debian: python3-dev); or configure with "
          "-DHANDEYE_BUILD_PYTHON=OFF")
endif()
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import numpy"
                RESULT_VARIABLE handeye_numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(handeye_numpy_missing)
  message(FATAL_ERROR "the Python module needs numpy in ${Python_EXECUTABLE} "
          "(Debian: python3-numpy); or configure with -DHANDEYE_BUILD_PYTHON=OFF")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "the Python module needs pybind11 (Debian: "
          "pybind11-dev); or configure with -DHANDEYE_BUILD_PYTHON=OFF")
endif()
message(STATUS "handeye Python module for ${Python_EXECUTABLE} "
        "(${Python_VERSION}), pybind11 ${pybind11_VERSION}")

set(HANDEYE_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/handeye
    CACHE INTERNAL "where the Python package is assembled")

pybind11_add_module(handeye_python MODULE
  src/module.cc
  src/convert.h src/convert.cc
  src/drop_in.h src/drop_in.cc
  src/pipeline.h src/pipeline.cc src/result.cc src/diagnose.cc
)
set_target_properties(handeye_python PROPERTIES
  OUTPUT_NAME _handeye
  LIBRARY_OUTPUT_DIRECTORY ${HANDEYE_PYTHON_PACKAGE_DIR})
target_include_directories(handeye_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_python PRIVATE handeye::calib)

# The pure-Python part, copied next to the extension (again whenever it
# changes).
foreach(file __init__.py)
  configure_file(handeye/${file} ${HANDEYE_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()
# For the pytest runs registered in tests/CMakeLists.txt.
set(HANDEYE_PYTHON_EXECUTABLE "${Python_EXECUTABLE}" CACHE INTERNAL
    "the interpreter the module is built for")
