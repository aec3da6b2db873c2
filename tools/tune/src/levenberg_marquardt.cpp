// Levenberg-Marquardt (levenberg_marquardt.hpp): a step solves (A + lambda diag A) d = -g with
// A = J^T J and g = J^T r; a step that lowers the cost is taken and lambda shrinks, one that
// does not is retried with a larger lambda. Non-finite trial residuals count as no better.
#include "levenberg_marquardt.hpp"

#include <algorithm>
#include <cmath>

namespace gimbal::tune::detail {

namespace {

constexpr double kStep = 1e-6;  // forward-difference step, relative to max(1, |x|)
constexpr double kLambdaStart = 1e-3;
constexpr double kLambdaMax = 1e12;
constexpr double kRelativeTolerance = 1e-12;

double cost_of(const Eigen::VectorXd& r) {
  const double c = r.squaredNorm();
  return std::isfinite(c) ? c : HUGE_VAL;
}

}  // namespace

LmResult levenberg_marquardt(const ResidualFunction& f, Eigen::VectorXd x0, std::size_t residuals,
                             std::size_t max_iterations) {
  const Eigen::Index n = x0.size();
  const auto m = static_cast<Eigen::Index>(residuals);
  LmResult out;
  out.x = std::move(x0);
  Eigen::VectorXd r(m);
  f(out.x, r);
  out.cost = cost_of(r);
  if (!std::isfinite(out.cost) || out.cost == HUGE_VAL) {
    out.finite = false;
    return out;
  }
  Eigen::MatrixXd jac(m, n);
  Eigen::VectorXd rt(m);
  double lambda = kLambdaStart;
  for (; out.iterations < max_iterations; ++out.iterations) {
    for (Eigen::Index j = 0; j < n; ++j) {
      Eigen::VectorXd xt = out.x;
      const double h = kStep * std::max(1.0, std::abs(xt[j]));
      xt[j] += h;
      f(xt, rt);
      jac.col(j) = (rt - r) / h;
    }
    const Eigen::MatrixXd a = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * r;
    bool improved = false;
    while (lambda < kLambdaMax) {
      Eigen::MatrixXd damped = a;
      for (Eigen::Index j = 0; j < n; ++j) {
        damped(j, j) += lambda * std::max(a(j, j), 1e-12);
      }
      const Eigen::VectorXd step = damped.ldlt().solve(-g);
      const Eigen::VectorXd xt = out.x + step;
      f(xt, rt);
      const double ct = cost_of(rt);
      if (step.allFinite() && ct < out.cost) {
        const double gain = (out.cost - ct) / out.cost;
        out.x = xt;
        r = rt;
        out.cost = ct;
        lambda = std::max(lambda / 3.0, 1e-12);
        improved = gain > kRelativeTolerance;
        break;
      }
      lambda *= 4.0;
    }
    if (!improved) {
      break;
    }
  }
  return out;
}

}  // namespace gimbal::tune::detail
