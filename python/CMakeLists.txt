# The `illum` Python module (pybind11 from Debian): build/python/illum*.so, tested with pytest
# (python/tests). A module is a shared object, so the illum libraries are built
# position-independent (IllumInstall.cmake).
# Debian's python3 by default: python3-numpy and python3-pytest are installed for it (another
# interpreter, a virtual environment's, with -DPython3_EXECUTABLE=...).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})  # the interpreter pybind11 builds for
find_package(pybind11 CONFIG REQUIRED)
set(ILLUM_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the module's interpreter")
pybind11_add_module(illum_python module.cpp)
set_target_properties(illum_python PROPERTIES OUTPUT_NAME illum
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(illum_python PRIVATE illum_all illum_report fmt::fmt)
