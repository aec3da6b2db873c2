#!/usr/bin/env python3
"""Plots of gimbal-tune (docs/tuning.md).

    plot_tune.py identify IDENTIFY_JSON OUT_DIR

writes, per tuning run i of the JSON (axis A):
    bode_A_i.png       the measured plant (magnitude, phase) with the fitted model over it,
                       and the measured loop's sensitivity S and complementary sensitivity T
    coherence_A_i.png  the plant's and the input's coherence against the excitation
Arguments are paths given as they are (no shell). Exits 2 on a missing or malformed file.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def series(values):
    return [float("nan") if v is None else v for v in values]


def plot_run(run, index, out_dir):
    axis = run["axis"]
    f = run["frequency_hz"]
    fig, (mag, ph, sens) = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    mag.semilogx(f, series(run["plant"]["magnitude_db"]), label="measured G = S_yr / S_ur")
    mag.semilogx(f, series(run["model"]["magnitude_db"]), "--", label="fit")
    mag.set_ylabel("|G| [dB rad/s per N m]")
    fit = run["fit"]
    res = ", ".join(f"{r['frequency_hz']:.1f} Hz" for r in fit["resonances"]) or "none"
    mag.set_title(f"{axis}: J {fit['inertia_kg_m2']:.4g} kg m^2, resonances {res}")
    mag.legend()
    mag.grid(True, which="both", alpha=0.3)
    ph.semilogx(f, series(run["plant"]["phase_deg"]), label="measured")
    ph.semilogx(f, series(run["model"]["phase_deg"]), "--", label="fit")
    ph.set_ylabel("phase [deg]")
    ph.grid(True, which="both", alpha=0.3)
    sens.semilogx(f, series(run["sensitivity_db"]), label="S (measured)")
    sens.semilogx(f, series(run["complementary_sensitivity_db"]), label="T = 1 - S")
    m = run["margins"]
    gm = f"{m['gain_margin_db']:.1f} dB" if m["gain_margin_found"] else "none"
    pm = f"{m['phase_margin_deg']:.1f} deg" if m["phase_margin_found"] else "none"
    sens.set_title(f"measured loop: gain margin {gm}, phase margin {pm}")
    sens.set_ylabel("[dB]")
    sens.set_xlabel("frequency [Hz]")
    sens.legend()
    sens.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, f"bode_{axis}_{index}.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4))
    ax.semilogx(f, run["plant_coherence"], label="y against r (plant)")
    ax.semilogx(f, run["input_coherence"], label="u against r (input)")
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("coherence")
    ax.set_title(f"{axis}: coherence ({run['segments']} Welch segments)")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, f"coherence_{axis}_{index}.png"), dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 4 or argv[1] != "identify":
        print(__doc__, file=sys.stderr)
        return 2
    try:
        with open(argv[2], encoding="utf-8") as fh:
            doc = json.load(fh)
        runs = doc["runs"]
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_tune.py: {argv[2]}: {e}", file=sys.stderr)
        return 2
    for i, run in enumerate(runs):
        plot_run(run, i, argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
