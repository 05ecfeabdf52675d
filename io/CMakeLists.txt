# io/: four rooms, each its own library (see the README's "Where things
# live"): formats (files, no OpenCV), import (public layouts), vision
# (OpenCV: detection, PnP, rendering), report (the HTML page, no OpenCV).
add_subdirectory(formats)
add_subdirectory(import)
add_subdirectory(vision)
add_subdirectory(report)

# handeye::io — all four, for a downstream project that wants the lot.
add_library(handeye_io INTERFACE)
add_library(handeye::io ALIAS handeye_io)
set_target_properties(handeye_io PROPERTIES EXPORT_NAME io)
target_link_libraries(handeye_io INTERFACE handeye::formats handeye::import
                      handeye::vision handeye::report)
install(TARGETS handeye_io EXPORT handeyeTargets)
