# deckland_choose_python(): set PYTHON_EXECUTABLE to an interpreter that can import catkin_pkg.
#
# catkin's configure step runs Python scripts that import catkin_pkg (and, for messages, genmsg).
# On Debian they live in /usr/lib/python3/dist-packages, which a python3 from pyenv or a venv that
# comes first on PATH does not see. A user's explicit -DPYTHON_EXECUTABLE=... always wins.
function(deckland_choose_python)
  if(PYTHON_EXECUTABLE)
    return()
  endif()
  find_program(_deckland_path_python NAMES python3 NO_CACHE)
  foreach(candidate /usr/bin/python3 ${_deckland_path_python})
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import catkin_pkg"
                      RESULT_VARIABLE result OUTPUT_QUIET ERROR_QUIET)
      if(result EQUAL 0)
        set(PYTHON_EXECUTABLE "${candidate}" CACHE FILEPATH "Python interpreter with catkin_pkg" FORCE)
        message(STATUS "deckland: Python for catkin: ${candidate}")
        return()
      endif()
    endif()
  endforeach()
  message(STATUS "deckland: no Python interpreter with catkin_pkg found; ROS nodes will be skipped")
endfunction()
