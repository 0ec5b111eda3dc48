"""The longitudinal critical speed of the LRC balloon over a grid of tether lengths CLC and
structural c.m. positions SHR, drawn as a map.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/critical_speed_map.py map.png

Each point is one `kytoon.sweep` of the reference scenario with CLC and SHR set; the
critical speed is the lowest speed of critical.csv (a root crossing into the right half
plane), or none when the balloon is stable over the whole sweep.
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import kytoon  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
SCENARIO = HERE.parent.parent / "scenarios" / "lrc-reference.toml"


def critical_speed(base, clc, shr):
    """The lowest longitudinal critical speed, m/s, or NaN if there is none in the sweep."""
    r = kytoon.sweep(base.with_parameters(CLC=clc, SHR=shr), axis="longitudinal")
    v = r["longitudinal"]["critical"]["V"]
    return float(np.min(v)) if len(v) else float("nan")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("png", help="the PNG to write")
    p.add_argument("--scenario", default=str(SCENARIO), help="the scenario (default: %(default)s)")
    a = p.parse_args()

    base = kytoon.load(a.scenario)
    clc0 = base.parameters["CLC"]["value"]
    unit = base.parameters["CLC"]["unit"]
    clcs = np.linspace(0.5 * clc0, 1.5 * clc0, 11)
    shrs = np.linspace(0.0, 1.2, 9)
    grid = np.array([[critical_speed(base, c, s) for c in clcs] for s in shrs])

    fig, ax = plt.subplots(figsize=(7, 5), dpi=110)
    mesh = ax.pcolormesh(clcs, shrs, np.ma.masked_invalid(grid), shading="nearest",
                         cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="critical speed (m/s)")
    if np.isfinite(grid).sum() > 3:
        finite = grid[np.isfinite(grid)]
        step = max(1.0, np.ceil((finite.max() - finite.min()) / 7))  # at most 8 lines
        levels = np.arange(np.ceil(finite.min()), np.floor(finite.max()) + 1, step)
        # No line along a corner of the grid: none within a quarter step of the extremes.
        levels = levels[(levels > finite.min() + step / 4) & (levels < finite.max() - step / 4)]
        lines = ax.contour(clcs, shrs, grid, levels=levels, colors="white", linewidths=0.8)
        ax.clabel(lines, fmt="%.0f m/s", fontsize=8)
    stable = ~np.isfinite(grid)
    if stable.any():
        cc, ss = np.meshgrid(clcs, shrs)
        ax.plot(cc[stable], ss[stable], "x", color="0.4", label="stable over the sweep")
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    ax.plot([clc0], [base.parameters["SHR"]["value"]], "o", color="red", mec="white", ms=6)
    ax.annotate("reference", (clc0, base.parameters["SHR"]["value"]), color="white",
                xytext=(7, 7), textcoords="offset points", fontsize=8,
                bbox={"boxstyle": "round,pad=0.2", "fc": "black", "alpha": 0.6, "lw": 0})
    ax.set_xlabel(f"CLC, length of the tether ({unit})")
    ax.set_ylabel(f"SHR, structural c.m. below the reference point ({base.parameters['SHR']['unit']})")
    v = base.speeds
    ax.set_title(f"{base.title}\nlongitudinal critical speed, sweep {v[0]:g} .. {v[-1]:g} m/s",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(a.png)
    print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
