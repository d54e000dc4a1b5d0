#include "cemrl/nn/adam.h"

#include <cmath>
#include <string>

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
Adam<Scalar>::Adam(ParamList<Scalar> params, double lr, double beta1, double beta2, double eps)
    : params_(std::move(params)), lr_(lr), beta1_(beta1), beta2_(beta2), eps_(eps) {
  m_.reserve(params_.size());
  v_.reserve(params_.size());
  for (const auto& p : params_) {
    m_.push_back(Mat::Zero(p.rows, p.cols));
    v_.push_back(Mat::Zero(p.rows, p.cols));
  }
}

template <typename Scalar>
void Adam<Scalar>::step() {
  ++step_;
  // Bias corrections in double: b2^t for t in the millions is not accurate in float.
  const double bc1 = 1.0 - std::pow(beta1_, static_cast<double>(step_));
  const double bc2 = 1.0 - std::pow(beta2_, static_cast<double>(step_));
  const Scalar step_size = static_cast<Scalar>(lr_ / bc1);
  const Scalar inv_sqrt_bc2 = static_cast<Scalar>(1.0 / std::sqrt(bc2));
  const Scalar b1 = static_cast<Scalar>(beta1_), b2 = static_cast<Scalar>(beta2_);
  const Scalar eps = static_cast<Scalar>(eps_);
  for (std::size_t i = 0; i < params_.size(); ++i) {
    auto g = params_[i].gradMap().array();
    auto p = params_[i].valueMap().array();
    auto m = m_[i].array();
    auto v = v_[i].array();
    m = b1 * m + (Scalar(1) - b1) * g;
    v = b2 * v + (Scalar(1) - b2) * g.square();
    p -= step_size * m / (v.sqrt() * inv_sqrt_bc2 + eps);
  }
}

template <typename Scalar>
void Adam<Scalar>::setState(std::int64_t step, const std::vector<Mat>& m,
                            const std::vector<Mat>& v) {
  if (m.size() != params_.size() || v.size() != params_.size())
    throwShape("Adam", "state has " + std::to_string(m.size()) + " / " +
                           std::to_string(v.size()) + " moment tensors, expected " +
                           std::to_string(params_.size()));
  for (std::size_t i = 0; i < params_.size(); ++i) {
    requireShape("Adam", "first moment", m[i].rows(), m[i].cols(), params_[i].rows, params_[i].cols);
    requireShape("Adam", "second moment", v[i].rows(), v[i].cols(), params_[i].rows, params_[i].cols);
  }
  if (step < 0) throw std::invalid_argument("Adam: negative step count");
  step_ = step;
  m_ = m;
  v_ = v;
}

template class Adam<float>;
template class Adam<double>;

}  // namespace cemrl::nn
