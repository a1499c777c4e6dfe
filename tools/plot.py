#!/usr/bin/python3
"""The paper's figures (and a few more) from one run: `aedem plot OUT/` calls this.

Usage: plot.py OUT/ [--only NAME ...]

Writes into OUT/figures/ (each figure only when the run holds its data):
  fig4_event_growth.png       growth of the largest AE event: particles involved and broken bonds vs time (Fig. 4)
  fig5_stress_strain_ae.png   stress-strain with the cumulative AE number (Fig. 5)
  fig6_force_chains.png       force chains in a central slab at the snapshot strains, and the breakage pattern (Fig. 6)
  fig7_ae_energy.png          AE energy rate and cumulative AE energy vs strain (Fig. 7)
  fig8_frequency_magnitude.png  cumulative frequency-magnitude with the least-squares and maximum-likelihood fits (Fig. 8)
  b_value_series.png          b (maximum likelihood) over sliding windows of events vs strain
  energy_budget.png           platen work, stored and kinetic energy, the losses and the balance residual
  fig9_sensors.png            kinetic energy of five virtual sensors with their picks and the AE events, and the
                              detection rate against the number of sensors (Fig. 9; runs with sensors.count > 0)
  moment_tensors.png          Mw against the energy magnitudes, the source types, the frequency-Mw distribution
  location.png                sources located from the sensors' picks against their true positions; the calibration shots
A laboratory catalogue's folder (OUT/analysis.h5 of `aedem analyze CATALOGUE.csv --out OUT`) gets
  fig8_frequency_magnitude.png, b_value_series.png (against time without a strain column) and
  ae_series.png (cumulative AE count and energy against time).
Python 3 from Debian (h5py, numpy, matplotlib); no display needed.
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def stress_of(f):
    return 0.5 * (f["observables/stress_top/value"][()] + f["observables/stress_bottom/value"][()])


def texts_cut_off(fig):
    """The texts a reader needs that would not lie wholly inside the saved image (the figure's tight bounding box,
    which bbox_inches="tight" saves): titles, axis labels (a colour bar's too), legend entries, texts placed on the
    figure or in an axes. Tick labels are matplotlib's own and left out."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = fig.get_tightbbox(renderer).transformed(fig.dpi_scale_trans)  # inches -> display pixels
    texts = list(fig.texts) + ([fig._suptitle] if fig._suptitle is not None else [])
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        texts += list(ax.texts) + [ax.title, ax._left_title, ax._right_title]
        if ax.axison:
            texts += [ax.xaxis.label, ax.yaxis.label]
        legend = ax.get_legend()
        if legend is not None and legend.get_visible():
            texts += list(legend.get_texts())
    cut = []
    for t in texts:
        if not t.get_visible() or not t.get_text().strip():
            continue
        e = t.get_window_extent(renderer)
        if e.x0 < box.x0 - 1 or e.x1 > box.x1 + 1 or e.y0 < box.y0 - 1 or e.y1 > box.y1 + 1:
            cut.append(t.get_text())
    return cut


def save(fig, out, name, written):
    path = os.path.join(out, name)
    # a figure whose label runs off is still drawn (better than none), and said to be wrong: the tests hold every
    # figure they draw to no such warning
    cut = texts_cut_off(fig)
    if cut:
        print(f"aedem plot: warning: {name}: text cut off: {cut}", file=sys.stderr)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    written.append(path)


def notice(out, name, title, message, written):
    """A figure whose data the run does not hold: the file exists and says why it is empty."""
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    ax.axis("off")
    ax.text(0.5, 0.5, message, ha="center", va="center", wrap=True)
    ax.set_title(title)
    save(fig, out, name, written)


def title_of(f):
    key = "parameters/case_file" if "parameters/case_file" in f else "parameters/catalogue"
    return os.path.splitext(os.path.basename(f[key][()].decode()))[0]


def fig5(f, out, written):
    strain = f["observables/strain/value"][()]
    stress = stress_of(f) / 1e6
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(strain, stress, "k-", lw=1.5, label="axial stress")
    ax.set_xlabel("axial strain")
    ax.set_ylabel("axial stress (MPa)")
    ax2 = ax.twinx()
    if "analysis/ae_series/strain" in f:
        ax2.plot(f["analysis/ae_series/strain"][()], f["analysis/ae_series/cumulative_count"][()], "r-", lw=1.2,
                 label="cumulative AE events")
    breaks_t = f["events/breaks/time"][()]
    if len(breaks_t):
        t = f["observables/strain/time"][()]
        ax2.plot(np.interp(np.sort(breaks_t), t, strain), np.arange(1, len(breaks_t) + 1), "b:", lw=1.0,
                 label="cumulative bond breaks")
    if "analysis/kaiser/strain_by_count" in f:
        k = float(f["analysis/kaiser/strain_by_count"][0])
        if k > 0:
            ax.axvline(k, color="grey", ls="--", lw=0.8)
            ax.text(k, ax.get_ylim()[1] * 0.02, f" AE onset {k:.4f}", color="grey", fontsize=8, va="bottom")
    ax2.set_ylabel("cumulative count")
    lines = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    labels = ax.get_legend_handles_labels()[1] + ax2.get_legend_handles_labels()[1]
    ax.legend(lines, labels, loc="upper left", fontsize=8)
    ax.set_title(f"{title_of(f)}: stress-strain and AE (paper Fig. 5)")
    save(fig, out, "fig5_stress_strain_ae.png", written)


def fig6(f, out, written):
    if "particles/specimen/position/value" not in f:
        notice(out, "fig6_force_chains.png", "force chains", "no snapshots (output.snapshot_strains = [])", written)
        return
    pos_all = f["particles/specimen/position/value"]
    strains = f["particles/specimen/strain/value"][()]
    if len(strains) == 0:
        asked = f["parameters/resolved_config"][()].decode() if "parameters/resolved_config" in f else ""
        wanted = next((line.split("=", 1)[1].strip(" []") for line in asked.splitlines()
                       if line.strip().startswith("snapshot_strains")), "")
        first = min((float(x) for x in wanted.split(",") if x.strip()), default=float("nan"))
        reached = f["observables/strain/value"][()]
        end = f"{reached.max():.5g}" if len(reached) else "0"
        notice(out, "fig6_force_chains.png", "force chains",
               f"no snapshot taken: the run's largest strain {end} stayed below\n"
               f"the first snapshot strain {first:g} (output.snapshot_strains)", written)
        return
    radius = f["particles/specimen/radius"][()]
    d = 2.0 * radius.mean()
    motion = f["particles/specimen/motion"][()]
    bonds = f["connectivity/bonds"][()]
    has_bonds = "bonds/normal_force/value" in f
    has_contacts = "contacts/pairs" in f
    counts = f["contacts/count"][()] if has_contacts else None
    offsets = np.concatenate([[0], np.cumsum(counts)]) if has_contacts else None
    shown = list(range(len(strains)))[:5]
    ncols = 3
    nrows = (len(shown) + 1 + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 4.4 * nrows), squeeze=False, layout="constrained")
    p0 = pos_all[0]
    yc = 0.5 * (p0[:, 1].min() + p0[:, 1].max())
    fmax = 0.0
    frames = []
    for k in shown:
        pos = pos_all[k]
        in_slab = np.abs(pos[:, 1] - yc) < 1.0 * d
        segs, force = [], []
        if has_bonds:
            fn = f["bonds/normal_force/value"][k]
            keep = (f["bonds/broken/value"][k] == 0) & in_slab[bonds[:, 0]] & in_slab[bonds[:, 1]]
            segs.append(np.stack([pos[bonds[keep, 0]][:, [0, 2]], pos[bonds[keep, 1]][:, [0, 2]]], axis=1))
            force.append(fn[keep])
        if has_contacts:
            a, b = int(offsets[k]), int(offsets[k + 1])
            pairs = f["contacts/pairs"][a:b]
            cf = f["contacts/normal_force"][a:b]
            keep = in_slab[pairs[:, 0]] & in_slab[pairs[:, 1]]
            segs.append(np.stack([pos[pairs[keep, 0]][:, [0, 2]], pos[pairs[keep, 1]][:, [0, 2]]], axis=1))
            force.append(cf[keep])
        segs = np.concatenate(segs) if segs else np.zeros((0, 2, 2))
        force = np.concatenate(force) if force else np.zeros(0)
        if len(force):
            fmax = max(fmax, np.abs(force).max())
        frames.append((k, pos, in_slab, segs, force))
    norm = matplotlib.colors.Normalize(vmin=-fmax, vmax=fmax) if fmax > 0 else None
    for ax, (k, pos, in_slab, segs, force) in zip(axes.flat, frames):
        damage = f["particles/specimen/damage/value"][k]
        free = in_slab & (motion == 0)
        broken = free & (damage > 0)
        intact = free & (damage == 0)
        ax.scatter(pos[intact, 0], pos[intact, 2], s=7, c="red", lw=0, label="intact particle")
        ax.scatter(pos[broken, 0], pos[broken, 2], s=7, c="blue", lw=0, label="particle with a broken bond")
        if len(force) and norm is not None:
            lc = LineCollection(segs, array=force, cmap="coolwarm", norm=norm,
                                linewidths=0.3 + 2.5 * np.abs(force) / fmax)
            ax.add_collection(lc)
        ax.set_aspect("equal")
        # the specimen's initial extent: fragments thrown out after failure leave the frame
        ax.set_xlim(p0[:, 0].min() - d, p0[:, 0].max() + d)
        ax.set_ylim(p0[:, 2].min() - d, p0[:, 2].max() + d)
        ax.set_title(f"strain {strains[k]:.4f}", fontsize=10)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
    if norm is not None:
        sm = matplotlib.cm.ScalarMappable(norm=norm, cmap="coolwarm")
        fig.colorbar(sm, ax=axes.ravel().tolist(), shrink=0.6,
                     label="normal force (N)\ncompression > 0 (bonds, contacts), tension < 0 (bonds)")
    ax = axes.flat[len(frames)]
    bx, bz, mode = f["events/breaks/x"][()], f["events/breaks/z"][()], f["events/breaks/mode"][()]
    ax.scatter(bx[mode == 0], bz[mode == 0], s=3, c="tab:orange", lw=0, label=f"tensile ({(mode == 0).sum()})")
    ax.scatter(bx[mode == 1], bz[mode == 1], s=3, c="tab:purple", lw=0, label=f"shear ({(mode == 1).sum()})")
    ax.set_aspect("equal")
    ax.set_xlim(axes.flat[0].get_xlim())
    ax.set_ylim(axes.flat[0].get_ylim())
    ax.set_title("every break (x-z projection)", fontsize=10)
    ax.set_xlabel("x (m)")
    ax.legend(fontsize=7, loc="upper right", markerscale=3)
    for extra in list(axes.flat)[len(frames) + 1:]:
        extra.axis("off")
    axes.flat[0].legend(fontsize=7, loc="lower left", markerscale=3)
    fig.suptitle(f"{title_of(f)}: force chains in the slab |y - y_c| < d (width and colour by force), paper Fig. 6",
                 fontsize=11)
    save(fig, out, "fig6_force_chains.png", written)


