# The Python package's pytest suite, one CTest test per file, label "python" (ctest -L python; ~1 min).
# Run by hand: PYTHONPATH=build/python COMPLIANT_BUILD_DIR=build /usr/bin/python3 -m pytest tests/python
#
# And the C++ API the package drives (ScenarioRunOptions, PoseTargetSource, external forces), allocation-free
# in the loop (own executable: allocation_counter.cpp replaces operator new and malloc).
if(TARGET compliant_sim)
  compliant_add_test(test_commanded_run
    SOURCES test_commanded_run.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
    DEPS compliant::sim LABELS python)
endif()
if(NOT TARGET compliant_python_core)
  return()
endif()
execute_process(COMMAND ${COMPLIANT_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
if(no_pytest)
  message(STATUS "tests/python: skipped: no pytest for ${COMPLIANT_PYTHON_EXECUTABLE} (apt-get install python3-pytest)")
  return()
endif()
foreach(name control gain_rules collision limits sim gen3 parity env examples install interrupt arguments package)
  add_test(NAME python_${name}
           COMMAND ${COMPLIANT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;COMPLIANT_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endforeach()
# test_package's pip install runs `cmake --build` on this build tree: alone, so that no other test's build or
# install step (package_consumer, python_install) touches the tree at the same time.
set_tests_properties(python_package python_install PROPERTIES RUN_SERIAL TRUE)
# The wall-clock checks of the package (skipped in the runs above), asserted: label "timing", make test-full.
add_test(NAME python_timing
         COMMAND ${COMPLIANT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider -k gil_is_released
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_sim.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_timing PROPERTIES LABELS timing TIMEOUT 300
                     ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;COMPLIANT_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;COMPLIANT_TIMING_CHECKS=1")
