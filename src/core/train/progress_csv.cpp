#include "cemrl/train/progress_csv.h"

#include <cmath>
#include <sstream>

namespace cemrl {

std::string ProgressColumns::header() const {
  std::string h =
      "epoch,env_steps,wall_time_s,collect_return,eval_return_switch,eval_return_fixed,"
      "eval_velocity_error_switch,eval_settle_ticks_switch,eval_settled_fraction_switch,"
      "eval_velocity_error_fixed,elbo_loss,elbo_validation,state_loss,reward_loss,kl_z,"
      "kl_y,recon_steps,q1_loss,q2_loss,policy_loss,alpha,log_pi";
  if (few_shot) h += ",eval_return_few_shot";
  if (target_entropy) h += ",target_entropy";
  if (q_lr) h += ",q_lr";
  if (classes) {
    h += ",eval_class_accuracy_switch,eval_classes_separated_switch,"
         "eval_class_accuracy_fixed,eval_classes_separated_fixed";
  }
  h += ",collect_s,reconstruction_s,relabel_s,sac_s,eval_s,checkpoint_s";
  return h;
}

std::string ProgressColumns::row(const EpochLog& log) const {
  const auto& r = log.reconstruction;
  const auto& s = log.sac;
  const double nan = std::nan("");
  auto ev = [&](double v) { return log.evaluated ? v : nan; };
  std::ostringstream out;
  out << log.epoch << ',' << log.env_steps << ',' << log.wall_time << ',' << log.collect_return
      << ',' << ev(log.eval_switch.mean_return) << ',' << ev(log.eval_fixed.mean_return) << ','
      << ev(log.eval_switch.velocity_error) << ',' << ev(log.eval_switch.settle_ticks) << ','
      << ev(log.eval_switch.settled_fraction) << ',' << ev(log.eval_fixed.velocity_error) << ','
      << r.train_loss << ',' << r.validation_loss << ',' << r.state_loss << ',' << r.reward_loss
      << ',' << r.kl_z << ',' << r.kl_y << ',' << r.steps << ',' << s.q1_loss << ',' << s.q2_loss
      << ',' << s.policy_loss << ',' << s.alpha << ',' << s.log_pi_mean;
  if (few_shot) out << ',' << ev(log.eval_few_shot.final_return);
  if (target_entropy) out << ',' << log.target_entropy;
  if (q_lr) out << ',' << log.q_lr;
  if (classes) {
    // Separated: 1 or 0, nan when the episodes met one direction only.
    auto separated = [&](const EvalStats& e) {
      return e.directions.size() < 2 ? nan : double(e.classes_separated);
    };
    out << ',' << ev(log.eval_switch.class_accuracy) << ',' << ev(separated(log.eval_switch))
        << ',' << ev(log.eval_fixed.class_accuracy) << ',' << ev(separated(log.eval_fixed));
  }
  const EpochSeconds& t = log.seconds;
  out << ',' << t.collect << ',' << t.reconstruction << ',' << t.relabel << ',' << t.sac << ','
      << t.eval << ',' << t.checkpoint;
  return out.str();
}

}  // namespace cemrl