def fig7(f, out, written):
    if "analysis/ae_series/strain" not in f:
        notice(out, "fig7_ae_energy.png", "AE energy", "no AE analysis in results.h5", written)
        return
    s = f["analysis/ae_series/strain"][()]
    rate = f["analysis/ae_series/energy_rate"][()]
    cum = f["analysis/ae_series/cumulative_energy"][()]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(s, rate, "b-", lw=1.0, label="AE energy rate")
    ax.set_xlabel("axial strain")
    ax.set_ylabel("AE energy rate (J/s)")
    ax2 = ax.twinx()
    ax2.plot(s, cum, "r-", lw=1.5, label="cumulative AE energy")
    ax2.set_ylabel("cumulative AE energy (J)")
    lines = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    labels = ax.get_legend_handles_labels()[1] + ax2.get_legend_handles_labels()[1]
    ax.legend(lines, labels, loc="upper left", fontsize=8)
    ax.set_title(f"{title_of(f)}: released strain energy (paper Fig. 7)")
    save(fig, out, "fig7_ae_energy.png", written)


def fig8(f, out, written):
    g = "analysis/gutenberg_richter/"
    if g + "magnitude" not in f or len(f[g + "magnitude"]) == 0:
        notice(out, "fig8_frequency_magnitude.png", "frequency-magnitude", "no AE events", written)
        return
    m, n = f[g + "magnitude"][()], f[g + "cumulative_count"][()]
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    ax.semilogy(m, n, "ko", ms=4, label="cumulative count N(>= M)")
    b_lsq, a_lsq = float(f[g + "b_lsq"][0]), float(f[g + "a_lsq"][0])
    lo, hi = float(f[g + "b_lsq_from"][0]), float(f[g + "b_lsq_to"][0])
    if np.isfinite(float(f[g + "mc"][0])):
        ax.axvline(float(f[g + "mc"][0]), color="0.6", lw=0.8, ls=":", label=f"Mc = {float(f[g + 'mc'][0]):.2f}")
    if b_lsq > 0:
        mm = np.linspace(lo, hi, 20)
        ax.semilogy(mm, 10 ** (a_lsq - b_lsq * mm), "b-", lw=1.5, label=f"least squares b = {b_lsq:.2f}")
    b_mle, mc = float(f[g + "b_mle"][0]), float(f[g + "mc"][0])
    sigma = float(f[g + "b_mle_shi_bolt_sigma"][0])
    if b_mle > 0:
        # anchored at the observed count above Mc (the a value's binning convention aside)
        n_mc = float(f[g + "events_above_mc"][0])
        mm = np.linspace(mc, m.max(), 20)
        ax.semilogy(mm, n_mc * 10 ** (-b_mle * (mm - mc)), "r--", lw=1.5,
                    label=f"max. likelihood b = {b_mle:.2f} +- {sigma:.2f} (M >= Mc = {mc:.2f})")
    ax.set_xlabel("magnitude M = (2/3) log10 dE - 3.2 (dE in J)" if "parameters/case_file" in f
                  else f"magnitude (the catalogue's '{f['parameters/magnitude_source'][()].decode()}' column)")
    ax.set_ylabel("N")
    ax.legend(fontsize=8)
    ax.set_title(f"{title_of(f)}: frequency-magnitude" + (" (paper Fig. 8)" if "parameters/case_file" in f else ""))
    save(fig, out, "fig8_frequency_magnitude.png", written)


