#!/usr/bin/env python3
"""A one-axis toy of the consumer gyro scale-factor drift (docs/estimators.md, "What the consumer
scale-factor excess is").

Usage: scale_factor_toy.py [--seed N] [--regressor measured|noise-free|highpass] [--tau-hp S]
                           [--hours H] [--wave]

One tilt axis at rest (or rolling, --wave: 0.02 rad/s amplitude, 8 s period). The gyro reads
r = (1 + K)(w + b + n), white noise n of density 2.9e-4 rad/sqrt(s) (the consumer grade), a
turn-on bias b of 9.7e-4 rad/s random-walking at 1.6e-6 rad/s/sqrt(s), K = 0. The tilt leaks
gravity into a horizontal velocity (v' = g phi, accelerometer noise 4.2e-3 m/s/sqrt(s)), and a
GNSS velocity of sigma 0.05 m/s is measured at 1 Hz. An EKF estimates [phi, v, K, b] with the
prior sigma of K 3e-3, as seanav's filter does with the gyro_scale block.

The column of F that maps K into the tilt is the regressor. With the measured rate r (what an
INS has, and what seanav's filter and batch use) K drifts upwards steadily while its sigma stays at
its prior; with the noise-free w + b (which no INS has) it does not. `highpass` takes the
filter's bias estimate plus the measured rate high-passed with time constant --tau-hp (first
order): less of the noise the tilt integrates, at the price of the slow rates (a turn's) that
observe a scale factor too. Prints K and its sigma every 900 s. Needs Debian's python3-numpy. About 15 s per simulated 2 h.
"""
import argparse

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--regressor", choices=["measured", "noise-free", "highpass"], default="measured")
    ap.add_argument("--tau-hp", type=float, default=3.0, help="s, for --regressor highpass")
    ap.add_argument("--hours", type=float, default=2.0)
    ap.add_argument("--wave", action="store_true", help="roll at 0.02 rad/s, 8 s period")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    dt, g = 0.01, 9.81
    sn, sa, srw, sk, sb0, sv = 2.9e-4, 4.2e-3, 1.6e-6, 3e-3, 9.7e-4, 0.05
    k_true, b_true = 0.0, rng.normal() * sb0
    phi_t, v_t = 0.0, 0.0
    hp, r_prev = 0.0, None  # the high-passed rate (highpass)
    x = np.zeros(4)  # phi (rad), v (m/s), K, b (rad/s)
    P = np.diag([1e-4, 0.01, sk**2, sb0**2])
    Q = np.diag([sn**2 * dt, sa**2 * dt, 0.0, srw**2 * dt])
    H = np.array([[0.0, 1.0, 0.0, 0.0]])
    n = int(a.hours * 3600.0 / dt)
    print(f"regressor {a.regressor}, seed {a.seed}, {'rolling' if a.wave else 'at rest'}")
    for k in range(1, n + 1):
        t = k * dt
        w = 0.02 * np.sin(2.0 * np.pi * t / 8.0) if a.wave else 0.0
        r = (1.0 + k_true) * (w + b_true + rng.normal() * sn / np.sqrt(dt))
        v_t += g * phi_t * dt + rng.normal() * sa * np.sqrt(dt)
        phi_t += w * dt
        b_true += rng.normal() * srw * np.sqrt(dt)
        phi, v, kk, b = x
        if r_prev is not None:
            hp = a.tau_hp / (a.tau_hp + dt) * (hp + r - r_prev)
        r_prev = r
        if a.regressor == "measured":
            reg = r / (1.0 + kk) ** 2
        elif a.regressor == "highpass":
            reg = b + hp
        else:
            reg = w + b_true
        F = np.array([[1.0, 0.0, -reg * dt, -dt], [g * dt, 1.0, 0.0, 0.0],
                      [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
        x = np.array([phi + (r / (1.0 + kk) - b) * dt, v + g * phi * dt, kk, b])
        P = F @ P @ F.T + Q
        if k % 100 == 0:  # 1 Hz
            S = (H @ P @ H.T)[0, 0] + sv**2
            gain = (P @ H.T)[:, 0] / S
            x = x + gain * (v_t + rng.normal() * sv - x[1])
            P = (np.eye(4) - np.outer(gain, H[0])) @ P
        if k % 90000 == 0:
            print(f"t {t:6.0f} s  K {x[2]:+.3e}  sigma {np.sqrt(P[2, 2]):.2e}")


if __name__ == "__main__":
    main()
