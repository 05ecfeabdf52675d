// Target detection time per 1600 x 1200 image: a 9x6 chessboard, a 5x7
// ChArUco board (ROS-I's 36.2 / 18.3 mm, DICT_6X6_250) and a 10x10
// modified circle grid, each at realistic blur, noise and lighting; one
// image at a time, and a batch of 8 views on one thread against all cores
// (a thread pool drawing images from a shared counter, as DetectCorners
// does), with OpenCV's own parallel loops off (cv::setNumThreads(1): the
// pool is the only parallelism) or at OpenCV's default (what DetectCorners
// runs with; the sector-based chessboard detector is parallel inside).
#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Geometry>
#include <opencv2/core/utility.hpp>

#include "io/vision/detect.h"
#include "io/vision/render.h"

namespace handeye {
namespace {

CameraModel Camera() {
  CameraModel camera;
  camera.width = 1600;
  camera.height = 1200;
  camera.model = CameraModelType::kOpenCv;
  camera.fx = camera.fy = 1400.0;
  camera.cx = 799.5;
  camera.cy = 599.5;
  camera.distortion = {-0.08, 0.03, 0.0, 0.0, 0.0};
  return camera;
}

TargetSpec Target(int kind) {
  TargetSpec target;
  if (kind == 0) {
    target.type = TargetType::kChessboard;
    target.cols = 9;
    target.rows = 6;
    target.square = 0.025;
  } else if (kind == 1) {
    target.type = TargetType::kCharuco;
    target.cols = 5;
    target.rows = 7;
    target.square = 0.036195;
    target.marker = 0.018256;
  } else {
    target.type = TargetType::kCircles;
    target.cols = 10;
    target.rows = 10;
    target.square = 0.0254;
    target.origin_marker = OriginMarker::kLargeDot;
  }
  return target;
}

// View i of a target: 0.5-0.7 m away, tilted and rolled differently.
cv::Mat Render(const TargetSpec& target, int i) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : CornersInTarget(target)) {
    centre += p / NumCorners(target);
  }
  Rigid3d pose;
  pose.rotation =
      Eigen::AngleAxisd(0.3 * i - 1.0, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(0.2 + 0.08 * i,
                        Eigen::Vector3d(std::cos(i), std::sin(i), 0.0));
  if (HasLargeDotOrigin(target)) {  // printed side (z out of it) to camera
    pose.rotation =
        pose.rotation * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  }
  pose.translation =
      Eigen::Vector3d(0.02 * (i % 3) - 0.02, 0.01 * (i % 2), 0.5 + 0.03 * i) -
      pose.rotation * centre;
  RenderOptions options;
  options.blur_sigma_px = 0.8;
  options.noise_sigma = 2.0;
  options.light_gradient = 0.2;
  options.vignette = 0.2;
  options.seed = 17 + i;
  cv::Mat image;
  std::string error;
  if (!RenderTarget(Camera(), target, pose, options, &image, &error)) {
    return cv::Mat();
  }
  return image;
}

const char* Name(int kind) {
  return kind == 0 ? "chessboard_9x6" : kind == 1 ? "charuco_5x7" : "circles_10x10";
}

void BM_DetectOneImage(benchmark::State& state) {
  const TargetSpec target = Target(static_cast<int>(state.range(0)));
  const cv::Mat image = Render(target, 2);
  std::vector<CornerObservation> corners;
  std::string error;
  if (!DetectTarget(image, target, DetectOptions(), &corners, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  for (auto _ : state) {
    DetectTarget(image, target, DetectOptions(), &corners, &error);
    benchmark::DoNotOptimize(corners.data());
  }
  state.SetLabel(Name(static_cast<int>(state.range(0))));
}

// A batch of 8 views through `threads` workers (0: all cores), OpenCV's
// threads off (range(2) = 1) or at its default (0); the time is wall-clock
// for the batch, the counter the images per second.
void BM_DetectBatch(benchmark::State& state) {
  const TargetSpec target = Target(static_cast<int>(state.range(0)));
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads =
      state.range(1) == 0 ? cores : static_cast<unsigned>(state.range(1));
  const int opencv_threads_before = cv::getNumThreads();
  if (state.range(2) == 1) cv::setNumThreads(1);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 8; ++i) images.push_back(Render(target, i));
  std::atomic<int> found{0};
  for (auto _ : state) {
    std::atomic<size_t> next{0};
    found = 0;
    auto worker = [&]() {
      std::vector<CornerObservation> corners;
      std::string error;
      for (size_t k = next++; k < images.size(); k = next++) {
        if (DetectTarget(images[k], target, DetectOptions(), &corners, &error)) {
          ++found;
        }
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  cv::setNumThreads(opencv_threads_before);
  state.counters["images_per_s"] = benchmark::Counter(
      static_cast<double>(images.size()) * state.iterations(),
      benchmark::Counter::kIsRate);
  state.counters["found"] = found.load();
  state.SetLabel(std::string(Name(static_cast<int>(state.range(0)))) + ", " +
                 std::to_string(threads) + " threads, OpenCV " +
                 (state.range(2) == 1 ? "single-threaded" : "default"));
}

BENCHMARK(BM_DetectOneImage)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_DetectBatch)
    ->ArgsProduct({{0, 1, 2}, {1, 0}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace handeye

BENCHMARK_MAIN();
