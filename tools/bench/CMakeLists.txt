# handeye::bench — the `handeye bench` loops (accuracy against the
# Cramer-Rao bound and OpenCV, speed, real data) and the OpenCV solver
# adapters; benchmarks/ reuses them.
handeye_add_library(bench EXPORT bench SOURCES
  bench_opencv.h bench_opencv.cc
  bench_accuracy.h bench_accuracy.cc bench_trial.h bench_trial.cc
  bench_speed.h bench_speed.cc
  bench_real.h bench_real.cc bench_tables.cc
)
target_link_libraries(handeye_bench PUBLIC handeye::calib
                      handeye_opencv::calib3d)
# The real-data tables read the public layouts (tools/bench/bench_real.cc).
target_link_libraries(handeye_bench PRIVATE handeye::import)
