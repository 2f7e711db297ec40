cmake_minimum_required(VERSION 3.16)
project(compliant_control VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COMPLIANT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(COMPLIANT_BUILD_BENCH "Build the Google Benchmark executable" ON)
option(COMPLIANT_BUILD_SIM "Build the MuJoCo simulation layer" ON)
option(COMPLIANT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COMPLIANT_SANITIZE_THREAD "Build with ThreadSanitizer (make tsan-test: the runtime tests)" OFF)
option(COMPLIANT_WERROR "Treat warnings in the project's own targets as errors" OFF)

if(COMPLIANT_SANITIZE AND COMPLIANT_SANITIZE_THREAD)
  message(FATAL_ERROR "COMPLIANT_SANITIZE (ASan + UBSan) and COMPLIANT_SANITIZE_THREAD (TSan) exclude each other: "
                      "use two build directories")
endif()
if(COMPLIANT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(COMPLIANT_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Warnings apply to our own targets only (set per target in compliant_add_library).
set(COMPLIANT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(COMPLIANT_WERROR)
  list(APPEND COMPLIANT_WARNINGS -Werror)
  # GCC's string-length analysis sees the sanitizers' instrumentation: in those builds only, a
  # -Wstringop-truncation that the plain build does not give stays a warning.
  if(COMPLIANT_SANITIZE OR COMPLIANT_SANITIZE_THREAD)
    list(APPEND COMPLIANT_WARNINGS -Wno-error=stringop-truncation)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
include(cmake/CompliantKdlParser.cmake)
include(cmake/CompliantHelpers.cmake)

# The layers, bottom up; each includes only those before it (docs/ARCHITECTURE.md).
foreach(layer core model control setup trajectory runtime)
  add_subdirectory(${layer})
endforeach()
if(COMPLIANT_BUILD_SIM)
  add_subdirectory(sim)
endif()
add_subdirectory(apps)
add_subdirectory(examples)

if(COMPLIANT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(COMPLIANT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

include(cmake/CompliantExport.cmake)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ros/CMakeLists.txt)
  add_subdirectory(ros)
endif()
