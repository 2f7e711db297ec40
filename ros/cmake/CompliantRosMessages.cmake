# ROS 1 message generation without catkin, for the top-level compliant_control build.
#
#   compliant_ros_messages(<package>
#     [MSG_FILES <abs .msg> ...] [SRV_FILES <abs .srv> ...] [ACTION_FILES <abs .action> ...]
#     [DEPENDS <msg package> ...]      # packages whose messages these use (std_msgs, trajectory_msgs, ...)
#     [EXTRA_SEARCH <pkg>:<dir> ...])  # more -I entries, e.g. a sibling package generated in this build
#
# Runs the same generators catkin's generate_messages() runs — genaction (actionlib_msgs), gencpp, genpy —
# as custom commands, into
#   ${COMPLIANT_ROS_GEN_DIR}/include/<package>/<Name>.h                  (C++)
#   ${COMPLIANT_ROS_PYTHON_DIR}/<package>/{msg,srv}/_<Name>.py, __init__.py  (Python)
# and defines the INTERFACE target <package>_generated_cpp (the include directory) and the generation
# target <package>_generate_messages (consumers add_dependencies() on it: CMake 3.16 cannot attach it to an
# INTERFACE library). Sets <package>_MSG_DIRS in the caller's scope: the
# directories holding the package's .msg files, for packages that depend on it.
#
# Needs COMPLIANT_ROS_PYTHON (an interpreter that imports genmsg, gencpp and genpy).

set(_compliant_gencpp_bin /usr/lib/gencpp/gen_cpp.py)
set(_compliant_gencpp_templates /usr/share/gencpp)
set(_compliant_genpy_msg_bin /usr/lib/genpy/genmsg_py.py)
set(_compliant_genpy_srv_bin /usr/lib/genpy/gensrv_py.py)
set(_compliant_genaction_bin /usr/lib/actionlib_msgs/genaction.py)
if(DEFINED GENCPP_BIN)
  set(_compliant_gencpp_bin ${GENCPP_BIN})
endif()

# Where the .msg files of an installed message package live (Debian: /usr/share/<pkg>/msg). No
# find_package() here: the configs of some message packages (actionlib_msgs) pull in catkin's all.cmake,
# which would turn the whole compliant_control build into a catkin one (BUILD_SHARED_LIBS=ON and more).
function(compliant_ros_msg_dir dep out)
  set(dir "")
  if(DEFINED ${dep}_MSG_DIRS)
    set(dir ${${dep}_MSG_DIRS})
  else()
    set(candidates "")
    if(DEFINED ${dep}_DIR)
      list(APPEND candidates "${${dep}_DIR}/../msg")
    endif()
    list(APPEND candidates "/usr/share/${dep}/msg")
    foreach(candidate ${candidates})
      if(EXISTS "${candidate}")
        get_filename_component(dir "${candidate}" ABSOLUTE)
        break()
      endif()
    endforeach()
  endif()
  if(dir STREQUAL "")
    message(FATAL_ERROR "compliant_ros_messages: cannot find the .msg files of '${dep}' "
                        "(looked in ${dep}_DIR/../msg and /usr/share/${dep}/msg)")
  endif()
  set(${out} ${dir} PARENT_SCOPE)
endfunction()

