// RenderTargetPng (io/vision/render.h): a rendered view as PNG bytes.
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "io/vision/render.h"

namespace handeye {

bool RenderTargetPng(const CameraModel& camera,
                     const TargetSpec& target,
                     const Rigid3d& camera_from_target,
                     const RenderOptions& options,
                     std::string* png,
                     std::string* error) {
  cv::Mat image;
  if (!RenderTarget(camera, target, camera_from_target, options, &image,
                    error)) {
    return false;
  }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) {
    *error = "PNG encoding failed";
    return false;
  }
  png->assign(bytes.begin(), bytes.end());
  return true;
}

}  // namespace handeye
