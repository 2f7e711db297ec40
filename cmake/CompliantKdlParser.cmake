# kdl_parser without its CMake package. Debian's kdl_parserConfig.cmake is catkin-generated: it pulls in
# ament_cmake_core (which runs whatever python3 is first on PATH and fails with a non-Debian one) and lists
# roscpp, rosconsole and log4cxx by absolute path. We need one function of one library
# (kdl_parser::treeFromUrdfModel), so we find that library and its header directly. libkdl_parser.so still
# loads its own ROS dependencies at run time (Debian builds it against ROS's urdf): that is the loader's
# business, not the link line's. Included by the build and by the installed package config.
if(NOT TARGET compliant_kdl_parser)
  find_library(COMPLIANT_KDL_PARSER_LIBRARY NAMES kdl_parser)
  find_path(COMPLIANT_KDL_PARSER_INCLUDE_DIR NAMES kdl_parser/kdl_parser.hpp)
  if(NOT COMPLIANT_KDL_PARSER_LIBRARY OR NOT COMPLIANT_KDL_PARSER_INCLUDE_DIR)
    message(FATAL_ERROR "kdl_parser not found (Debian package libkdl-parser-dev)")
  endif()
  add_library(compliant_kdl_parser UNKNOWN IMPORTED)
  set_target_properties(compliant_kdl_parser PROPERTIES
    IMPORTED_LOCATION "${COMPLIANT_KDL_PARSER_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${COMPLIANT_KDL_PARSER_INCLUDE_DIR}")
endif()