def fig4(f, out, written):
    g = "events/ae/growth/"
    if g + "event" not in f or len(f[g + "event"]) == 0:
        notice(out, "fig4_event_growth.png", "AE event growth", "no AE events (run the AE analysis first)", written)
        return
    counts = f["events/ae/break_count"][()]
    big = int(f["events/ae/id"][int(np.argmax(counts))])
    ev = f[g + "event"][()]
    sel = ev == big
    t = f[g + "time"][()][sel]
    t0 = t.min()
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    ax.step((t - t0) * 1e6, f[g + "particles"][()][sel], "b-", where="post", label="particles involved")
    ax.step((t - t0) * 1e6, f[g + "breaks"][()][sel], "r-", where="post", label="broken bonds")
    ax.set_xlabel("time since the event's first break (us)")
    ax.set_ylabel("count")
    ax.legend(fontsize=8)
    ax.set_title(f"growth of the largest AE event (id {big}, {counts.max()} breaks), paper Fig. 4")
    save(fig, out, "fig4_event_growth.png", written)


def b_series(f, out, written):
    g = "analysis/b_value_series/"
    if g + "b" not in f or len(f[g + "b"]) == 0:
        notice(out, "b_value_series.png", "b over sliding windows of events",
               "too few AE events above the magnitude of completeness for one window", written)
        return
    s, b, sig = f[g + "strain"][()], f[g + "b"][()], f[g + "sigma"][()]
    by_time = not np.all(np.isfinite(s))  # a catalogue without strain
    if by_time:
        s = f[g + "time"][()]
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    ax.errorbar(s, b, yerr=sig, fmt="o-", ms=3, lw=1.0, capsize=2)
    ax.set_xlabel("time (s, window median)" if by_time else "axial strain (window end)")
    ax.tick_params(axis="x", labelrotation=30)
    ax.set_ylabel("b (maximum likelihood)")
    ax.set_title(f"{title_of(f)}: b over sliding windows of events")
    save(fig, out, "b_value_series.png", written)


