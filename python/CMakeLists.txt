# python/: the Python package compliant_control — a pybind11 extension (_core) over the C++ layers and
# pure-Python modules (__init__, env). In the build tree it lives in build/python/compliant_control
# (PYTHONPATH=build/python); `cmake --install` puts it in <prefix>/${COMPLIANT_PYTHON_INSTALL_DIR}.
# Built for the interpreter CMake finds (pass -DPython3_EXECUTABLE=/usr/bin/python3 here: a pyenv python3
# comes first on PATH on these machines, the module must match Debian's).
if(COMPLIANT_SANITIZE OR COMPLIANT_SANITIZE_THREAD)
  # An instrumented extension cannot be loaded by the uninstrumented interpreter (no LD_PRELOAD games).
  message(STATUS "python/: skipped in a sanitizer build")
  return()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "python/: skipped: pybind11 or the Python 3 development files were not found "
                 "(apt-get install pybind11-dev python3-pybind11 python3-dev; deps/python.txt), or pass "
                 "-DCOMPLIANT_BUILD_PYTHON=OFF")
  return()
endif()
set(COMPLIANT_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "The interpreter the package is built for")
message(STATUS "python/: compliant_control for Python ${Python3_VERSION} (${Python3_EXECUTABLE}), pybind11 ${pybind11_VERSION}")

# <prefix>-relative site directory, from the interpreter's own (lib/python3/dist-packages on Debian,
# lib/python3.X/site-packages elsewhere), so an installed tree stays relocatable.
string(REGEX MATCH "lib(64)?/python[^/]*/(site|dist)-packages$" site_rel "${Python3_SITEARCH}")
if(NOT site_rel)
  set(site_rel "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
endif()
set(COMPLIANT_PYTHON_INSTALL_DIR "${site_rel}" CACHE STRING "Install directory of the Python package, relative to the prefix")

set(package_dir ${PROJECT_BINARY_DIR}/python/compliant_control)
set(sources src/module.cpp src/arrays.cpp src/bind_control.cpp src/bind_collision.cpp src/bind_limits.cpp)
if(TARGET compliant_sim)
  list(APPEND sources src/bind_sim.cpp src/frank_sim.cpp)
endif()
pybind11_add_module(compliant_python_core MODULE NO_EXTRAS ${sources})  # NO_EXTRAS: no LTO (slow on 2 cores)
set_target_properties(compliant_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                      CXX_VISIBILITY_PRESET hidden)
target_compile_options(compliant_python_core PRIVATE ${COMPLIANT_WARNINGS})
target_link_libraries(compliant_python_core PRIVATE compliant::setup compliant::control)
if(TARGET compliant_sim)
  target_link_libraries(compliant_python_core PRIVATE compliant::sim)
  target_compile_definitions(compliant_python_core PRIVATE COMPLIANT_PY_HAVE_SIM=1)
  if(TARGET compliant_sim_render)
    target_link_libraries(compliant_python_core PRIVATE compliant_sim_render)
  endif()
endif()

# The pure-Python modules are copied next to the extension (CMake re-copies them when they change), with
# the extension's type stub (_core.pyi, written by python/stubgen.py) and the PEP 561 marker.
set(py_modules __init__.py env.py _core.pyi py.typed)
foreach(f ${py_modules})
  configure_file(compliant_control/${f} ${package_dir}/${f} COPYONLY)
endforeach()
# Where the data (config/, models/, scenarios/) is: the build tree's share/compliant_control here; once
# installed, <prefix>/share/compliant_control relative to the installed package (relocatable).
set(COMPLIANT_PY_DATA_DIR "${PROJECT_BINARY_DIR}/share/compliant_control")
set(COMPLIANT_PY_DATA_RELATIVE "")
configure_file(compliant_control/_paths.py.in ${package_dir}/_paths.py @ONLY)
file(RELATIVE_PATH COMPLIANT_PY_DATA_RELATIVE /prefix/${COMPLIANT_PYTHON_INSTALL_DIR}/compliant_control
     /prefix/${CMAKE_INSTALL_DATADIR}/compliant_control)
set(COMPLIANT_PY_DATA_DIR "")
configure_file(compliant_control/_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py @ONLY)

install(TARGETS compliant_python_core LIBRARY DESTINATION ${COMPLIANT_PYTHON_INSTALL_DIR}/compliant_control)
list(TRANSFORM py_modules PREPEND compliant_control/)
install(FILES ${py_modules} ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py
        DESTINATION ${COMPLIANT_PYTHON_INSTALL_DIR}/compliant_control)
