# The simulator executable, build/compliant_sim (target compliant_sim_app: the name compliant_sim belongs to
# the sim/ library). Included from apps/CMakeLists.txt.
if(TARGET compliant_sim)
  add_executable(compliant_sim_app ${CMAKE_CURRENT_LIST_DIR}/compliant_sim.cpp)
  set_target_properties(compliant_sim_app PROPERTIES OUTPUT_NAME compliant_sim
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_compile_options(compliant_sim_app PRIVATE ${COMPLIANT_WARNINGS})
  target_compile_definitions(compliant_sim_app PRIVATE COMPLIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(compliant_sim_app PRIVATE compliant::sim)
endif()
