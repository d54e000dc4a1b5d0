#include "cemrl/model/decoder.h"

#include <stdexcept>
#include <string>

namespace cemrl {

namespace {
std::vector<nn::Index> decoderWidths(const DecoderConfig& c, int out) {
  std::vector<nn::Index> widths = {c.obs_dim + c.action_dim + c.latent_dim};
  for (int h : c.hidden) widths.push_back(h);
  widths.push_back(out);
  return widths;
}
}  // namespace

template <typename Scalar>
Decoder<Scalar>::Decoder(const DecoderConfig& config, std::mt19937_64& rng)
    : config_(config),
      state_net_(decoderWidths(config, config.state_dims), rng),
      reward_net_(decoderWidths(config, 1), rng) {
  if (config.state_dims < 1 || config.state_dims > config.obs_dim) {
    throw std::invalid_argument("Decoder: state_dims must be in [1, obs_dim]");
  }
  setThreads(config.threads);
}

template <typename Scalar>
void Decoder<Scalar>::setThreads(int threads) {
  pair_.reset(threads);  // throws unless 1 or 2
  config_.threads = threads;
}

template <typename Scalar>
void Decoder<Scalar>::forward(const nn::ConstRef<Scalar>& s, const nn::ConstRef<Scalar>& a,
                              const nn::ConstRef<Scalar>& z) {
  const int O = config_.obs_dim, A = config_.action_dim, D = config_.latent_dim;
  if (s.rows() != O || a.rows() != A || z.rows() != D || a.cols() != s.cols() ||
      z.cols() != s.cols()) {
    throw std::invalid_argument("Decoder::forward: inputs " + std::to_string(s.rows()) + "/" +
                                std::to_string(a.rows()) + "/" + std::to_string(z.rows()) +
                                " rows do not fit obs " + std::to_string(O) + ", action " +
                                std::to_string(A) + ", latent " + std::to_string(D));
  }
  input_.resize(O + A + D, s.cols());
  input_.topRows(O) = s;
  input_.middleRows(O, A) = a;
  input_.bottomRows(D) = z;
  pair_.run([&] { state_net_.forward(input_); }, [&] { reward_net_.forward(input_); });
}

template <typename Scalar>
const typename Decoder<Scalar>::Mat& Decoder<Scalar>::backward(
    const nn::ConstRef<Scalar>& d_state, const nn::ConstRef<Scalar>& d_reward) {
  const int D = config_.latent_dim;
  pair_.run([&] { state_net_.backward(d_state); }, [&] { reward_net_.backward(d_reward); });
  // Mlp::backward's input gradient is the first layer's.
  d_z_ = state_net_.layers().front().inputGrad().bottomRows(D);
  d_z_ += reward_net_.layers().front().inputGrad().bottomRows(D);
  return d_z_;
}

template <typename Scalar>
void Decoder<Scalar>::zeroGrad() {
  state_net_.zeroGrad();
  reward_net_.zeroGrad();
}

template <typename Scalar>
nn::ParamList<Scalar> Decoder<Scalar>::params() {
  nn::ParamList<Scalar> list = state_net_.params();
  nn::appendParams(list, reward_net_.params());
  return list;
}

template class Decoder<float>;
template class Decoder<double>;

}  // namespace cemrl
