# compliant_add_library(<layer> SOURCES ... DEPS ... PRIVATE_DEPS ...)
# Creates compliant_<layer>, aliased compliant::<layer>. Its public headers live in include/compliant/<layer>/
# and are included as <compliant/<layer>/name.hpp>, in the build tree and once installed. Without SOURCES
# the layer is header-only (an INTERFACE library).
function(compliant_add_library layer)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target compliant_${layer})
  if(ARG_SOURCES)
    add_library(${target} ${ARG_SOURCES})
    set(scope PUBLIC)
    target_compile_options(${target} PRIVATE ${COMPLIANT_WARNINGS})
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    set_target_properties(${target} PROPERTIES OUTPUT_NAME compliant_${layer})
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
  add_library(compliant::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer})
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} ${scope} cxx_std_17)
  set_property(GLOBAL APPEND PROPERTY COMPLIANT_EXPORTED_TARGETS ${target})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/compliant/${layer} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/compliant)
endfunction()

# compliant_add_test(<name> SOURCES ... DEPS ... LABELS ...): a GoogleTest executable registered with CTest.
# LABELS lets `ctest -L unit` pick the fast unit tests (the sanitizer build runs those).
function(compliant_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${COMPLIANT_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE COMPLIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  include(GoogleTest)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()
