# handeye::vision — + OpenCV: detection (chessboards, circle grids, ArUco /
# ChArUco, markers), PnP, intrinsics, rendering, overlays. The only library
# room that includes OpenCV.
handeye_add_library(vision EXPORT vision SOURCES
  render.h render.cc render_png.cc
  circle_grid.h circle_grid.cc
  detect.h detect.cc chessboard.cc
  cv_pose.h cv_pose.cc
  pnp.h pnp.cc pnp_rays.cc internal/pnp_rays.h
  aruco.h aruco.cc
  marker_edges.h marker_edges.cc
  intrinsics.h intrinsics.cc intrinsics_wide.cc internal/intrinsics_wide.h
  internal/intrinsics_covariance.h intrinsics_covariance.cc
  overlay.h overlay.cc
  image_file.h image_file.cc image_png.cc image_jpeg.cc
  image_tiff.cc image_webp.cc image_bmp.cc image_pnm.cc
  internal/image_codecs.h
  image_store.h
)
target_link_libraries(handeye_vision PUBLIC handeye::core handeye::formats
                      handeye_opencv::core handeye_opencv::imgproc
                      handeye_opencv::calib3d
                      PRIVATE handeye_opencv::aruco glog::glog PNG::PNG
                              JPEG::JPEG TIFF::TIFF handeye_image::webp
                              handeye_image::stb handeye_image::netpbm)
