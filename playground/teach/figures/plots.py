"""The talk's figures drawn with matplotlib, one function per figure, from ``data``'s dicts.

matplotlib's object-oriented API (``matplotlib.figure.Figure``) draws without pyplot,
so no window backend or display is involved; ``Figure.savefig`` renders through Agg.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

PANEL = (4.2, 3.4)  # inches per panel
DPI = 110


def _figure(panels: int, title: str, **subplots) -> tuple[Figure, list]:
    fig = Figure(figsize=(PANEL[0] * panels, PANEL[1]), dpi=DPI, layout="constrained")
    axes = fig.subplots(1, panels, squeeze=False, **subplots)[0]
    fig.suptitle(title)
    return fig, list(axes)


def phase_functions(d: dict[str, Any]) -> Figure:
    fig, axes = _figure(len(d["diameters"]), "Phase functions against Mie theory", sharey=True)
    degrees = np.degrees(d["theta"])
    for ax, diameter in zip(axes, d["diameters"]):
        c = d["curves"][diameter]
        ax.semilogy(degrees, c["mie"], color="black", lw=0.8, label="Mie (miepython, size- and spectrum-averaged)")
        ax.semilogy(degrees, c["jendersie_deon"], lw=1.6, label=f"Jendersie-d'Eon (d = {diameter:g} µm)")
        ax.semilogy(degrees, c["hg"], lw=1.2, ls="--", label="Henyey-Greenstein (Mie's g)")
        ax.semilogy(degrees, c["draine"], lw=1.2, ls=":", label="Draine (Mie's g, α = 1)")
        ax.set_title(f"d = {diameter:g} µm, Mie g = {c['g']:.3f}")
        ax.set_xlabel("scattering angle θ [deg]")
        ax.set_xlim(0, 180)
        ax.set_xticks(range(0, 181, 30))
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylabel("p(θ) [1/sr]")
    axes[0].legend(fontsize=7, loc="upper right")
    return fig


def height_gradients(d: dict[str, Any]) -> Figure:
    fig, (ax,) = _figure(1, "Height gradients by cloud type")
    colours = {t: (0.2 + 0.6 * t, 0.35, 0.9 - 0.6 * t) for t in d["types"]}
    for t in d["types"]:
        name = {0.0: "stratus (type 0)", 1.0: "cumulus (type 1)"}.get(t, f"type {t:g}")
        ax.plot(d["gradient"][t], d["h"], color=colours[t], lw=2.0 if t in (0.0, 1.0) else 1.0,
                ls="-" if t in (0.0, 1.0) else "--", label=name)
    ax.set_xlabel("potential density (height gradient)")
    ax.set_ylabel("height fraction h of the layer")
    ax.set_xlim(-0.02, 1.05)
    ax.set_ylim(0, 1)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("stratus " + ", ".join(f"{x:g}" for x in d["stratus"])
                 + " · cumulus " + ", ".join(f"{x:g}" for x in d["cumulus"]), fontsize=8)
    return fig


def noise_slices(d: dict[str, Any]) -> Figure:
    fig, axes = _figure(2, f"Noise slices, 2×2 tiles (y = {d['height']:g} of a tile): no seam at the dashed lines")
    for ax, name, label in zip(axes, ("base", "detail"), ("base shape (Perlin-Worley)", "detail erosion (Worley FBM)")):
        ax.imshow(d[name], cmap="gray", origin="lower", extent=(0, 2, 0, 2), vmin=0, vmax=1, interpolation="nearest")
        for v in (1.0,):
            ax.axvline(v, color="tab:red", ls="--", lw=0.8)
            ax.axhline(v, color="tab:red", ls="--", lw=0.8)
        ax.set_title(f"{label}\nstep across the seams / step anywhere: {d[name + '_seam_ratio']:.2f}", fontsize=9)
        ax.set_xlabel("x [tiles]")
        ax.set_ylabel("z [tiles]")
    return fig


def erosion_curves(d: dict[str, Any]) -> Figure:
    fig, (left, right) = _figure(2, "Erosion: density = saturate(N − (1 − dp)), then the detail")
    for dp, density in d["by_profile"].items():
        left.plot(d["base"], density, label=f"dp = {dp:g}")
    left.set_title("by the dimensional profile dp (coverage × gradient)", fontsize=9)
    for detail, density in d["by_detail"].items():
        right.plot(d["base"], density, label=f"detail = {detail:g}")
    right.set_title(f"then by the detail noise (dp = {d['detail_profile']:g}, erosion = {d['erosion']:g})", fontsize=9)
    for ax in (left, right):
        ax.set_xlabel("base noise N")
        ax.set_ylabel("density")
        ax.set_xlim(0, 1)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
    return fig


def octave_contributions(d: dict[str, Any]) -> Figure:
    a, b, c = d["abc"]
    fig, axes = _figure(len(d["angles_deg"]), f"Multiple-scattering octaves: b^i p(θ; c^i g) exp(−a^i τ), "
                        f"a = {a:g}, b = {b:g}, c = {c:g} ({d['phase_function']})", sharey=True)
    for ax, angle in zip(axes, d["angles_deg"]):
        for i, octave in enumerate(d["per_octave"][angle]):
            ax.semilogy(d["tau"], octave, lw=1.2, label=f"octave {i}" + (" (single scattering)" if i == 0 else ""))
        ax.semilogy(d["tau"], d["total"][angle], color="black", lw=2.0, label=f"sum of {d['octaves']}")
        ax.set_title(f"θ = {angle:g}°", fontsize=9)
        ax.set_xlabel("optical depth τ toward the sun")
        ax.set_xlim(0, d["tau"][-1])
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylim(1e-5, None)
    axes[0].set_ylabel("in-scattered light per unit sunlight [1/sr]")
    axes[0].legend(fontsize=8, loc="lower left")
    return fig


def step_convergence(d: dict[str, Any]) -> Figure:
    fig, (ax,) = _figure(1, "Step integration converging with the step")
    fig.set_figwidth(PANEL[0] * 1.9)
    for k, tau in enumerate(d["depths"]):
        for method, ls, name in (("naive", "-", "naive sum"), ("hillaire", "--", "Hillaire")):
            ax.loglog(d["step_m"], d["error"][(tau, method)], ls=ls, marker="o", ms=3, color=f"C{k}",
                      label=f"{name}, τ = {tau:g} (order {d['order'][(tau, method)]:.2f})")
    ax.set_xlabel(f"step [m] (a {d['length']:g} m ray into a cloud, density ∝ x²)")
    ax.set_ylabel("relative error of the in-scattered light")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.02, 0.5))
    return fig


def noise_spectra(d: dict[str, Any]) -> Figure:
    fig, axes = _figure(3, "Blue noise against white noise")
    for ax, name in zip(axes, ("blue", "white")):
        ax.imshow(d[name], cmap="gray", origin="lower", vmin=0, vmax=1, interpolation="nearest")
        ax.set_title(f"{name} noise, {d[name].shape[0]}×{d[name].shape[1]}", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    spectrum = axes[2]
    for name, colour in (("blue", "tab:blue"), ("white", "gray")):
        spectrum.plot(d[f"{name}_freq"], d[f"{name}_power"], color=colour, label=f"{name} noise")
    spectrum.set_xlabel("radial frequency [cycles per image]")
    spectrum.set_ylabel("power (radial mean of |FFT|² / pixels)")
    spectrum.set_xlim(0, d["blue"].shape[0] / 2)  # beyond Nyquist only the corners' few frequencies
    spectrum.set_ylim(0, None)
    spectrum.grid(True, alpha=0.3)
    spectrum.legend(fontsize=8)
    return fig


def ladder(d: dict[str, Any]) -> Figure:
    fig, (time, quality) = _figure(2, "The optimisation ladder (playground bench)")
    x = np.arange(len(d["rungs"]))
    bars = time.bar(x, d["ms"], color="tab:blue")
    time.set_yscale("log")
    time.set_ylim(None, d["ms"].max() * 3)  # room for the labels above the bars
    time.set_ylabel("ms per frame")
    for bar, speedup in zip(bars, d["speedup"]):
        time.annotate(f"{speedup:.0f}×" if speedup >= 10 else f"{speedup:.1f}×",
                      (bar.get_x() + bar.get_width() / 2, bar.get_height()), ha="center", va="bottom", fontsize=8)
    time.set_title("time per frame and speed-up over the reference", fontsize=9)
    psnr = np.nan_to_num(d["psnr_db"], nan=0.0)
    quality.bar(x, psnr, color="tab:green")
    for i, value in enumerate(d["psnr_db"]):
        quality.annotate("reference" if np.isnan(value) else f"{value:.1f}", (i, psnr[i]), ha="center",
                         va="bottom", fontsize=8)
    quality.set_ylabel("PSNR against the reference [dB]")
    quality.set_ylim(0, max(np.nanmax(np.r_[d["psnr_db"], 0.0]) * 1.15, 1.0))
    quality.set_title("error of the converged image", fontsize=9)
    for ax in (time, quality):
        ax.set_xticks(x, d["rungs"], rotation=30, ha="right", fontsize=8)
        ax.grid(True, axis="y", which="both", alpha=0.3)
    return fig
