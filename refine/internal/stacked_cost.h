// StackedCost: the residuals of several cost functions on the same
// parameter blocks, one after the other, as one residual block.
//
// A view's corners without a robust loss share their parameter blocks
// (robot_side, world_side, and the view's own blocks), so the refinement
// gives Ceres one residual block per view instead of one per corner: Ceres's
// per-block work on every evaluation (the buffers' validity checks, the
// manifolds' Jacobians) is then done once per view. Residuals and Jacobian
// rows are exactly the parts' in order, so the problem is the same problem.
// A robust loss acts on one block's whole residual, so corners under a loss
// stay one block each.
#ifndef HANDEYE_REFINE_INTERNAL_STACKED_COST_H_
#define HANDEYE_REFINE_INTERNAL_STACKED_COST_H_

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <glog/logging.h>

namespace handeye {

class StackedCost : public ceres::CostFunction {
 public:
  // The most parameter blocks a part may have.
  static constexpr int kMaxBlocks = 8;

  // `parts`: at least one, all with the same parameter block sizes.
  explicit StackedCost(std::vector<std::unique_ptr<ceres::CostFunction>> parts)
      : parts_(std::move(parts)) {
    CHECK(!parts_.empty());
    *mutable_parameter_block_sizes() = parts_[0]->parameter_block_sizes();
    CHECK_LE(parameter_block_sizes().size(), static_cast<size_t>(kMaxBlocks));
    int rows = 0;
    for (const auto& part : parts_) {
      CHECK(part->parameter_block_sizes() == parameter_block_sizes());
      rows += part->num_residuals();
    }
    set_num_residuals(rows);
  }

  int num_parts() const { return static_cast<int>(parts_.size()); }

  bool Evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    const int blocks = static_cast<int>(sizes.size());
    // Row-major Jacobians: a part's rows are contiguous in each block's.
    std::array<double*, kMaxBlocks> part_jacobians{};
    int row = 0;
    for (const auto& part : parts_) {
      if (jacobians != nullptr) {
        for (int b = 0; b < blocks; ++b) {
          part_jacobians[b] =
              jacobians[b] != nullptr ? jacobians[b] + row * sizes[b]
                                      : nullptr;
        }
      }
      if (!part->Evaluate(parameters, residuals + row,
                          jacobians != nullptr ? part_jacobians.data()
                                               : nullptr)) {
        return false;
      }
      row += part->num_residuals();
    }
    return true;
  }

 private:
  std::vector<std::unique_ptr<ceres::CostFunction>> parts_;
};

}  // namespace handeye

#endif  // HANDEYE_REFINE_INTERNAL_STACKED_COST_H_
