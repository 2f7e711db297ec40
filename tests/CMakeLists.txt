# One folder per layer. Unit tests carry the label "unit" (the sanitizer build runs them);
# simulator scenarios carry "scenario".
add_subdirectory(model)
add_subdirectory(control)
foreach(layer trajectory runtime sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt AND TARGET compliant_${layer})
    add_subdirectory(${layer})
  endif()
endforeach()