def fig9(f, out, written):
    g = "sensors/"
    if g + "kinetic_energy/value" not in f:
        notice(out, "fig9_sensors.png", "virtual sensors", "the run recorded no sensors (sensors.count = 0)", written)
        return
    t = f[g + "kinetic_energy/time"][()]
    ke = f[g + "kinetic_energy/value"][()]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.4), gridspec_kw={"width_ratios": [2.2, 1]})
    starts = f["events/ae/start_time"][()] if "events/ae/start_time" in f else np.array([])
    # the busiest stretch: the 2 ms around the median event
    centre = np.median(starts) if len(starts) else t[len(t) // 2]
    keep = (t >= centre - 1e-3) & (t <= centre + 1e-3)
    shown = min(5, ke.shape[1])
    picks_s = f[g + "picks/sensor"][()] if g + "picks/sensor" in f else np.array([])
    picks_t = f[g + "picks/time"][()] if g + "picks/time" in f else np.array([])
    # the transducer's signal where the run recorded it (the picks are on its acceleration), else the kinetic energy
    velocity = g + "normal_velocity/value" in f
    signal = f[g + "normal_velocity/value"][()] if velocity else ke
    for s in range(shown):
        offset = 1.0 * s
        y = signal[keep, s]
        y = 0.5 * y / max(np.abs(y).max(), 1e-300) + 0.45 if velocity else y / max(y.max(), 1e-300)
        ax.plot(t[keep] * 1e3, y + offset, lw=0.7, label=f"sensor {s} (particle {f[g + 'particle'][s]})")
        mine = picks_t[(picks_s == s) & (picks_t >= t[keep][0]) & (picks_t <= t[keep][-1])]
        ax.plot(mine * 1e3, np.full(len(mine), offset + 0.95), "kv", ms=4)
    shown_events = starts[(starts >= t[keep][0]) & (starts <= t[keep][-1])]
    ax.plot(shown_events * 1e3, np.full(len(shown_events), -0.15), "r|", ms=10, label="AE event starts")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("face normal velocity / window maximum (offset)" if velocity
                  else "kinetic energy / window maximum (offset)")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(f"{title_of(f)}: five virtual sensors, picks (triangles) and AE events (paper Fig. 9)", fontsize=9)
    a = "analysis/sensors/"
    if a + "sensor_count" in f:
        k = f[a + "sensor_count"][()]
        ax2.plot(k, 100 * f[a + "detection_rate"][()], "o-", label="all events")
        ax2.plot(k, 100 * f[a + "detection_rate_above_mc"][()], "s--", label="events with M >= Mc")
        if a + "detection_rate_kinetic_energy" in f:
            ax2.plot(k, 100 * f[a + "detection_rate_kinetic_energy"][()], "^:", color="0.5",
                     label="all events, picking on kinetic energy")
        ax2.set_xscale("log")
        ax2.set_xlabel("number of sensors (first k)")
        ax2.set_ylabel("AE events detected (%)")
        ax2.legend(fontsize=8)
        ax2.set_title("detection rate", fontsize=9)
    save(fig, out, "fig9_sensors.png", written)


def energy_budget(f, out, written):
    s = f["observables/strain/value"][()]
    if len(s) == 0:
        notice(out, "energy_budget.png", "energy budget", "no sample recorded: the run ended before its first sample",
               written)
        return
    budget = "observables/energy_residual" in f
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    names = [("platen_work", "platen work (in)", "k-"), ("bond_strain_energy", "bond strain energy (eq. 3)", "-"),
             ("contact_strain_energy", "contact strain energy", "-"), ("kinetic_energy", "kinetic energy", "-")]
    if budget:
        names += [("viscous_loss", "dashpot loss", "--"), ("friction_loss", "friction loss", "--"),
                  ("damage_loss", "damage loss (intact bonds)", "--"),
                  ("broken_bond_energy", "energy of broken bonds", "--"), ("rolling_loss", "rolling resistance loss", "--"),
                  ("energy_residual", "residual", ":")]
    for name, label, style in names:
        if f"observables/{name}" not in f:  # rolling_loss: files written before rolling resistance existed
            continue
        ax.plot(s, f[f"observables/{name}/value"][()], style, lw=1.2, label=label)
    ax.set_xlabel("axial strain")
    ax.set_ylabel("energy (J)")
    ax.legend(fontsize=7)
    if budget:
        work = f["observables/platen_work/value"][-1]
        res = f["observables/energy_residual/value"][-1]
        # a scene without platens (or with them at rest) does no platen work: the residual in joules then
        share = f"{100 * res / work:.2f} % of the platen work" if work != 0 else f"{res:.3g} J, no platen work"
        ax.set_title(f"{title_of(f)}: energy budget (residual {share})", fontsize=9)
    else:
        ax.set_title(f"{title_of(f)}: energy (run without output.energy_budget: no losses)", fontsize=9)
    save(fig, out, "energy_budget.png", written)


def ae_series(f, out, written):
    """Cumulative AE count and energy against time (catalogues: they may have no strain)."""
    g = "analysis/ae_series/"
    if g + "time" not in f or len(f[g + "time"]) == 0:
        notice(out, "ae_series.png", "cumulative AE", "no AE events", written)
        return
    t, n, e = f[g + "time"][()], f[g + "cumulative_count"][()], f[g + "cumulative_energy"][()]
    fig, ax = plt.subplots(figsize=(6.2, 4.0))
    ax.plot(t, n, "k-", lw=1.3, label="cumulative AE count")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("cumulative count")
    ax2 = ax.twinx()
    ax2.plot(t, e, "r-", lw=1.0, label="cumulative AE energy")
    unit = f[g + "cumulative_energy"].attrs.get("unit", b"J")
    unit = unit.decode() if isinstance(unit, bytes) else unit
    ax2.set_ylabel("cumulative energy (J)" if unit == "J" else
                   "cumulative relative energy, 10^(1.5 M)" if unit == "1" else f"cumulative energy ({unit})", color="r")
    onset = "analysis/kaiser/time_by_count"
    if onset in f and np.isfinite(f[onset][0]):
        ax.axvline(f[onset][0], color="0.5", ls=":", lw=0.8, label="AE onset (count)")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"{title_of(f)}: cumulative AE count and energy", fontsize=9)
    save(fig, out, "ae_series.png", written)


