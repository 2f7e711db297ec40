# The simulator executable, build/compliant_sim (target compliant_sim_app: the name compliant_sim belongs to
# the sim/ library), and the headless renderer it uses for --render (sim/renderer.cpp: EGL + MuJoCo's
# offscreen buffer + libpng). Included from apps/CMakeLists.txt.
if(TARGET compliant_sim)
  # Renderer: built when EGL, OpenGL (GLVND) and libpng are found; without them the app still builds and
  # --render says it cannot render.
  find_package(OpenGL COMPONENTS OpenGL EGL QUIET)
  find_package(PNG QUIET)
  if(OpenGL_EGL_FOUND AND TARGET OpenGL::EGL AND TARGET OpenGL::OpenGL AND PNG_FOUND)
    add_library(compliant_sim_render STATIC ${PROJECT_SOURCE_DIR}/sim/renderer.cpp)
    target_compile_features(compliant_sim_render PUBLIC cxx_std_17)
    target_compile_options(compliant_sim_render PRIVATE ${COMPLIANT_WARNINGS})
    # compliant::sim for MuJoCo (its imported target lives in sim/'s scope); the renderer uses only MuJoCo.
    target_link_libraries(compliant_sim_render PUBLIC compliant::sim PRIVATE OpenGL::EGL OpenGL::OpenGL PNG::PNG)
    target_compile_definitions(compliant_sim_render PUBLIC COMPLIANT_HAVE_RENDERER=1)
  else()
    message(STATUS "compliant_sim: no EGL/OpenGL/libpng (libegl-dev libopengl-dev libpng-dev): --render disabled")
  endif()

  add_executable(compliant_sim_app ${CMAKE_CURRENT_LIST_DIR}/compliant_sim.cpp)
  set_target_properties(compliant_sim_app PROPERTIES OUTPUT_NAME compliant_sim
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_compile_options(compliant_sim_app PRIVATE ${COMPLIANT_WARNINGS})
  target_link_libraries(compliant_sim_app PRIVATE compliant::sim)
  if(TARGET compliant_sim_render)
    target_link_libraries(compliant_sim_app PRIVATE compliant_sim_render)
  endif()

  # The app finds its data at <exe dir>/../share/compliant_control once installed, and at
  # <exe dir>/share/compliant_control in the build tree: links to the source folders, so edits need no copy.
  set(data_dir ${PROJECT_BINARY_DIR}/share/compliant_control)
  file(MAKE_DIRECTORY ${data_dir})
  foreach(folder models config scenarios tools)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${data_dir}/${folder} SYMBOLIC)
  endforeach()
  install(TARGETS compliant_sim_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_run.py DESTINATION ${CMAKE_INSTALL_DATADIR}/compliant_control/tools)
endif()
