#!/usr/bin/python3
"""Plots of a gimbal-sim run: the paper's Figs. 4, 5 and 6, and the sight-line jitter.

Usage: /usr/bin/python3 tools/plot/plot_sim.py OUT_DIR
Reads OUT_DIR/series_filter_off.csv and/or OUT_DIR/series_filter_on.csv (written by gimbal-sim)
and writes fig4_drift_filter_off.png, fig5_drift_filter_on.png, fig6_bias_estimates.png and
jitter.png next to them. Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_series(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def drift_figure(s, title, path):
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(s["t_s"], s["drift_az_deg"], label="azimuth")
    ax[0].plot(s["t_s"], s["drift_el_deg"], label="elevation")
    ax[0].set_ylabel("sight-line drift [deg]")
    ax[0].legend()
    ax[0].grid(True)
    ax[0].set_title(title)
    ax[1].plot(s["t_s"], s["psi_m_deg"], label="psi_m (azimuth joint)")
    ax[1].plot(s["t_s"], s["theta_m_deg"], label="theta_m (elevation joint)")
    ax[1].set_ylabel("joint angle [deg]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend()
    ax[1].grid(True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def bias_figure(s, path):
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for i, (axis, name) in enumerate((("y", "pitch gyro q_m"), ("z", "yaw gyro r_m"))):
        t = s["t_s"]
        est = s[f"bias_est_{axis}_deg_h"]
        sig = s[f"bias_sigma_{axis}_deg_h"]
        ax[i].plot(t, s[f"bias_true_{axis}_deg_h"], "k", label="true bias")
        ax[i].plot(t, est, label="estimate")
        ax[i].fill_between(t, [e - 3 * g for e, g in zip(est, sig)],
                           [e + 3 * g for e, g in zip(est, sig)], alpha=0.25, label="estimate ± 3σ")
        ax[i].set_ylabel(f"{name} bias [deg/h]")
        ax[i].grid(True)
        ax[i].legend(loc="lower right")
    ax[0].set_title("Gyro-bias estimation with base disturbance (cf. paper Fig. 6)")
    ax[1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def jitter_figure(s, path):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(s["t_s"], s["jitter_az_urad"], lw=0.6, label="azimuth")
    ax.plot(s["t_s"], s["jitter_el_urad"], lw=0.6, label="elevation")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("high-passed sight line [µrad]")
    ax.set_title("Sight-line jitter (decimated samples of the high-passed inertial angle)")
    ax.grid(True)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    out = sys.argv[1]
    written = []
    off = os.path.join(out, "series_filter_off.csv")
    on = os.path.join(out, "series_filter_on.csv")
    if os.path.exists(off):
        drift_figure(read_series(off), "Closed-loop control without gyro-bias estimation (cf. paper Fig. 4)",
                     os.path.join(out, "fig4_drift_filter_off.png"))
        written.append("fig4_drift_filter_off.png")
    if os.path.exists(on):
        s = read_series(on)
        drift_figure(s, "Closed-loop control with gyro-bias estimation (cf. paper Fig. 5)",
                     os.path.join(out, "fig5_drift_filter_on.png"))
        bias_figure(s, os.path.join(out, "fig6_bias_estimates.png"))
        jitter_figure(s, os.path.join(out, "jitter.png"))
        written += ["fig5_drift_filter_on.png", "fig6_bias_estimates.png", "jitter.png"]
    if not written:
        raise SystemExit(f"{out}: no series_filter_on.csv or series_filter_off.csv")
    print("plots: " + ", ".join(os.path.join(out, w) for w in written))


if __name__ == "__main__":
    main()