def moment_tensors(f, out, written):
    """Mw against the strain-energy (and kinetic) magnitude, the source types, and the G-R of Mw."""
    e = "events/ae/"
    if e + "mw" not in f or len(f[e + "mw"]) == 0:
        notice(out, "moment_tensors.png", "moment tensors", "no moment tensors (no AE events, or a run that did not record "
               "the released bond forces)", written)
        return
    mw, m = f[e + "mw"][()], f[e + "magnitude"][()]
    ok = np.isfinite(mw)
    fig, (ax, ax2, ax3) = plt.subplots(1, 3, figsize=(13.0, 4.0))
    ax.plot(m[ok], mw[ok], "k.", ms=3, label="strain-energy magnitude (eq. 5)")
    if e + "magnitude_kinetic" in f:
        mk = f[e + "magnitude_kinetic"][()]
        both = ok & np.isfinite(mk)
        ax.plot(mk[both], mw[both], "r.", ms=3, alpha=0.5, label="kinetic magnitude (Hazzard & Young)")
    ax.set_xlabel("energy magnitude M")
    ax.set_ylabel("moment magnitude Mw")
    ax.legend(fontsize=7)
    ax.set_title("Mw against the energy magnitudes", fontsize=9)
    kinds = np.bincount(f[e + "source_type"][()][ok], minlength=4)
    labels = ["tensile", "shear", "mixed", "closing"]
    rule = f[e + "moment_tensor"].attrs.get("rule", "")
    dynamic = "dynamic" in (rule.decode() if isinstance(rule, bytes) else str(rule))
    at = np.arange(4)
    ax2.bar(at - 0.2, 100 * kinds / max(kinds.sum(), 1), 0.4, color=["tab:red", "tab:blue", "tab:purple", "tab:gray"],
            label="dynamic (Hazzard & Young)" if dynamic else "static (released bond forces)")
    if dynamic and e + "source_type_static" in f:
        ks = np.bincount(f[e + "source_type_static"][()][np.isfinite(f[e + "mw_static"][()])], minlength=4)
        ax2.bar(at + 0.2, 100 * ks / max(ks.sum(), 1), 0.4, color="none", edgecolor="k", hatch="//",
                label="static (released bond forces)")
    ax2.set_xticks(at, labels)
    ax2.legend(fontsize=7)
    ax2.set_ylabel("events (%)")
    ax2.set_title("source type (Ohtsu: DC >= 60 % shear, <= 40 % tensile)", fontsize=9)
    g = "analysis/gutenberg_richter_mw/"
    if g + "magnitude" in f and len(f[g + "magnitude"]):
        ax3.semilogy(f[g + "magnitude"][()], f[g + "cumulative_count"][()], "ko", ms=3, label="N(>= Mw)")
        b, mc, n_mc = float(f[g + "b_mle"][0]), float(f[g + "mc"][0]), float(f[g + "events_above_mc"][0])
        if np.isfinite(b) and b > 0:
            mm = np.linspace(mc, np.nanmax(mw), 20)
            ax3.semilogy(mm, n_mc * 10 ** (-b * (mm - mc)), "r--", label=f"max. likelihood b(Mw) = {b:.2f} (Mw >= {mc:.2f})")
        ax3.set_xlabel("Mw")
        ax3.legend(fontsize=7)
        ax3.set_title("frequency-moment magnitude", fontsize=9)
    fig.suptitle(f"{title_of(f)}: moment tensors of the AE events", fontsize=10)
    save(fig, out, "moment_tensors.png", written)


