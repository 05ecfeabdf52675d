// Decoded images kept by sample id for a later stage of the same run (the
// residual overlays of `handeye calibrate --overlays` reuse the images
// detection decoded instead of decoding them again), up to a byte budget:
// past it, images are not kept and the later stage decodes them itself.
// Put and Find may be called from several threads.
#ifndef HANDEYE_IO_VISION_IMAGE_STORE_H_
#define HANDEYE_IO_VISION_IMAGE_STORE_H_

#include <cstddef>
#include <map>
#include <mutex>
#include <string>

#include <opencv2/core.hpp>

namespace handeye {

class ImageStore {
 public:
  explicit ImageStore(size_t max_bytes = size_t{512} << 20)
      : max_bytes_(max_bytes) {}

  // Keeps `image` (shared, not copied) as `id`'s, unless that would take
  // the store past its budget; false when not kept.
  bool Put(const std::string& id, const cv::Mat& image) {
    const size_t bytes = image.total() * image.elemSize();
    std::lock_guard<std::mutex> lock(mutex_);
    if (image.empty() || bytes_ + bytes > max_bytes_) return false;
    auto [it, added] = images_.emplace(id, image);
    if (!added) return false;
    bytes_ += bytes;
    return true;
  }
  // `id`'s image, or an empty one when none was kept.
  cv::Mat Find(const std::string& id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = images_.find(id);
    return it == images_.end() ? cv::Mat() : it->second;
  }
  size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return images_.size();
  }

 private:
  const size_t max_bytes_;
  mutable std::mutex mutex_;
  std::map<std::string, cv::Mat> images_;
  size_t bytes_ = 0;
};

}  // namespace handeye

#endif  // HANDEYE_IO_VISION_IMAGE_STORE_H_
