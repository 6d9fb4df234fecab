"""One point of the paper's Fig. 3 from Python: the exponent alpha of the
velocity distribution f(v_x) = f0 exp(-B |v_x|^alpha) of the N = 1089 gas at
r = 0.9, driven with delta = 1 (the `fig3` preset).

Eight runs, each under the paper's protocol with the figures' settings: the
mean-field relaxation rate lambda sets the run (t_end = 25 / lambda,
transient 5 / lambda), and a run whose window fails its stationarity test
(transient by MSER-5, drift within its error, at least 50 integrated
autocorrelation times) extends itself, up to t_max. Only steady runs count;
alpha is their mean, with the standard error over runs.

    python python/examples/fig3_alpha.py        # about 30 s on one core
"""

import math
import sys
import time

import granular_gas as gg

RUNS = 8
started = time.monotonic()
probe = gg.Simulation(preset="fig3")
# Eq. (3) linearised about T_mf: lambda = (3/2 - delta) G_r A sqrt(T_mf) = H_dr / 2 at delta = 1
rate = probe.params["h_dr"] / 2.0
t_end = min(max(25.0 / rate, 2.0), 200.0)
alphas = []
for seed in range(1, RUNS + 1):
    report = gg.run(preset="fig3", seed=seed, t_end=t_end, transient=5.0 / rate, t_max=10 * t_end)
    evidence = report["steady_state"]
    steady = evidence["stationary"]
    print(
        f"seed {seed}: t_end {report['t_end']:6.1f} s, transient {evidence['transient_s']:5.1f} s, "
        f"drift z {evidence['drift_z']:+.2f}, {evidence['window_taus']:5.0f} tau_int, "
        f"{'steady' if steady else 'NOT steady'}; T/T_mf {report['t_ratio'] or float('nan'):.3f}, "
        f"alpha {report['alpha']['alpha']:.3f}"
    )
    if steady:
        alphas.append(report["alpha"]["alpha"])

k = len(alphas)
if k < 2:
    sys.exit(f"only {k} of {RUNS} runs steady: no alpha")
mean = sum(alphas) / k
error = math.sqrt(sum((a - mean) ** 2 for a in alphas) / (k - 1) / k)
print(f"alpha = {mean:.3f} +- {error:.3f} ({k} of {RUNS} runs steady, "
      f"{time.monotonic() - started:.0f} s)")
print("the paper: alpha = 1.05(9); granular-gas figures (8 runs pooled): 1.24(1)")