def location(f, out, written):
    """Sources located from the sensors' picks against their true positions, and the calibration shots."""
    groups = [(g, name, truth) for g, name, truth in
              [("analysis/location/", "AE events", "events/ae/"),
               ("analysis/location_softening/", "softening onsets", "events/softening/")]
              if g + "error" in f and int(f[g + "inside"][()].sum()) > 0]
    shots = "analysis/active_source/"
    if not groups:
        notice(out, "location.png", "source location", "no source was located inside the specimen (no sensors, or "
               "none alone in time and picked on 6 sensors)", written)
        return
    fig, axes = plt.subplots(1, 3, figsize=(14.0, 4.2), layout="constrained")
    ax, ax2, ax3 = axes
    for g, name, truth in groups:
        inside = f[g + "inside"][()].astype(bool)
        src = f[g + "source"][()][inside]
        x = np.c_[f[g + "x"][()], f[g + "y"][()], f[g + "z"][()]][inside]
        true = np.c_[f[truth + "x"][()][src], f[truth + "y"][()][src], f[truth + "z"][()][src]]
        marker = "." if "events" in name else "x"
        for k, (axis, colour) in enumerate([("x", "r"), ("y", "g"), ("z", "b")]):
            ax.plot(true[:, k] * 1e3, x[:, k] * 1e3, colour + marker, ms=4,
                    label=f"{name}, {axis}" if k == 0 or "events" in name else None)
        err = np.linalg.norm(x - true, axis=1) * 1e3
        isolated = int(f[g + "isolated"][0])
        ax2.hist(np.minimum(err, 100.0), bins=np.linspace(0, 100, 41), histtype="step", lw=1.2,
                 label=f"{name}: {len(err)} of {isolated} alone in time, median {np.median(err):.1f} mm")
    ax.plot([0, 100], [0, 100], "k-", lw=0.6)
    ax.set_xlabel("true position (mm)")
    ax.set_ylabel("located (mm)")
    ax.legend(fontsize=7)
    ax.set_title("x (red), y (green), z (blue)", fontsize=9)
    ax2.set_xlabel("location error (mm; the last bin: 100 and beyond)")
    ax2.set_ylabel("sources located inside")
    ax2.legend(fontsize=7)
    if shots + "distance" in f and len(f[shots + "distance"]) > 0:
        d, t, kept = f[shots + "distance"][()], f[shots + "arrival_time"][()], f[shots + "kept"][()].astype(bool)
        ax3.plot(d[kept] * 1e3, t[kept] * 1e6, "k.", ms=5, label="first-lobe picks")
        ax3.plot(d[~kept] * 1e3, t[~kept] * 1e6, "rx", ms=5, label="dropped")
        v, t0 = f[shots + "p_wave_speed"][0], f[shots + "intercept"][0]
        if v > 0:
            dd = np.linspace(0, d.max(), 10)
            ax3.plot(dd * 1e3, (t0 + dd / v) * 1e6, "b-", lw=0.8, label=f"{v:.0f} m/s")
        vm = f["analysis/location/p_wave_speed_modulus"][0] if "analysis/location/p_wave_speed_modulus" in f else 0
        if vm > 0:
            ax3.plot(dd * 1e3, (t0 + dd / vm) * 1e6, "g--", lw=0.8, label=f"static modulus: {vm:.0f} m/s")
        ax3.set_xlabel("source-receiver distance (mm)")
        ax3.set_ylabel("arrival (us after the pulse)")
        ax3.legend(fontsize=7)
        ax3.set_title("calibration shots (a pulse at one sensor, timed at the others)", fontsize=9)
    else:
        ax3.axis("off")
    fig.suptitle(f"{title_of(f)}: sources located from the virtual sensors' picks (P wave "
                 f"{f['analysis/location/p_wave_speed'][0]:.0f} m/s)", fontsize=10)
    save(fig, out, "location.png", written)


