# models/ must be exactly what tools/generate_models.py writes: regenerate into a temporary folder,
# run the generator's self-test on it, and compare byte for byte; the failure names each differing file.
# Debian's python3 (numpy, yaml): the Makefile passes -DPython3_EXECUTABLE=/usr/bin/python3; a python3
# found first on PATH may lack them, so the fallback is /usr/bin/python3, not find_program(python3).
if(Python3_EXECUTABLE)
  set(COMPLIANT_MODELS_PYTHON ${Python3_EXECUTABLE})
else()
  set(COMPLIANT_MODELS_PYTHON /usr/bin/python3)
endif()
add_test(NAME RobotFilesGenerated
         COMMAND ${COMPLIANT_MODELS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/generate_models.py --verify)
set_tests_properties(RobotFilesGenerated PROPERTIES LABELS unit)