function(compliant_ros_messages pkg)
  cmake_parse_arguments(ARG "" "" "MSG_FILES;SRV_FILES;ACTION_FILES;DEPENDS;EXTRA_SEARCH" ${ARGN})
  set(py ${COMPLIANT_ROS_PYTHON})
  set(inc_dir ${COMPLIANT_ROS_GEN_DIR}/include/${pkg})
  set(py_dir ${COMPLIANT_ROS_PYTHON_DIR}/${pkg})
  set(action_msg_dir ${COMPLIANT_ROS_GEN_DIR}/action_msg/${pkg})
  file(MAKE_DIRECTORY ${inc_dir} ${py_dir} ${action_msg_dir})
  if(NOT EXISTS ${py_dir}/__init__.py)
    file(WRITE ${py_dir}/__init__.py "")
  endif()

  # 1. Actions → seven .msg files each.
  set(msgs ${ARG_MSG_FILES})
  set(action_msgs "")
  foreach(action ${ARG_ACTION_FILES})
    get_filename_component(name ${action} NAME_WE)
    set(outs "")
    foreach(suffix Action ActionGoal ActionResult ActionFeedback Goal Result Feedback)
      list(APPEND outs ${action_msg_dir}/${name}${suffix}.msg)
    endforeach()
    add_custom_command(OUTPUT ${outs}
      COMMAND ${py} ${_compliant_genaction_bin} ${action} -o ${action_msg_dir}
      DEPENDS ${action} ${_compliant_genaction_bin}
      COMMENT "Generating ${pkg} messages of action ${name}" VERBATIM)
    list(APPEND action_msgs ${outs})
  endforeach()
  list(APPEND msgs ${action_msgs})

  # 2. Search path: this package's directories, then its dependencies'.
  set(own_dirs "")
  foreach(f ${ARG_MSG_FILES})
    get_filename_component(d ${f} DIRECTORY)
    list(APPEND own_dirs ${d})
  endforeach()
  if(action_msgs)
    list(APPEND own_dirs ${action_msg_dir})
  endif()
  list(REMOVE_DUPLICATES own_dirs)
  set(iflags "")
  foreach(d ${own_dirs})
    list(APPEND iflags -I ${pkg}:${d})
  endforeach()
  foreach(dep ${ARG_DEPENDS})
    compliant_ros_msg_dir(${dep} dep_dir)
    foreach(d ${dep_dir})
      list(APPEND iflags -I ${dep}:${d})
    endforeach()
  endforeach()
  foreach(extra ${ARG_EXTRA_SEARCH})
    list(APPEND iflags -I ${extra})
  endforeach()

  # 3. C++ and Python per message / service. Each depends on every message of the package (a message may
  #    embed another one generated in this build).
  set(outputs "")
  set(py_msg_outputs "")
  set(py_srv_outputs "")
  foreach(msg ${msgs})
    get_filename_component(name ${msg} NAME_WE)
    add_custom_command(OUTPUT ${inc_dir}/${name}.h
      COMMAND ${py} ${_compliant_gencpp_bin} ${msg} -p ${pkg} -o ${inc_dir} -e ${_compliant_gencpp_templates} ${iflags}
      DEPENDS ${msgs} ${_compliant_gencpp_bin}
      COMMENT "Generating C++ header ${pkg}/${name}.h" VERBATIM)
    add_custom_command(OUTPUT ${py_dir}/msg/_${name}.py
      COMMAND ${py} ${_compliant_genpy_msg_bin} ${msg} -p ${pkg} -o ${py_dir}/msg ${iflags}
      DEPENDS ${msgs} ${_compliant_genpy_msg_bin}
      COMMENT "Generating Python message ${pkg}/${name}" VERBATIM)
    list(APPEND outputs ${inc_dir}/${name}.h)
    list(APPEND py_msg_outputs ${py_dir}/msg/_${name}.py)
  endforeach()
  foreach(srv ${ARG_SRV_FILES})
    get_filename_component(name ${srv} NAME_WE)
    add_custom_command(OUTPUT ${inc_dir}/${name}.h ${inc_dir}/${name}Request.h ${inc_dir}/${name}Response.h
      COMMAND ${py} ${_compliant_gencpp_bin} ${srv} -p ${pkg} -o ${inc_dir} -e ${_compliant_gencpp_templates} ${iflags}
      DEPENDS ${srv} ${msgs} ${_compliant_gencpp_bin}
      COMMENT "Generating C++ headers of service ${pkg}/${name}" VERBATIM)
    add_custom_command(OUTPUT ${py_dir}/srv/_${name}.py
      COMMAND ${py} ${_compliant_genpy_srv_bin} ${srv} -p ${pkg} -o ${py_dir}/srv ${iflags}
      DEPENDS ${srv} ${msgs} ${_compliant_genpy_srv_bin}
      COMMENT "Generating Python service ${pkg}/${name}" VERBATIM)
    list(APPEND outputs ${inc_dir}/${name}.h ${inc_dir}/${name}Request.h ${inc_dir}/${name}Response.h)
    list(APPEND py_srv_outputs ${py_dir}/srv/_${name}.py)
  endforeach()
  # The Python packages' __init__.py (genmsg_py's --initpy only lists the modules, so it serves srv/ too).
  foreach(kind msg srv)
    if(py_${kind}_outputs)
      add_custom_command(OUTPUT ${py_dir}/${kind}/__init__.py
        COMMAND ${py} ${_compliant_genpy_msg_bin} -o ${py_dir}/${kind} --initpy
        DEPENDS ${py_${kind}_outputs}
        COMMENT "Generating Python module ${pkg}.${kind}" VERBATIM)
      list(APPEND outputs ${py_${kind}_outputs} ${py_dir}/${kind}/__init__.py)
    endif()
  endforeach()

  add_custom_target(${pkg}_generate_messages ALL DEPENDS ${outputs})
  add_library(${pkg}_generated_cpp INTERFACE)
  target_include_directories(${pkg}_generated_cpp INTERFACE ${COMPLIANT_ROS_GEN_DIR}/include)
  set(${pkg}_MSG_DIRS ${own_dirs} PARENT_SCOPE)
endfunction()
