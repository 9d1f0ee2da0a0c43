"""The figures of ``tvl plot`` drawn with matplotlib (``Result.plot``).

The same three figures as the command, from the same solution: the
accelerations at every interface of one track (the paper's Fig. 5(a)), the
insertion loss of every comparison (Figs. 5(b), 6, 7) and the floor velocity
level of every track, narrow band and third-octave steps, frequency on a log
axis over the grid's range.
"""

from __future__ import annotations

from typing import Optional

import numpy as np


def _steps(number: np.ndarray, values: np.ndarray):
    """Band values as steps between the exact band edges 10^((n±½)/10) Hz."""
    xs, ys = [], []
    for n, v in zip(number, values):
        xs += [10 ** ((n - 0.5) / 10), 10 ** ((n + 0.5) / 10)]
        ys += [v, v]
    return np.array(xs), np.array(ys)


def plot(result, what: Optional[str], track: Optional[str], il: str):
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError("Result.plot() needs matplotlib: pip install matplotlib") from None
    if not result.spectra:
        raise ValueError("plot() draws spectra: solve with spectra=True")
    if il not in ("force", "acceleration", "both"):
        raise ValueError(f'il is "force", "acceleration" or "both", not {il!r}')
    what = what or ("insertion-loss" if result.comparisons else "accelerations")
    if track is not None and track not in result.tracks:
        raise KeyError(f"no track {track!r} (the tracks: {', '.join(result.tracks)})")
    name = result.model.name
    fig, ax = plt.subplots(figsize=(9, 5.6))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    if what == "accelerations":
        t = result.tracks[track] if track else next(iter(result.tracks.values()))
        f = t.frequencies
        last = len(t.node_names) - 1
        for j, n in enumerate(t.node_names):
            if j == last:
                # The rock node: the floor acceleration a_t (eq. 7).
                ax.loglog(f, np.abs(t.floor_acceleration), color="black", lw=2, label=f"{n} (rock)")
            else:
                ax.loglog(f, np.abs(t.node(n, "acc")), color=colours[j % len(colours)], lw=2, label=n)
        ax.set_ylabel("Acceleration |a| (m/s²)")
        ax.set_title(f"Accelerations at the interfaces — track {t.name} ({name})")
        ax.legend(title="Interface (top to rock)")
    elif what == "insertion-loss":
        comps = [c for c in result.comparisons if track is None or track in (c.track, c.reference)]
        if not comps:
            raise ValueError("the file has no comparison to draw" + (f" with track {track!r}" if track else ""))
        for i, c in enumerate(comps):
            col = colours[i % len(colours)]
            lines = []
            if il != "force":
                lines.append((c.narrow_acceleration_db, c.acceleration_db, "-"))
            if il != "acceleration":
                lines.append((c.narrow_force_db, c.force_db, "--" if il == "both" else "-"))
            for narrow, bands, style in lines:
                ax.semilogx(c.frequencies, narrow, color=col, lw=1, ls=style)
                ax.semilogx(*_steps(c.number, bands), color=col, lw=3, ls=style)
            ax.plot([], [], color=col, lw=3, label=f"{c.track} vs {c.reference}")
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_ylabel({"force": "Insertion loss IL_F (dB)", "acceleration": "Insertion loss IL_a (dB)"}.get(il, "Insertion loss (dB)"))
        title = {"force": "Force insertion loss", "acceleration": "Acceleration insertion loss"}.get(il, "Insertion loss")
        ax.set_title(f"{title} — comparisons with track {track} ({name})" if track else f"{title} — {name}")
        ax.legend(title="Track vs reference (IL_a solid, IL_F dashed)" if il == "both" else "Track vs reference")
    elif what == "floor":
        tracks = [result.tracks[track]] if track else list(result.tracks.values())
        for i, t in enumerate(tracks):
            col = colours[i % len(colours)]
            with np.errstate(divide="ignore"):
                level = 20 * np.log10(np.abs(t.floor_velocity) / 1e-9)
            ax.semilogx(t.frequencies, level, color=col, lw=1)
            b = t.bands
            ax.semilogx(*_steps(b["number"], b["floor_velocity_db"]), color=col, lw=3, label=t.name)
        ax.set_ylabel("Floor velocity level L_v (dB re 10⁻⁹ m/s)")
        ax.set_title(f"Floor velocity level — track {track} ({name})" if track else f"Floor velocity level — {name}")
        ax.legend(title="Track")
    else:
        plt.close(fig)
        raise ValueError(f'what is "accelerations", "insertion-loss" or "floor", not {what!r}')
    ax.set_xlabel("Frequency (Hz)")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig
