#include "cemrl/nn/mse_loss.h"

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
const typename MseLoss<Scalar>::Row& MseLoss<Scalar>::forwardPerSample(
    const ConstRef<Scalar>& prediction, const ConstRef<Scalar>& target) {
  requireSameShape("MseLoss", "prediction", prediction, "target", target);
  diff_ = prediction - target;
  per_sample_.resize(diff_.cols());
  per_sample_ = Scalar(0.5) * diff_.colwise().squaredNorm();
  return per_sample_;
}

template <typename Scalar>
Scalar MseLoss<Scalar>::forward(const ConstRef<Scalar>& prediction,
                                const ConstRef<Scalar>& target) {
  forwardPerSample(prediction, target);
  return diff_.cols() > 0 ? per_sample_.sum() / Scalar(diff_.cols()) : Scalar(0);
}

template <typename Scalar>
const typename MseLoss<Scalar>::Mat& MseLoss<Scalar>::backward(Scalar scale) {
  grad_.resize(diff_.rows(), diff_.cols());
  grad_ = diff_ * (scale / Scalar(diff_.cols() > 0 ? diff_.cols() : 1));
  return grad_;
}

template <typename Scalar>
const typename MseLoss<Scalar>::Mat& MseLoss<Scalar>::backwardPerSample(
    const Eigen::Ref<const Row>& weight) {
  requireShape("MseLoss", "per-sample weight", weight.rows(), weight.cols(), 1, diff_.cols());
  grad_.resize(diff_.rows(), diff_.cols());
  grad_ = diff_.array().rowwise() * weight.array();
  return grad_;
}

template class MseLoss<float>;
template class MseLoss<double>;

}  // namespace cemrl::nn
