#include "cemrl/model/gmm_encoder.h"

#include "cemrl/nn/gemm.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace cemrl {

namespace {
std::vector<nn::Index> encoderWidths(const EncoderConfig& c) {
  std::vector<nn::Index> widths = {c.input_dim};
  for (int h : c.hidden) widths.push_back(h);
  widths.push_back(c.num_classes + 2 * c.num_classes * c.latent_dim);
  return widths;
}

// The hidden layers of `mlp` (Linear then ReLU, as Mlp::forward computes them) on
// `contexts`, every product's columns as in a product of `reference` columns
// (nn::gemmColumnsAsIn); the layers' outputs alternate in `scratch`, the last one goes
// to `hidden`. Needs at least one hidden layer.
template <typename Scalar>
void runHiddenLayers(const nn::Mlp<Scalar>& mlp, const nn::ConstRef<Scalar>& contexts,
                     Eigen::Index reference, nn::Matrix<Scalar> (&scratch)[2],
                     nn::Matrix<Scalar>& hidden) {
  const auto& layers = mlp.layers();
  const std::size_t hidden_layers = layers.size() - 1;
  for (std::size_t i = 0; i < hidden_layers; ++i) {
    nn::Matrix<Scalar>& y = i + 1 == hidden_layers ? hidden : scratch[i % 2];
    y.resize(layers[i].outFeatures(), contexts.cols());
    if (i == 0) {
      nn::gemmColumnsAsIn<Scalar>(y, layers[i].weight(), contexts, reference);
    } else {
      nn::gemmColumnsAsIn<Scalar>(y, layers[i].weight(), scratch[(i - 1) % 2], reference);
    }
    y.colwise() += layers[i].bias();
    y = y.cwiseMax(Scalar(0));
  }
}
}  // namespace

template <typename Scalar>
GmmEncoder<Scalar>::GmmEncoder(const EncoderConfig& config, std::mt19937_64& rng)
    : config_(config),
      K_(config.num_classes),
      D_(config.latent_dim),
      T_(config.context_length),
      mlp_(encoderWidths(config), rng),
      replica_(mlp_),
      variance_head_(Scalar(config.variance_floor)),
      fusion_(config.context_length),
      prior_layer_(config.num_classes, 2 * config.latent_dim) {
  setThreads(config.threads);
  if (K_ < 1 || D_ < 1 || T_ < 1 || config.input_dim < 1 || !(config.prior_std > 0)) {
    throw std::invalid_argument("GmmEncoder: classes, latent dim, context length and input "
                                "dim must be >= 1 and prior_std > 0");
  }
  one_hot_ = Mat::Identity(K_, K_);
  // The learned prior starts where the fixed one is: mean k, std prior_std.
  prior_layer_.weight().setZero();
  const double s = config.prior_std;
  const Scalar inv_softplus_std = Scalar(std::log(std::expm1(s)));
  for (int k = 0; k < K_; ++k) {
    for (int d = 0; d < D_; ++d) {
      prior_layer_.weight()(d, k) = Scalar(k);
      prior_layer_.weight()(D_ + d, k) = inv_softplus_std;
    }
  }
  prior_layer_.bias().setZero();
  computePrior();
}

template <typename Scalar>
void GmmEncoder<Scalar>::setThreads(int threads) {
  pair_.reset(threads);  // throws unless 1 or 2
  config_.threads = threads;
}

template <typename Scalar>
void GmmEncoder<Scalar>::computePrior() {
  const Mat& out = prior_layer_.forward(one_hot_);  // 2D x K
  const Mat& std_out = prior_softplus_.forward(out.bottomRows(D_));
  prior_mean_.resize(K_ * D_, 1);
  prior_std_.resize(K_ * D_, 1);
  for (int k = 0; k < K_; ++k) {
    for (int d = 0; d < D_; ++d) {
      prior_mean_(k * D_ + d, 0) = out(d, k);
      prior_std_(k * D_ + d, 0) = config_.learned_prior ? std_out(d, k) : Scalar(config_.prior_std);
      if (!config_.learned_prior) prior_mean_(k * D_ + d, 0) = Scalar(k);
    }
  }
}

template <typename Scalar>
void GmmEncoder<Scalar>::checkWindows(const char* what, const char* rows_name, Eigen::Index rows,
                                      Eigen::Index expected_rows, Eigen::Index columns,
                                      const nn::ConstRef<Scalar>& mask) const {
  if (rows != expected_rows || mask.rows() != T_ || columns != mask.cols() * T_) {
    throw std::invalid_argument(
        std::string("GmmEncoder::") + what + ": contexts " + std::to_string(rows) + "x" +
        std::to_string(columns) + " and mask " + std::to_string(mask.rows()) + "x" +
        std::to_string(mask.cols()) + " do not fit " + rows_name + " " +
        std::to_string(expected_rows) + " and T " + std::to_string(T_));
  }
}

