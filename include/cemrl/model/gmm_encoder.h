#pragma once

#include <random>
#include <vector>

#include "cemrl/config/encoder_config.h"
#include "cemrl/nn/gaussian_fusion.h"
#include "cemrl/nn/linear.h"
#include "cemrl/nn/mlp.h"
#include "cemrl/nn/softmax.h"
#include "cemrl/nn/softplus.h"
#include "cemrl/nn/softplus_variance.h"
#include "cemrl/nn/task_pair.h"

namespace cemrl {

// The Gaussian-mixture task encoder (paper Sec. 5.4). Every context transition n
// goes through one shared MLP whose output holds the class logits (K), the means (K*D)
// and the variance pre-activations (K*D); the N <= T real transitions of a window are
// fused: class probabilities averaged, per class and latent dim a product of Gaussian
// factors. A window without any transition (episode start) gives the prior: uniform
// classes and p(z|k).
//
// Batches: contexts are input_dim x (T*B) with column b*T + n = entry n of window b, the
// mask T x B is 1 for real entries. Outputs: classProbs K x B, means and variances
// (K*D) x B with row k*D + d.
//
// From kSplitColumns context columns on (training batches, relabelling; never a tick's
// window) the shared MLP runs as two halves of the columns, the second on a replica of
// the MLP (weights copied in at each forward), and the two halves' weight gradients are
// added. The halves run side by side with threads = 2 and one after the other with 1:
// the same bits either way, so the thread count changes only the speed.
template <typename Scalar>
class GmmEncoder {
 public:
  using Mat = nn::Matrix<Scalar>;

  static constexpr Eigen::Index kSplitColumns = 512;

  GmmEncoder(const EncoderConfig& config, std::mt19937_64& rng);

  void forward(const nn::ConstRef<Scalar>& contexts, const nn::ConstRef<Scalar>& mask);

  // The per-tick path in two parts (TaskInference), and relabelling's (Relabeler). A
  // transition's factor depends on that transition alone, so a tick need only encode its
  // new transition, and relabelling each stored transition once: encodeHidden runs the
  // shared MLP's hidden layers (all but its output layer) on some context columns into
  // `hidden` (lastHiddenWidth() x columns), each column with the bits it has inside a
  // forward() of `window_columns` columns where encodesColumnsExactly(window_columns) says
  // so (nn::gemmColumnsAsIn), else equal to rounding; forwardFromHidden then gives
  // forward()'s outputs from the hidden features of whole windows (the output layer and
  // the fusion), the same as forward() on their contexts: from kSplitColumns columns on
  // its output layer runs on forward()'s two halves, because the head's product (under
  // the float kernel's rows: Eigen's) rounds the columns past its last full 4-column
  // panel apart from the others. Both split at kSplitColumns like forward(), the second
  // half on the replica, side by side with threads = 2. Inference only: backward()
  // refuses to follow them.
  void encodeHidden(const nn::ConstRef<Scalar>& contexts, Eigen::Index window_columns,
                    Mat& hidden);
  void forwardFromHidden(const nn::ConstRef<Scalar>& hidden, const nn::ConstRef<Scalar>& mask);
  // Whether encodeHidden gives every column exactly the bits of a forward() on
  // `window_columns` columns, on this thread's gemmPrecision(): every hidden product runs
  // on a kernel whose columns do not depend on the others (nn::gemmColumnsExact).
  bool encodesColumnsExactly(Eigen::Index window_columns) const;
  Eigen::Index lastHiddenWidth() const { return mlp_.layers().back().inFeatures(); }

  // Gradients of a loss w.r.t. the three outputs; accumulates parameter gradients.
  // Windows without transitions get no gradient. Only after forward().
  void backward(const nn::ConstRef<Scalar>& d_class_probs, const nn::ConstRef<Scalar>& d_means,
                const nn::ConstRef<Scalar>& d_variances);
  void zeroGrad();

  const Mat& classProbs() const { return q_; }
  const Mat& means() const { return mu_; }
  const Mat& variances() const { return var_; }
  // Index of the most likely class of window b.
  int mostLikelyClass(Eigen::Index b) const;

  // Prior p(z | k) as (K*D) x 1 columns; gradients land in the learned prior's layer.
  const Mat& priorMean() const { return prior_mean_; }
  const Mat& priorStd() const { return prior_std_; }
  void backwardPrior(const nn::ConstRef<Scalar>& d_prior_mean,
                     const nn::ConstRef<Scalar>& d_prior_std);
  // Recomputes the prior from the learned prior's parameters (after loading weights).
  void refreshPrior() { computePrior(); }

  // Network parameters (the shared MLP), then the learned prior's if any.
  nn::ParamList<Scalar> params();
  const EncoderConfig& config() const { return config_; }
  void setThreads(int threads);  // 1 or 2; the result does not depend on it
  int threads() const { return pair_.threads(); }

 private:
  void computePrior();
  // First column of the second half of a product of `columns` columns; 0: not split.
  static Eigen::Index splitOf(Eigen::Index columns) {
    return columns >= kSplitColumns ? columns / 2 : 0;
  }
  // The replica's layers [first, last) get the MLP's weights.
  void copyToReplica(std::size_t first, std::size_t last);
  void checkWindows(const char* what, const char* rows_name, Eigen::Index rows,
                    Eigen::Index expected_rows, Eigen::Index columns,
                    const nn::ConstRef<Scalar>& mask) const;
  // forward() from the MLP's outputs: heads, fusion, class average, prior for empty windows.
  void fuse(const Mat& out, const nn::ConstRef<Scalar>& mask);

  EncoderConfig config_;
  int K_, D_, T_;
  nn::Mlp<Scalar> mlp_;
  nn::Mlp<Scalar> replica_;  // the second half of a split forward
  nn::TaskPair pair_;
  Eigen::Index split_ = 0;  // first column of the replica's half; 0: not split
  Mat out_;                 // both halves' outputs side by side
  bool backward_ready_ = false;  // the last forward was forward(), not forwardFromHidden()
  Mat tick_hidden_[2];           // encodeHidden's layer outputs, alternating
  Mat replica_hidden_[2];        // the same for the replica's half of a split encodeHidden
  Mat half_hidden_[2];           // a split encodeHidden's halves before they are joined
  nn::Softmax<Scalar> softmax_;
  nn::SoftplusVariance<Scalar> variance_head_;
  nn::GaussianFusion<Scalar> fusion_;
  // Learned prior: Linear on one-hot(k) -> [mean (D), softplus^-1 std (D)].
  nn::Linear<Scalar> prior_layer_;
  nn::Softplus<Scalar> prior_softplus_;
  Mat one_hot_;
  Mat prior_mean_, prior_std_;

  Mat mask_;
  Eigen::Matrix<Scalar, 1, Eigen::Dynamic> count_;  // N_b
  Mat factor_means_, factor_vars_;  // fusion inputs, padding neutralised
  Mat q_, mu_, var_;
  Mat d_p_, d_factor_vars_, d_out_;
};

}  // namespace cemrl
