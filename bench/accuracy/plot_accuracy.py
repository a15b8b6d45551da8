#!/usr/bin/python3
"""Plots and order fits of the accuracy study (bench/accuracy/rods_accuracy, docs/accuracy.md).

usage: /usr/bin/python3 bench/accuracy/plot_accuracy.py [RESULTS_DIR] [IMG_DIR]
Reads RESULTS_DIR/accuracy_{a,a_scan,b,c}.csv (default bench/results), writes
IMG_DIR/accuracy_*.png (default docs/img) and RESULTS_DIR/accuracy_orders.csv, and prints the
fitted orders, stability limits and cost summaries as markdown.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RES = sys.argv[1] if len(sys.argv) > 1 else "bench/results"
IMG = sys.argv[2] if len(sys.argv) > 2 else "docs/img"
os.makedirs(IMG, exist_ok=True)
METHODS = ["gear16", "gear20", "verlet"]
LABEL = {"gear16": "Gear-5, c0 = 3/16", "gear20": "Gear-5, c0 = 3/20", "verlet": "velocity Verlet"}
STYLE = {"gear16": ("tab:blue", "o"), "gear20": ("tab:orange", "s"), "verlet": ("tab:green", "^")}
ASYMPTOTIC_DT = 4e-5  # fit orders over dt <= this (>= 22 steps per impact contact)
FLOOR = 1e-11  # ignore errors at round-off level


def read(name):
    path = os.path.join(RES, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return list(csv.DictReader(f))


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def fit_order(dt, err, dt_max=ASYMPTOTIC_DT):
    dt, err = np.asarray(dt), np.asarray(err)
    m = (dt <= dt_max * 1.0001) & np.isfinite(err) & (err > FLOOR)
    if m.sum() < 3:
        return float("nan"), int(m.sum())
    return float(np.polyfit(np.log(dt[m]), np.log(err[m]), 1)[0]), int(m.sum())


orders = []  # (problem, quantity, integrator, order, points)


def panel(ax, rows, xkey, ykey, title, xlabel, fit=True, problem="", logx=True):
    for meth in METHODS:
        r = [q for q in rows if q["integrator"] == meth]
        x = np.array([num(q[xkey]) for q in r])
        y = np.array([num(q[ykey]) for q in r])
        c, mk = STYLE[meth]
        lab = LABEL[meth]
        if fit:
            p, n = fit_order([num(q["dt"]) for q in r], y)
            orders.append((problem, ykey, meth, p, n))
            lab += f" (slope {p:.2f})" if math.isfinite(p) else ""
        ax.loglog(x, np.where(y > 0, y, np.nan), marker=mk, color=c, label=lab) if logx else ax.semilogy(x, y, marker=mk, color=c, label=lab)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel(xlabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)


def guide(ax, x0, y0, p, label):
    xs = np.array([x0 / 8, x0])
    ax.loglog(xs, y0 * (xs / x0) ** p, "k:", lw=1)
    ax.text(xs[0], y0 * (xs[0] / x0) ** p, label, fontsize=7)


# ---- (a) impact -------------------------------------------------------------------------------
a = read("accuracy_a.csv")
if a:
    for case in ["undamped", "damped"]:
        rows = [q for q in a if q["case"] == case]
        fig, axs = plt.subplots(2, 3, figsize=(14, 8))
        for j, (k, name) in enumerate([("err_tc", "contact time"), ("err_dmax", "max overlap"), ("err_e", "restitution")]):
            panel(axs[0, j], rows, "dt", k, f"({case}) relative error of {name}", "dt [s]", problem="a_" + case)
            guide(axs[0, j], 4e-5, 1e-4, 2, "dt^2")
            guide(axs[0, j], 4e-5, 3e-4, 1, "dt")
            panel(axs[1, j], rows, "wall_seconds_per_sim_second", k, f"({case}) {name}: error vs cost",
                  "wall seconds per simulated second (1 rod)", fit=False)
        fig.tight_layout()
        fig.savefig(os.path.join(IMG, f"accuracy_a_{case}.png"), dpi=90)
        plt.close(fig)

scan = read("accuracy_a_scan.csv")
limits = {}
if scan:
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
    for meth in METHODS:
        r = [q for q in scan if q["integrator"] == meth]
        x = np.array([num(q["dt_over_sqrt_m_keff"]) for q in r])
        gu = np.array([num(q["resting_growth_undamped"]) for q in r])
        gd = np.array([num(q["resting_growth_damped"]) for q in r])
        c, mk = STYLE[meth]
        ax[0].loglog(x, np.where(np.isfinite(gu), gu, 1e6), marker=mk, color=c, label=LABEL[meth] + " undamped")
        ax[0].loglog(x, np.where(np.isfinite(gd), np.maximum(gd, 1e-12), 1e6), marker=mk, color=c, ls="--",
                     mfc="none", label=LABEL[meth] + " damped")
        ei = np.array([max(num(q["impact_err_tc"]), num(q["impact_err_dmax"]), num(q["impact_err_e"])) for q in r])
        ax[1].loglog(x, np.where(np.isfinite(ei), ei, 1e3), marker=mk, color=c, label=LABEL[meth])
        order = np.argsort(x)  # ascending dt: the limit is the last point before the first failure
        lim = {}
        for key, g, tol in [("undamped", gu, 1.05), ("damped", gd, 1.0)]:
            last = float("nan")
            for i in order:
                if np.isfinite(g[i]) and g[i] < tol:
                    last = x[i]
                else:
                    break
            lim[key] = last
        for key, tol in [("impact_1pc", 0.01), ("impact_10pc", 0.1)]:
            last = float("nan")
            for i in order:
                if np.isfinite(ei[i]) and ei[i] < tol:
                    last = x[i]
                else:
                    break
            lim[key] = last
        limits[meth] = lim
    ax[0].set_title("resting Hertz contact (k_eff of the impact peak): amplitude growth over 400 periods\n"
                    "(1e6 = blew up)", fontsize=9)
    ax[0].set_xlabel("dt / sqrt(m / k_eff)")
    ax[0].axhline(1.0, color="k", lw=0.5)
    ax[1].set_title("single impact: largest relative error of t_c, delta_max, e (1e3 = failed)", fontsize=9)
    ax[1].set_xlabel("dt / sqrt(m / k_eff)")
    for q in ax:
        q.grid(True, which="both", alpha=0.3)
        q.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(IMG, "accuracy_a_stability.png"), dpi=90)
    plt.close(fig)

# ---- (b) rocking rod --------------------------------------------------------------------------
b = read("accuracy_b.csv")
if b:
    fig, axs = plt.subplots(1, 4, figsize=(18, 4.2))
    for j, t in enumerate(["0.04", "0.16", "0.64", "1.28"]):
        panel(axs[j], b, "dt", f"err_pos_{t}", f"(b) position error at t = {t} s [w]", "dt [s]", problem="b")
        if j == 0:
            guide(axs[j], 4e-5, 2e-3, 1, "dt")
    fig.tight_layout()
    fig.savefig(os.path.join(IMG, "accuracy_b.png"), dpi=90)
    plt.close(fig)
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    panel(axs[0], b, "dt", "err_theta_0.04", "(b) angle error at t = 0.04 s [rad]", "dt [s]", problem="b")
    panel(axs[1], b, "wall_seconds_per_sim_second", "err_pos_0.04", "(b) position error at 0.04 s vs cost",
          "wall seconds per simulated second (1 rod)", fit=False)
    fig.tight_layout()
    fig.savefig(os.path.join(IMG, "accuracy_b_cost.png"), dpi=90)
    plt.close(fig)

# ---- (c) pile ---------------------------------------------------------------------------------
c = read("accuracy_c.csv")
csum = []
if c:
    rows = [q for q in c if q["integrator"] in METHODS]
    refs = [q for q in c if q["integrator"].startswith("ref")]
    ref_phi = np.array([num(q["phi"]) for q in refs])
    # Mean over seeds per (integrator, dt).
    agg = {}
    for q in rows:
        agg.setdefault((q["integrator"], num(q["dt"])), []).append(q)
    keys = ["rms_pos_0.1", "rms_pos_0.2", "rms_pos_0.4", "rms_pos_0.8", "err_phi", "err_height", "err_coordination",
            "wall_seconds_per_sim_second", "phi", "max_overlap"]
    mean_rows = []
    for (meth, dt), qs in sorted(agg.items()):
        d = {"integrator": meth, "dt": dt, "ok": all(q["ok"] == "1" for q in qs), "n": len(qs)}
        for k in keys:
            v = np.array([num(q[k]) for q in qs])
            d[k] = float(np.mean(v)) if d["ok"] else float("nan")
        d["phi_mean_err"] = abs(d["phi"] - float(np.mean(ref_phi))) if d["ok"] else float("nan")
        mean_rows.append(d)
        csum.append(d)
    fig, axs = plt.subplots(1, 4, figsize=(19, 4.2))
    for j, t in enumerate(["0.1", "0.2", "0.4", "0.8"]):
        panel(axs[j], mean_rows, "dt", f"rms_pos_{t}", f"(c) RMS position error at t = {t} s [w]", "dt [s]",
              problem="c")
    fig.tight_layout()
    fig.savefig(os.path.join(IMG, "accuracy_c_positions.png"), dpi=90)
    plt.close(fig)
    fig, axs = plt.subplots(1, 4, figsize=(19, 4.2))
    panel(axs[0], mean_rows, "dt", "err_phi", "(c) |phi - phi_ref| (same seed, mean over seeds)", "dt [s]", problem="c")
    sd = float(np.std(ref_phi, ddof=1)) if len(ref_phi) > 1 else float("nan")
    if math.isfinite(sd):
        axs[0].axhline(sd, color="k", ls="--", lw=0.8)
        axs[0].text(axs[0].get_xlim()[0], sd, " seed-to-seed sd of phi_ref", fontsize=7)
    panel(axs[1], mean_rows, "dt", "err_height", "(c) |<y> - <y>_ref| [w]", "dt [s]", problem="c")
    panel(axs[2], mean_rows, "dt", "err_coordination", "(c) |Z - Z_ref|", "dt [s]", problem="c")
    panel(axs[3], mean_rows, "wall_seconds_per_sim_second", "err_phi", "(c) |phi - phi_ref| vs cost",
          "wall seconds per simulated second (150 rods)", fit=False)
    fig.tight_layout()
    fig.savefig(os.path.join(IMG, "accuracy_c_ensemble.png"), dpi=90)
    plt.close(fig)

# ---- summaries --------------------------------------------------------------------------------
with open(os.path.join(RES, "accuracy_orders.csv"), "w") as f:
    f.write("problem,quantity,integrator,observed_order,points\n")
    for o in orders:
        f.write(f"{o[0]},{o[1]},{o[2]},{o[3]:.3f},{o[4]}\n")
print(f"## observed orders (slope of log error vs log dt over dt <= {ASYMPTOTIC_DT:g}, errors > {FLOOR:g})")
print("| problem | quantity | " + " | ".join(METHODS) + " |")
print("|---|---|" + "---|" * len(METHODS))
seen = {}
for o in orders:
    seen.setdefault((o[0], o[1]), {})[o[2]] = o[3]
for (p, q), v in seen.items():
    print(f"| {p} | {q} | " + " | ".join(f"{v.get(m, float('nan')):.2f}" for m in METHODS) + " |")
if limits:
    print("\n## stability / breakdown, dt / sqrt(m/k_eff)")
    print("| integrator | resting undamped (growth<1.05) | resting damped (decays) | impact err<1% | impact err<10% |")
    print("|---|---|---|---|---|")
    for m in METHODS:
        L = limits[m]
        print(f"| {m} | {L['undamped']:.3f} | {L['damped']:.3f} | {L['impact_1pc']:.3f} | {L['impact_10pc']:.3f} |")
if csum:
    print("\n## (c) per integrator and dt (mean over seeds)")
    print("| integrator | dt | ok | rms_pos_0.1 | rms_pos_0.8 | phi | err_phi | err_height | err_Z | max_overlap | wall s/sim s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for d in csum:
        print(f"| {d['integrator']} | {d['dt']:.3g} | {int(d['ok'])} | {d['rms_pos_0.1']:.2e} | {d['rms_pos_0.8']:.2e} | "
              f"{d['phi']:.4f} | {d['err_phi']:.2e} | {d['err_height']:.2e} | {d['err_coordination']:.2e} | "
              f"{d['max_overlap']:.2e} | {d['wall_seconds_per_sim_second']:.3g} |")
    print(f"\nreference phi per seed: {', '.join(f'{x:.5f}' for x in ref_phi)}")
