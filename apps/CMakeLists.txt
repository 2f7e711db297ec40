# apps/: command-line executables, placed at the top of the build directory (build/compliant_replay) and
# installed to bin/.
find_package(CLI11 REQUIRED)
add_executable(compliant_replay compliant_replay.cpp)
target_link_libraries(compliant_replay PRIVATE compliant::setup CLI11::CLI11)
target_compile_options(compliant_replay PRIVATE ${COMPLIANT_WARNINGS})
set_target_properties(compliant_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS compliant_replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
include(sim_app.cmake OPTIONAL)