template <typename Scalar>
void GmmEncoder<Scalar>::forward(const nn::ConstRef<Scalar>& contexts,
                                 const nn::ConstRef<Scalar>& mask) {
  checkWindows("forward", "input_dim", contexts.rows(), config_.input_dim, contexts.cols(),
               mask);
  const Eigen::Index columns = contexts.cols();
  split_ = splitOf(columns);
  if (split_ > 0) {
    copyToReplica(0, mlp_.layers().size());
    pair_.run([&] { mlp_.forward(contexts.leftCols(split_)); },
               [&] { replica_.forward(contexts.rightCols(columns - split_)); });
    out_.resize(mlp_.outFeatures(), columns);
    out_.leftCols(split_) = mlp_.output();
    out_.rightCols(columns - split_) = replica_.output();
  }
  fuse(split_ > 0 ? out_ : mlp_.forward(contexts), mask);
  backward_ready_ = true;
}

template <typename Scalar>
void GmmEncoder<Scalar>::copyToReplica(std::size_t first, std::size_t last) {
  for (std::size_t i = first; i < last; ++i) {
    replica_.layers()[i].weight() = mlp_.layers()[i].weight();
    replica_.layers()[i].bias() = mlp_.layers()[i].bias();
  }
}

template <typename Scalar>
void GmmEncoder<Scalar>::encodeHidden(const nn::ConstRef<Scalar>& contexts,
                                      Eigen::Index window_columns, Mat& hidden) {
  if (contexts.rows() != config_.input_dim) {
    throw std::invalid_argument("GmmEncoder::encodeHidden: contexts have " +
                                std::to_string(contexts.rows()) + " rows, expected " +
                                std::to_string(config_.input_dim));
  }
  const std::size_t hidden_layers = mlp_.layers().size() - 1;
  if (hidden_layers == 0) {
    hidden = contexts;
    return;
  }
  // The products of a forward() of window_columns columns have its halves' columns (the
  // second half's one more at most, which changes no kernel choice from 2 columns on).
  const Eigen::Index reference =
      splitOf(window_columns) > 0 ? splitOf(window_columns) : window_columns;
  const Eigen::Index columns = contexts.cols();
  const Eigen::Index split = splitOf(columns);
  if (split == 0) {
    runHiddenLayers<Scalar>(mlp_, contexts, reference, tick_hidden_, hidden);
    return;
  }
  copyToReplica(0, hidden_layers);
  pair_.run(
      [&] {
        runHiddenLayers<Scalar>(mlp_, contexts.leftCols(split), reference, tick_hidden_,
                                half_hidden_[0]);
      },
      [&] {
        runHiddenLayers<Scalar>(replica_, contexts.rightCols(columns - split), reference,
                                replica_hidden_, half_hidden_[1]);
      });
  hidden.resize(lastHiddenWidth(), columns);
  hidden.leftCols(split) = half_hidden_[0];
  hidden.rightCols(columns - split) = half_hidden_[1];
}

template <typename Scalar>
bool GmmEncoder<Scalar>::encodesColumnsExactly(Eigen::Index window_columns) const {
  const Eigen::Index split = splitOf(window_columns);
  const Eigen::Index halves[] = {split > 0 ? split : window_columns, window_columns - split};
  const auto& layers = mlp_.layers();
  for (std::size_t i = 0; i + 1 < layers.size(); ++i) {
    for (Eigen::Index reference : halves) {
      if (!nn::gemmColumnsExact<Scalar>(layers[i].outFeatures(), layers[i].inFeatures(),
                                        reference)) {
        return false;
      }
    }
  }
  return true;
}

template <typename Scalar>
void GmmEncoder<Scalar>::forwardFromHidden(const nn::ConstRef<Scalar>& hidden,
                                           const nn::ConstRef<Scalar>& mask) {
  checkWindows("forwardFromHidden", "the last hidden width", hidden.rows(), lastHiddenWidth(),
               hidden.cols(), mask);
  backward_ready_ = false;
  // forwardUncached: no copy of the input, as no backward may follow (backward_ready_).
  nn::Linear<Scalar>& head = mlp_.layers().back();
  const Eigen::Index columns = hidden.cols();
  const Eigen::Index split = splitOf(columns);
  if (split == 0) {
    fuse(head.forwardUncached(hidden), mask);
    return;
  }
  copyToReplica(mlp_.layers().size() - 1, mlp_.layers().size());
  nn::Linear<Scalar>& replica_head = replica_.layers().back();
  pair_.run([&] { head.forwardUncached(hidden.leftCols(split)); },
            [&] { replica_head.forwardUncached(hidden.rightCols(columns - split)); });
  out_.resize(head.outFeatures(), columns);
  out_.leftCols(split) = head.output();
  out_.rightCols(columns - split) = replica_head.output();
  fuse(out_, mask);
}

