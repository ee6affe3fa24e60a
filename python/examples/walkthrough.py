"""The walkthrough of docs/PYTHON.md, as one script: load, run, plot, sweep
and a map. It draws docs/figures/python/*.png (needs matplotlib).

Run from the repository's root: ``python3 python/examples/walkthrough.py``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fpiac  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FIGURES = ROOT / "docs" / "figures" / "python"
FIG13 = ROOT / "graphs" / "fig13_springs_affine.ron"


def main() -> None:
    FIGURES.mkdir(parents=True, exist_ok=True)

    # 1. load and run: Fig. 13, adaptive, then the same with A = 0.4
    g = fpiac.load(FIG13)
    adaptive = g.run()
    weak = g.copy().set("desired.a", 0.4).run()
    print(adaptive.summary)
    print(adaptive.manifest["key"], adaptive["plant.q"].shape)

    # 2. plot
    fig, ax = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    t = adaptive["t"]
    ax[0].plot(t, adaptive["nominal.q[0]"], "k--", lw=1, label="nominal q2")
    ax[0].plot(t, adaptive["plant.q[1]"], label="realised, A = 7")
    ax[0].plot(t, weak["plant.q[1]"], label="realised, A = 0.4")
    ax[0].set_ylabel("q2 (m)")
    ax[0].legend(loc="lower right")
    ax[1].plot(t, adaptive["tracking_error.y[0]"], label="A = 7")
    ax[1].plot(t, weak["tracking_error.y[0]"], label="A = 0.4")
    ax[1].set_ylabel("nominal - realised (m)")
    ax[1].set_xlabel("t (s)")
    ax[1].legend(loc="upper right")
    fig.suptitle("Fig. 13 from Python: tracking of q2")
    fig.tight_layout()
    fig.savefig(FIGURES / "tracking.png", dpi=110)

    # 3. sweep the affine model's A, adaptive and not
    a = np.linspace(0.5, 10.0, 20)
    table = fpiac.sweep(FIG13, grid={"desired.a": a, "deformation.adaptive": [True, False]})
    df = table.to_pandas()
    fig, ax = plt.subplots(figsize=(7, 4))
    for adaptive_on, label in [("true", "adaptive"), ("false", "non-adaptive")]:
        rows = df[df["deformation.adaptive"] == adaptive_on]
        ax.semilogy(rows["desired.a"], rows["rms_error"], "o-", label=label)
    ax.set_xlabel("A of the affine model (Eq. 15)")
    ax.set_ylabel("RMS tracking error for t >= 3 s (m)")
    ax.legend()
    ax.set_title("fpiac.sweep: 40 runs of Fig. 13")
    fig.tight_layout()
    fig.savefig(FIGURES / "sweep.png", dpi=110)

    # 4. a map: A against the adaptive rotation's lambda_a
    lam = np.linspace(0.0, 1.0, 11)
    table = fpiac.sweep(FIG13, grid={"desired.a": a, "deformation.lambda_a": lam})
    ok = table["status"] == "ok"
    rms = np.where(ok, table["rms_error"], np.nan).reshape(len(a), len(lam))  # the last axis fastest
    fig, ax = plt.subplots(figsize=(7, 4.5))
    im = ax.pcolormesh(lam, a, np.log10(rms), shading="nearest", cmap="viridis")
    fig.colorbar(im, ax=ax, label="log10 RMS tracking error (m)")
    ax.set_xlabel("lambda_a of the abstract rotation")
    ax.set_ylabel("A")
    ax.set_title(f"Stability map of Fig. 13 from fpiac.sweep (white: {np.sum(~ok)} runs diverged)")
    fig.tight_layout()
    fig.savefig(FIGURES / "map.png", dpi=110)
    print(f"figures: {', '.join(p.name for p in sorted(FIGURES.glob('*.png')))} in {FIGURES.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
