# handeye_find_opencv(<module>...): imported targets handeye_opencv::<module>
# for the listed OpenCV modules, found from their headers and libraries
# alone. Debian's per-module -dev packages ship no OpenCVConfig.cmake (only
# the libopencv-dev meta package does, and it pulls in every module), so the
# project finds just what it links.
function(handeye_find_opencv)
  find_path(HANDEYE_OPENCV_INCLUDE_DIR opencv2/core.hpp
            PATH_SUFFIXES opencv4)
  if(NOT HANDEYE_OPENCV_INCLUDE_DIR)
    message(FATAL_ERROR "OpenCV headers not found (apt-get install libopencv-core-dev)")
  endif()
  foreach(module IN LISTS ARGN)
    if(TARGET handeye_opencv::${module})
      continue()
    endif()
    find_library(HANDEYE_OPENCV_${module}_LIBRARY opencv_${module})
    if(NOT HANDEYE_OPENCV_${module}_LIBRARY OR
       NOT EXISTS "${HANDEYE_OPENCV_INCLUDE_DIR}/opencv2/${module}.hpp")
      # The contrib modules (aruco) come in one Debian package.
      set(package "libopencv-${module}-dev")
      if(module STREQUAL "aruco")
        set(package "libopencv-contrib-dev")
      endif()
      message(FATAL_ERROR
        "OpenCV module '${module}' not found (apt-get install ${package})")
    endif()
    add_library(handeye_opencv::${module} UNKNOWN IMPORTED GLOBAL)
    set_target_properties(handeye_opencv::${module} PROPERTIES
      IMPORTED_LOCATION "${HANDEYE_OPENCV_${module}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${HANDEYE_OPENCV_INCLUDE_DIR}")
  endforeach()
endfunction()