template <typename Scalar>
void GmmEncoder<Scalar>::fuse(const Mat& out, const nn::ConstRef<Scalar>& mask) {
  const Eigen::Index B = mask.cols();
  const int KD = K_ * D_;
  if (config_.learned_prior) computePrior();  // its parameters move with every step
  mask_ = mask;
  count_ = mask.colwise().sum();
  const Mat& p = softmax_.forward(out.topRows(K_));
  const Mat& v = variance_head_.forward(out.bottomRows(KD));

  // Padded factors get infinite variance: zero precision, no pull on the product.
  factor_means_ = out.middleRows(K_, KD);
  factor_vars_ = v;
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  for (Eigen::Index b = 0; b < B; ++b) {
    for (int n = 0; n < T_; ++n) {
      const Eigen::Index c = b * T_ + n;
      if (mask(n, b) != Scalar(0)) continue;
      factor_means_.col(c).setZero();
      // An empty window would fuse to 0 * inf; give it one neutral factor instead and
      // overwrite its result with the prior below.
      factor_vars_.col(c).setConstant(count_(b) > 0 ? inf : Scalar(1));
    }
  }
  fusion_.forward(factor_means_, factor_vars_);
  mu_ = fusion_.mean();
  var_ = fusion_.variance();

  q_.resize(K_, B);
  for (Eigen::Index b = 0; b < B; ++b) {
    if (count_(b) > 0) {
      q_.col(b).setZero();
      for (int n = 0; n < T_; ++n) {
        if (mask(n, b) != Scalar(0)) q_.col(b) += p.col(b * T_ + n);
      }
      q_.col(b) /= count_(b);
    } else {
      q_.col(b).setConstant(Scalar(1) / K_);
      mu_.col(b) = prior_mean_.col(0);
      var_.col(b) = prior_std_.col(0).array().square().matrix();
    }
  }
}

template <typename Scalar>
void GmmEncoder<Scalar>::backward(const nn::ConstRef<Scalar>& d_class_probs,
                                  const nn::ConstRef<Scalar>& d_means,
                                  const nn::ConstRef<Scalar>& d_variances) {
  if (!backward_ready_) {
    throw std::logic_error("GmmEncoder::backward: the last forward was forwardFromHidden "
                           "(inference only); run forward() first");
  }
  const Eigen::Index B = mask_.cols();
  const int KD = K_ * D_;
  fusion_.backward(d_means, d_variances);

  d_p_.resize(K_, B * T_);
  d_factor_vars_ = fusion_.factorVarianceGrad();
  d_out_.resize(K_ + 2 * KD, B * T_);
  d_out_.middleRows(K_, KD) = fusion_.factorMeanGrad();
  for (Eigen::Index b = 0; b < B; ++b) {
    for (int n = 0; n < T_; ++n) {
      const Eigen::Index c = b * T_ + n;
      const bool real = count_(b) > 0 && mask_(n, b) != Scalar(0);
      if (real) {
        d_p_.col(c) = d_class_probs.col(b) / count_(b);
      } else {
        d_p_.col(c).setZero();
        d_out_.middleRows(K_, KD).col(c).setZero();
        d_factor_vars_.col(c).setZero();
      }
    }
  }
  d_out_.topRows(K_) = softmax_.backward(d_p_);
  d_out_.bottomRows(KD) = variance_head_.backward(d_factor_vars_);
  if (split_ == 0) {
    mlp_.backward(d_out_, false);
    return;
  }
  const Eigen::Index columns = d_out_.cols();
  pair_.run([&] { mlp_.backward(d_out_.leftCols(split_), false); },
             [&] {
               replica_.zeroGrad();
               replica_.backward(d_out_.rightCols(columns - split_), false);
             });
  for (std::size_t i = 0; i < mlp_.layers().size(); ++i) {
    mlp_.layers()[i].weightGrad() += replica_.layers()[i].weightGrad();
    mlp_.layers()[i].biasGrad() += replica_.layers()[i].biasGrad();
  }
}

template <typename Scalar>
void GmmEncoder<Scalar>::backwardPrior(const nn::ConstRef<Scalar>& d_prior_mean,
                                       const nn::ConstRef<Scalar>& d_prior_std) {
  if (!config_.learned_prior) return;
  Mat d_out = Mat::Zero(2 * D_, K_);
  Mat d_std(D_, K_);
  for (int k = 0; k < K_; ++k) {
    for (int d = 0; d < D_; ++d) {
      d_out(d, k) = d_prior_mean(k * D_ + d, 0);
      d_std(d, k) = d_prior_std(k * D_ + d, 0);
    }
  }
  d_out.bottomRows(D_) = prior_softplus_.backward(d_std);
  prior_layer_.backward(d_out, false);
}

template <typename Scalar>
void GmmEncoder<Scalar>::zeroGrad() {
  mlp_.zeroGrad();
  prior_layer_.zeroGrad();
}

template <typename Scalar>
int GmmEncoder<Scalar>::mostLikelyClass(Eigen::Index b) const {
  Eigen::Index k = 0;
  q_.col(b).maxCoeff(&k);
  return static_cast<int>(k);
}

template <typename Scalar>
nn::ParamList<Scalar> GmmEncoder<Scalar>::params() {
  nn::ParamList<Scalar> list = mlp_.params();
  if (config_.learned_prior) nn::appendParams(list, prior_layer_.params());
  return list;
}

template class GmmEncoder<float>;
template class GmmEncoder<double>;

}  // namespace cemrl
