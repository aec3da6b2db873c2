// A small Levenberg-Marquardt least-squares solver (forward-difference Jacobian, Marquardt's
// diagonal scaling) for fit_plant's joint refinement: a dozen parameters, a few thousand
// residuals. The parameters should be scaled to order one.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <functional>

namespace gimbal::tune::detail {

/// Fills the residuals (of a fixed size) for the parameters.
using ResidualFunction = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& r)>;

struct LmResult {
  Eigen::VectorXd x;
  double cost = 0.0;  ///< sum of squared residuals at x
  std::size_t iterations = 0;
  bool finite = true;  ///< false: the residuals were not finite at the start
};

[[nodiscard]] LmResult levenberg_marquardt(const ResidualFunction& f, Eigen::VectorXd x0,
                                           std::size_t residuals, std::size_t max_iterations = 100);

}  // namespace gimbal::tune::detail