FIGURES = {"fig4": fig4, "fig5": fig5, "fig6": fig6, "fig7": fig7, "fig8": fig8, "fig9": fig9,
           "b_series": b_series, "energy": energy_budget, "moment_tensors": moment_tensors, "location": location}
FILES = {"fig4": "fig4_event_growth.png", "fig5": "fig5_stress_strain_ae.png", "fig6": "fig6_force_chains.png",
         "fig7": "fig7_ae_energy.png", "fig8": "fig8_frequency_magnitude.png", "fig9": "fig9_sensors.png",
         "b_series": "b_value_series.png", "energy": "energy_budget.png", "moment_tensors": "moment_tensors.png",
         "location": "location.png", "ae_series": "ae_series.png"}
# a laboratory catalogue (OUT/analysis.h5) has no run: its figures
CATALOGUE_FIGURES = {"fig8": fig8, "b_series": b_series, "ae_series": ae_series}


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 1
    folder = argv[1]
    path = os.path.join(folder, "results.h5")
    figures = FIGURES
    if not os.path.exists(path) and os.path.exists(os.path.join(folder, "analysis.h5")):
        path, figures = os.path.join(folder, "analysis.h5"), CATALOGUE_FIGURES
    only = argv[argv.index("--only") + 1:] if "--only" in argv else list(figures)
    if not os.path.exists(path):
        print(f"aedem plot: {path}: no such file", file=sys.stderr)
        return 1
    out = os.path.join(folder, "figures")
    if os.path.exists(out) and not os.path.isdir(out):
        print(f"aedem plot: {out}: exists and is not a folder (move it away; the figures go into {out}/)",
              file=sys.stderr)
        return 1
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        print(f"aedem plot: {out}: cannot create the folder ({e.strerror})", file=sys.stderr)
        return 1
    written, failed = [], []
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        print(f"aedem plot: {path}: not a readable HDF5 file ({e})", file=sys.stderr)
        return 1
    with f:
        for name in only:
            if name not in figures:
                print(f"aedem plot: unknown figure '{name}' (known: {', '.join(figures)})", file=sys.stderr)
                return 1
            try:
                figures[name](f, out, written)
            except Exception as e:  # noqa: BLE001 - one figure's failure must not cost the others
                failed.append(name)
                print(f"aedem plot: {name}: {type(e).__name__}: {e}", file=sys.stderr)
                notice(out, FILES[name], name, f"could not be drawn:\n{type(e).__name__}: {e}", written)
    for w in written:
        print(f"figure          {w}")
    if failed:
        print(f"aedem plot: {len(failed)} figure(s) failed: {', '.join(failed)}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
