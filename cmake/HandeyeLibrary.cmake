# handeye_add_library(<name> EXPORT <export-name> SOURCES <files...>)
# One room of the project as a library: target handeye_<name>, alias
# handeye::<export-name>, includes rooted at the repository root, installed
# and exported; the room's public headers are installed under
# include/handeye/<room path>, its internal/ headers are not.
function(handeye_add_library name)
  cmake_parse_arguments(ARG "" "EXPORT" "SOURCES" ${ARGN})
  add_library(handeye_${name} ${ARG_SOURCES})
  add_library(handeye::${ARG_EXPORT} ALIAS handeye_${name})
  set_target_properties(handeye_${name} PROPERTIES EXPORT_NAME ${ARG_EXPORT})
  target_include_directories(handeye_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/handeye>)
  install(TARGETS handeye_${name} EXPORT handeyeTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(RELATIVE_PATH room ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handeye/${room}
          FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
endfunction()
