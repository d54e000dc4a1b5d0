#include "cemrl/train/policy_average.h"

#include <stdexcept>
#include <string>

namespace cemrl {

void averagePolicies(CemrlModel& target, const std::vector<const CemrlModel*>& models) {
  if (models.empty()) throw std::invalid_argument("averagePolicies: no models to average");
  for (std::size_t m = 0; m < models.size(); ++m) {
    if (models[m]->config().yaml != target.config().yaml) {
      throw std::invalid_argument("averagePolicies: model " + std::to_string(m + 1) +
                                  " of " + std::to_string(models.size()) +
                                  " was trained with another config than the target");
    }
  }
  const nn::ParamList<float>& out = target.sac().policyParams();
  // Summed in double, in model order: the same files give the same bits.
  for (std::size_t i = 0; i < out.size(); ++i) {
    Eigen::ArrayXd sum = Eigen::ArrayXd::Zero(out[i].size());
    for (const CemrlModel* m : models) {
      const nn::Param<float>& p = m->sac().policyParams()[i];
      sum += Eigen::Map<const Eigen::ArrayXf>(p.value, p.size()).cast<double>();
    }
    Eigen::Map<Eigen::ArrayXf>(out[i].value, out[i].size()) =
        (sum / static_cast<double>(models.size())).cast<float>();
  }
}

}  // namespace cemrl
