#include "refine/fixed_parameters.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace handeye {

bool FindLabel(const std::vector<LabeledBlock>& blocks,
               const std::string& name, int* block, int* coordinate) {
  for (size_t b = 0; b < blocks.size(); ++b) {
    for (size_t c = 0; c < blocks[b].names.size(); ++c) {
      if (blocks[b].names[c] == name) {
        *block = static_cast<int>(b);
        *coordinate = static_cast<int>(c);
        return true;
      }
    }
  }
  return false;
}

std::string AllLabelNames(const std::vector<LabeledBlock>& blocks) {
  std::string out;
  for (const LabeledBlock& block : blocks) {
    for (const std::string& name : block.names) {
      if (!out.empty()) out += ", ";
      out += name;
    }
  }
  return out;
}

std::string DirectionText(const std::vector<std::string>& parameters,
                          const std::vector<double>& weights) {
  double largest = 0.0;
  for (double w : weights) largest = std::max(largest, std::abs(w));
  if (largest == 0.0) return "";
  // The sign of the first term is +.
  const double sign = weights.empty() || weights[0] >= 0.0 ? 1.0 : -1.0;
  std::string out;
  for (size_t i = 0; i < parameters.size(); ++i) {
    const double w = sign * weights[i] / largest;
    const bool unit = std::abs(std::abs(w) - 1.0) < 0.005;
    char coefficient[32] = "";
    if (!unit) std::snprintf(coefficient, sizeof(coefficient), "%.2f ",
                             std::abs(w));
    if (i == 0) {
      out += (w < 0.0 ? "-" : "") + std::string(coefficient) + parameters[i];
    } else {
      out += std::string(w < 0.0 ? " - " : " + ") + coefficient +
             parameters[i];
    }
  }
  return out;
}

}  // namespace handeye
