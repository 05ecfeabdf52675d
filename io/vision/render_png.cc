// RenderTargetPng (io/vision/render.h): a rendered view as PNG bytes.
#include <string>
#include <vector>

#include "io/vision/image_file.h"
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
  return EncodePng(image, png, error);
}

}  // namespace handeye
