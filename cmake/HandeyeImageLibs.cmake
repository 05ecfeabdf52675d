# handeye_find_image_libs(): imported targets for the image file libraries
# that ship no CMake config on Debian 12, found from a header and a library:
#   handeye_image::webp    libwebp    (libwebp-dev)    WebP
#   handeye_image::stb     stb_image  (libstb-dev)     BMP
#   handeye_image::netpbm  libnetpbm  (libnetpbm-dev)  PBM / PGM / PPM
# (TIFF comes from CMake's own FindTIFF: TIFF::TIFF.)
function(handeye_find_image_libs)
  foreach(spec "webp;webp/decode.h;webp;libwebp-dev"
               "stb;stb/stb_image.h;stb;libstb-dev"
               "netpbm;netpbm/pnm.h;netpbm;libnetpbm-dev")
    list(GET spec 0 name)
    list(GET spec 1 header)
    list(GET spec 2 library)
    list(GET spec 3 package)
    if(TARGET handeye_image::${name})
      continue()
    endif()
    find_path(HANDEYE_${name}_INCLUDE_DIR ${header})
    find_library(HANDEYE_${name}_LIBRARY ${library})
    if(NOT HANDEYE_${name}_INCLUDE_DIR OR NOT HANDEYE_${name}_LIBRARY)
      message(FATAL_ERROR "${header} or lib${library} not found (apt-get install ${package})")
    endif()
    add_library(handeye_image::${name} UNKNOWN IMPORTED GLOBAL)
    set_target_properties(handeye_image::${name} PROPERTIES
      IMPORTED_LOCATION "${HANDEYE_${name}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${HANDEYE_${name}_INCLUDE_DIR}")
  endforeach()
endfunction()
