#include "cemrl/nn/mlp.h"

#include <cmath>
#include <string>

#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {

template <typename Scalar>
Mlp<Scalar>::Mlp(const std::vector<Index>& widths, std::mt19937_64& rng)
    : widths_(widths) {
  if (widths.size() < 2) throwShape("Mlp", "needs at least {in, out} widths, got " +
                                               std::to_string(widths.size()));
  const std::size_t n = widths.size() - 1;
  linears_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    linears_.emplace_back(widths[i], widths[i + 1]);  // throws on non-positive widths
    Linear<Scalar>& l = linears_.back();
    if (i + 1 < n) {
      l.initWeightsUniform(rng, Scalar(1.0 / std::sqrt(static_cast<double>(widths[i]))));
      l.initBiasConstant(Scalar(kHiddenBiasInit));
    } else {
      l.initWeightsUniform(rng, Scalar(kLastLayerInit));
      l.initBiasUniform(rng, Scalar(kLastLayerInit));
    }
  }
  hidden_.resize(n - 1);
  masked_.resize(n - 1);
}

template <typename Scalar>
const typename Mlp<Scalar>::Mat& Mlp<Scalar>::forward(const ConstRef<Scalar>& x) {
  if (x.rows() != inFeatures())
    requireShape("Mlp", "input", x.rows(), x.cols(), inFeatures(), -1);
  const std::size_t n = linears_.size();
  // Each hidden Linear writes its ReLU's output into hidden_, which the next layer reads
  // in place and gets back in backward (forwardUncached): no copies.
  const Mat* h = &linears_[0].forward(x, n > 1 ? &hidden_[0] : nullptr);
  for (std::size_t i = 1; i < n; ++i)
    h = &linears_[i].forwardUncached(hidden_[i - 1], i + 1 < n ? &hidden_[i] : nullptr);
  return *h;
}

template <typename Scalar>
const typename Mlp<Scalar>::Mat& Mlp<Scalar>::backward(const ConstRef<Scalar>& dy,
                                                       bool input_grad) {
  if (dy.rows() != outFeatures() || dy.cols() != output().cols())
    requireShape("Mlp", "output gradient", dy.rows(), dy.cols(), outFeatures(), output().cols());
  const std::size_t n = linears_.size();
  if (n == 1) return linears_[0].backward(dy, input_grad);
  const Mat* g = &linears_[n - 1].backwardWithInput(dy, hidden_[n - 2]);
  for (std::size_t i = n - 1; i-- > 0;) {
    // nn::ReLU's backward: the derivative at 0 taken as 0.
    masked_[i] = (linears_[i].output().array() > Scalar(0)).select(g->array(), Scalar(0));
    g = i > 0 ? &linears_[i].backwardWithInput(masked_[i], hidden_[i - 1])
              : &linears_[0].backward(masked_[i], input_grad);
  }
  return *g;
}

template <typename Scalar>
void Mlp<Scalar>::zeroGrad() {
  for (auto& l : linears_) l.zeroGrad();
}

template <typename Scalar>
ParamList<Scalar> Mlp<Scalar>::params() {
  ParamList<Scalar> all;
  for (auto& l : linears_) appendParams(all, l.params());
  return all;
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace cemrl::nn
