#!/usr/bin/python3
"""PyTorch baseline for bench/learning_bench.cpp: the same computations, same shapes.

Run with Debian's /usr/bin/python3 (python3-torch); bench/run_learning_bench.sh sets the
environment (OpenBLAS, malloc, OpenMP) and prints both sides in one table.

Output: human-readable lines, plus one machine-readable line per measurement:
  RESULT <key> step <median ms> <min ms> <cpu ms> <matrix-product FLOPs per step>
  RESULT <key> latency <p50 us> <p99 us> 0 0
(the FLOP counts are the same analytic counts learning_bench prints).
"""

import argparse
import copy
import math
import os
import resource
import statistics
import sys
import time

import torch
import torch.nn.functional as F
from torch import nn

OBS = 20
ACTION = 6
LATENT = 1
FEATURE = 2 * OBS + ACTION + 1  # [s, a, r, s'] = 47
BATCH = 256
LOG_2PI = math.log(2.0 * math.pi)
LOG_2 = math.log(2.0)


def make_mlp(widths):
    layers = []
    for i in range(len(widths) - 1):
        layers.append(nn.Linear(widths[i], widths[i + 1]))
        if i + 2 < len(widths):
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


def forward_flops(widths, n):
    return sum(2 * n * widths[i] * widths[i + 1] for i in range(len(widths) - 1))


def backward_flops(widths, n, first_input_grad):
    f = 2 * forward_flops(widths, n)
    if not first_input_grad:
        f -= 2 * n * widths[0] * widths[1]
    return f


def cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def time_step(key, args, steps_per_round, flops, step):
    steps_per_round = max(1, int(steps_per_round * args.step_scale))
    for _ in range(max(3, steps_per_round // 2)):  # warm-up
        step()
    per_step, cpu_per_step = [], []
    for _ in range(args.rounds):
        cpu_start = cpu_seconds()
        start = time.perf_counter()
        for _ in range(steps_per_round):
            step()
        per_step.append((time.perf_counter() - start) * 1e3 / steps_per_round)
        cpu_per_step.append((cpu_seconds() - cpu_start) * 1e3 / steps_per_round)
    med = statistics.median(per_step)
    best = min(per_step)
    cpu = statistics.median(cpu_per_step)
    print(f"{key:<14} median {med:.3f} ms, min {best:.3f} ms, cpu {cpu:.3f} ms "
          f"({args.rounds} rounds x {steps_per_round} steps), {flops / (med * 1e6):.1f} GFLOP/s")
    print(f"RESULT {key} step {med:.6f} {best:.6f} {cpu:.6f} {flops:.0f}", flush=True)


def time_latency(key, args, call):
    for _ in range(max(200, args.calls // 10)):  # warm-up
        call()
    clock = time.perf_counter_ns
    us = []
    for _ in range(args.calls):
        start = clock()
        call()
        us.append((clock() - start) * 1e-3)
    us.sort()
    p50 = us[int(0.50 * (len(us) - 1) + 0.5)]
    p99 = us[int(0.99 * (len(us) - 1) + 0.5)]
    print(f"{key:<14} p50 {p50:.1f} us, p99 {p99:.1f} us, max {us[-1]:.1f} us "
          f"({args.calls} calls)")
    print(f"RESULT {key} latency {p50:.3f} {p99:.3f} 0 0", flush=True)


# ---------------------------------------------------------------------------- SAC
class SacBaseline:
    """rlkit-style SAC update in the order Sac<float>::update uses (see sac.h)."""

    def __init__(self, adam_foreach):
        hidden = [300, 300, 300]
        self.policy = make_mlp([OBS + LATENT] + hidden + [2 * ACTION])
        self.q1 = make_mlp([OBS + LATENT + ACTION] + hidden + [1])
        self.q2 = make_mlp([OBS + LATENT + ACTION] + hidden + [1])
        self.target_q1 = copy.deepcopy(self.q1)
        self.target_q2 = copy.deepcopy(self.q2)
        for p in list(self.target_q1.parameters()) + list(self.target_q2.parameters()):
            p.requires_grad_(False)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.target_entropy = -float(ACTION)
        self.gamma, self.tau = 0.99, 5e-3
        kw = {"lr": 3e-4, "foreach": adam_foreach}
        self.policy_opt = torch.optim.Adam(self.policy.parameters(), **kw)
        self.q1_opt = torch.optim.Adam(self.q1.parameters(), **kw)
        self.q2_opt = torch.optim.Adam(self.q2.parameters(), **kw)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], **kw)
        self.q_params = list(self.q1.parameters()) + list(self.q2.parameters())
        self.target_params = (list(self.target_q1.parameters()) +
                              list(self.target_q2.parameters()))
        self.obs = torch.randn(BATCH, OBS)
        self.z = torch.rand(BATCH, LATENT) * 3.0
        self.action = torch.rand(BATCH, ACTION) * 2.0 - 1.0
        self.reward = torch.randn(BATCH, 1)
        self.next_obs = torch.randn(BATCH, OBS)
        self.next_z = self.z.clone()
        self.not_done = torch.ones(BATCH, 1)

    @staticmethod
    def head(out, eps):
        """Tanh-Gaussian sample and its log-density (stable log(1 - tanh(u)^2))."""
        mean = out[:, :ACTION]
        log_std = out[:, ACTION:].clamp(-20.0, 2.0)
        u = mean + log_std.exp() * eps
        a = torch.tanh(u)
        log_pi = (-0.5 * eps * eps - log_std - 0.5 * LOG_2PI
                  - 2.0 * (LOG_2 - u - F.softplus(-2.0 * u))).sum(1, keepdim=True)
        return a, log_pi

    def update(self):
        eps = torch.randn(BATCH, ACTION)
        next_eps = torch.randn(BATCH, ACTION)
        # 1-2. Sample from the policy, temperature step (log pi a constant there).
        sz = torch.cat([self.obs, self.z], 1)
        a, log_pi = self.head(self.policy(sz), eps)
        alpha_loss = -(self.log_alpha * (log_pi.detach() + self.target_entropy)).mean()
        self.alpha_opt.zero_grad()
        alpha_loss.backward()
        self.alpha_opt.step()
        alpha = self.log_alpha.detach().exp()
        # 3. Actor loss through the critics (their weight grads are computed and then
        #    discarded, as in rlkit and in ours).
        sza_new = torch.cat([sz, a], 1)
        q_new = torch.min(self.q1(sza_new), self.q2(sza_new))
        policy_loss = (alpha * log_pi - q_new).mean()
        self.policy_opt.zero_grad()
        policy_loss.backward()
        # 4. Critic targets with the target nets, no gradient; critic losses.
        with torch.no_grad():
            next_sz = torch.cat([self.next_obs, self.next_z], 1)
            next_a, next_log_pi = self.head(self.policy(next_sz), next_eps)
            next_sza = torch.cat([next_sz, next_a], 1)
            target_q = torch.min(self.target_q1(next_sza), self.target_q2(next_sza))
            y = self.reward + self.gamma * self.not_done * (target_q - alpha * next_log_pi)
        sza = torch.cat([self.obs, self.z, self.action], 1)
        q1_loss = 0.5 * (self.q1(sza) - y).pow(2).mean()
        q2_loss = 0.5 * (self.q2(sza) - y).pow(2).mean()
        self.q1_opt.zero_grad()
        self.q2_opt.zero_grad()
        (q1_loss + q2_loss).backward()
        # 5. Adam steps, 6. Polyak from the stepped critics.
        self.policy_opt.step()
        self.q1_opt.step()
        self.q2_opt.step()
        with torch.no_grad():
            torch._foreach_mul_(self.target_params, 1.0 - self.tau)
            torch._foreach_add_(self.target_params, self.q_params, alpha=self.tau)


def sac_flops(batch):
    pol = [OBS + LATENT, 300, 300, 300, 2 * ACTION]
    q = [OBS + LATENT + ACTION, 300, 300, 300, 1]
    return (2 * forward_flops(pol, batch) + backward_flops(pol, batch, False)
            + 6 * forward_flops(q, batch) + 2 * backward_flops(q, batch, True)
            + 2 * backward_flops(q, batch, False))


# ---------------------------------------------------------------------------- ELBO
def bench_mask(t, batch):
    """Same windows as learning_bench: every 8th one shorter, padded at the front."""
    mask = torch.ones(batch, t)
    for b in range(0, batch, 8):
        length = 1 + (b // 8) % t
        mask[b, :t - length] = 0.0
    return mask


class ElboBaseline:
    """CEMRL ELBO step: GMM encoder over the context, product of Gaussians, decoder."""

    def __init__(self, enc_width, dec_width, adam_foreach, t=10, k=2, d=1):
        self.t, self.k, self.d = t, k, d
        self.encoder = make_mlp([FEATURE] + [enc_width] * 3 + [k + 2 * k * d])
        dec_in = OBS + ACTION + d
        self.state_net = make_mlp([dec_in, dec_width, dec_width, OBS])
        self.reward_net = make_mlp([dec_in, dec_width, dec_width, 1])
        params = (list(self.encoder.parameters()) + list(self.state_net.parameters())
                  + list(self.reward_net.parameters()))
        self.opt = torch.optim.Adam(params, lr=3e-4, foreach=adam_foreach)
        self.alpha_kl = self.beta_kl = 1e-2
        self.floor = 1e-7
        self.prior_mean = torch.arange(k, dtype=torch.float32).repeat_interleave(d)  # mu_k = k
        self.prior_var = 0.5 ** 2
        mask = bench_mask(t, BATCH)
        self.mask = mask.unsqueeze(2)             # B x T x 1
        self.count = mask.sum(1, keepdim=True)    # B x 1
        # Row b*T + n = entry n of window b (the same order as ours' columns).
        self.contexts = torch.randn(BATCH * t, FEATURE) * self.mask.reshape(BATCH * t, 1)
        self.targets = torch.randn(BATCH, FEATURE)

    def step(self):
        k, d, t = self.k, self.d, self.t
        self.opt.zero_grad()
        eps = torch.randn(BATCH, k * d)
        out = self.encoder(self.contexts).view(BATCH, t, -1)
        p = torch.softmax(out[..., :k], -1)
        factor_mu = out[..., k:k + k * d]
        factor_var = F.softplus(out[..., k + k * d:]) + self.floor
        q = (p * self.mask).sum(1) / self.count                 # B x K
        precision = self.mask / factor_var                       # padding: zero precision
        var = 1.0 / precision.sum(1)                             # B x KD
        mu = var * (precision * factor_mu).sum(1)
        z = mu + var.sqrt() * eps                                # reparameterised, per class
        # Decode every target once per class: row k*B + b.
        tg = self.targets
        z_rows = z.view(BATCH, k, d).transpose(0, 1).reshape(k * BATCH, d)
        dec_in = torch.cat([tg[:, :OBS + ACTION].repeat(k, 1), z_rows], 1)
        s_hat = self.state_net(dec_in)
        r_hat = self.reward_net(dec_in)
        s_next = tg[:, OBS + ACTION + 1:].repeat(k, 1)
        r = tg[:, OBS + ACTION:OBS + ACTION + 1].repeat(k, 1)
        l_state = 0.5 * (s_hat - s_next).pow(2).sum(1).view(k, BATCH).t()
        l_reward = 0.5 * (r_hat - r).pow(2).sum(1).view(k, BATCH).t()
        ratio = var / self.prior_var
        kl_z = 0.5 * (ratio + (mu - self.prior_mean).pow(2) / self.prior_var - 1.0
                      - torch.log(ratio))
        kl_z = kl_z.view(BATCH, k, d).sum(2)
        kl_y = (q * torch.log(q)).sum(1) + math.log(k)
        per_class = l_state + l_reward + self.alpha_kl * kl_z
        loss = ((q * per_class).sum(1) + self.beta_kl * kl_y).mean()
        loss.backward()
        self.opt.step()


def elbo_flops(enc_width, dec_width, batch, t=10, k=2, d=1):
    enc = [FEATURE] + [enc_width] * 3 + [k + 2 * k * d]
    dec_s = [OBS + ACTION + d, dec_width, dec_width, OBS]
    dec_r = [OBS + ACTION + d, dec_width, dec_width, 1]
    return (forward_flops(enc, t * batch) + backward_flops(enc, t * batch, False)
            + forward_flops(dec_s, k * batch) + backward_flops(dec_s, k * batch, True)
            + forward_flops(dec_r, k * batch) + backward_flops(dec_r, k * batch, True))


# ---------------------------------------------------------------------------- ticks
class BeliefBaseline:
    """One belief tick: a new transition into the window, normalise, encode, fuse, pick z.

    incremental: encode only the new transition and keep the window's hidden features
    (what TaskInference does); else encode every transition of the window at every tick.
    """

    POOL = 64

    def __init__(self, t, incremental, k=1, d=1):
        self.k, self.d = k, d
        self.incremental = incremental
        self.encoder = make_mlp([FEATURE, 200, 200, 200, k + 2 * k * d])
        self.hidden, self.head = self.encoder[:-1], self.encoder[-1]
        self.mean = torch.randn(FEATURE)
        self.std = torch.rand(FEATURE) * 1.5 + 0.5
        self.pool = torch.randn(self.POOL, FEATURE)  # a new transition every tick
        self.i = 0
        self.window = torch.randn(t, FEATURE)
        self.mask = torch.ones(t, 1)
        self.count = self.mask.sum()
        with torch.no_grad():
            self.features = self.hidden((self.window - self.mean) / self.std)

    def tick(self):
        k, d = self.k, self.d
        new = self.pool[self.i % self.POOL].unsqueeze(0)
        self.i += 1
        with torch.no_grad():
            if self.incremental:
                h = self.hidden((new - self.mean) / self.std)
                self.features = torch.cat([self.features[1:], h])
                out = self.head(self.features)
            else:
                self.window = torch.cat([self.window[1:], new])
                out = self.encoder((self.window - self.mean) / self.std * self.mask)
            p = torch.softmax(out[:, :k], -1)
            factor_var = F.softplus(out[:, k + k * d:]) + 1e-7
            q = (p * self.mask).sum(0) / self.count
            precision = self.mask / factor_var
            var = 1.0 / precision.sum(0)
            mu = var * (precision * out[:, k:k + k * d]).sum(0)
            best = int(q.argmax())
            return mu[best * d:(best + 1) * d], var[best * d:(best + 1) * d]


class PolicyBaseline:
    def __init__(self):
        self.policy = make_mlp([OBS + LATENT, 300, 300, 300, 2 * ACTION])
        self.obs_z = torch.randn(1, OBS + LATENT)

    def act(self):
        with torch.no_grad():
            return torch.tanh(self.policy(self.obs_z)[:, :ACTION])


# ---------------------------------------------------------------------------- main
def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1, help="torch.set_num_threads")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--calls", type=int, default=20000)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--adam-foreach", choices=["on", "off"], default="off",
                        help="torch.optim.Adam(foreach=...)")
    parser.add_argument("--only", default="", help="comma-separated keys to run")
    args = parser.parse_args()
    args.step_scale = 1.0
    if args.quick:
        args.rounds, args.calls, args.step_scale = 3, 2000, 0.25
    torch.set_num_threads(args.threads)
    torch.set_flush_denormal(True)
    adam_foreach = args.adam_foreach == "on"
    print(f"pytorch {torch.__version__}, python {sys.executable}, float32, "
          f"torch.set_num_threads({args.threads}), Adam(foreach={adam_foreach})")
    for var in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS",
                "OMP_NUM_THREADS", "OMP_WAIT_POLICY", "MALLOC_MMAP_THRESHOLD_",
                "MALLOC_TRIM_THRESHOLD_"):
        print(f"  env {var}={os.environ.get(var, '<unset>')}")
    print(torch.__config__.parallel_info().rstrip())
    try:
        with open("/proc/self/maps") as maps:
            blas = sorted({line.split()[-1] for line in maps if "blas" in line.lower()})
        print("  BLAS libraries mapped: " + (", ".join(blas) or "<none>"))
    except OSError:
        pass
    sys.stdout.flush()

    only = set(filter(None, args.only.split(",")))

    def wanted(key):
        return not only or key in only

    torch.manual_seed(0)
    if wanted("sac_update"):
        sac = SacBaseline(adam_foreach)
        time_step("sac_update", args, 20, sac_flops(BATCH), sac.update)
    if wanted("elbo_200"):
        elbo = ElboBaseline(200, 200, adam_foreach)
        time_step("elbo_200", args, 20, elbo_flops(200, 200, BATCH), elbo.step)
    if wanted("elbo_470"):
        elbo = ElboBaseline(470, 270, adam_foreach)
        time_step("elbo_470", args, 8, elbo_flops(470, 270, BATCH), elbo.step)
    if wanted("belief_t10"):
        time_latency("belief_t10", args, BeliefBaseline(10, True).tick)
    if wanted("belief_t32"):
        time_latency("belief_t32", args, BeliefBaseline(32, True).tick)
    if wanted("belief_t32_whole"):
        time_latency("belief_t32_whole", args, BeliefBaseline(32, False).tick)
    if wanted("policy_act"):
        time_latency("policy_act", args, PolicyBaseline().act)


if __name__ == "__main__":
    main()
