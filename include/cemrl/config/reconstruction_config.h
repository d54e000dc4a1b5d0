#pragma once

namespace cemrl {

// The encoder-decoder training's settings (train/reconstruction_trainer.h), in config/ so that CemrlConfig and its parser
// sit below the model and the trainer they configure.
struct ReconstructionConfig {
  double lr = 3e-4;
  int batch_size = 256;
  int max_steps = 5000;          // per epoch, fewer with early stopping
  double alpha_kl = 1e-3;
  double beta_kl = 1e-3;
  double validation_fraction = 0.2;
  int patience = 500;            // steps without a better validation loss
  int eval_interval = 50;        // steps between validation losses
  int reweight_interval = 50;    // steps between adaptive loss-weight updates
  bool adaptive_weights = true;
  // Train the class head on each target's base task (ReplayBuffer::baseTask, known in
  // simulation) instead of leaving classes to the ELBO: see Elbo. Targets without a base
  // task (-1) keep the unsupervised terms. Inference never sees labels.
  bool class_supervision = false;
  double class_loss_weight = 1.0;  // of the cross-entropy -log q(base task | context)
};

}  // namespace cemrl
