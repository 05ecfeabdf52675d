// One definition of each summary statistic the project reports. Every
// median, quantile (p95) and RMS in result.yaml, the report, the console
// and the bench comes from here, so "the same" number is the same number
// wherever it is printed.
#ifndef HANDEYE_CORE_STATISTICS_H_
#define HANDEYE_CORE_STATISTICS_H_

#include <vector>

namespace handeye {

// The median: the middle value, or the mean of the two middle values for an
// even count. 0 for an empty list.
double Median(std::vector<double> values);

// The p-quantile, p in [0, 1], by linear interpolation between order
// statistics: with the values sorted x_0 <= ... <= x_{n-1}, position
// h = p (n - 1) and Q = x_floor(h) + (h - floor(h)) (x_ceil(h) - x_floor(h))
// (Hyndman & Fan's definition 7, numpy's default). Quantile(v, 0.5) equals
// Median(v). 0 for an empty list.
double Quantile(std::vector<double> values, double p);

// sqrt(mean(x^2)); 0 for an empty list.
double Rms(const std::vector<double>& values);

}  // namespace handeye

#endif  // HANDEYE_CORE_STATISTICS_H_
