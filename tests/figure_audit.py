"""What every figure a command writes must satisfy, read from the figure as it is saved.

:func:`audit` checks one matplotlib figure: a title (an axes title or the figure's), both
axes of every panel labelled, no two pieces of text overlapping (titles, axis labels,
tick labels, the axis offset text, legends, annotations: their
``get_window_extent`` boxes), and no legend over the data (no plotted point inside a
legend's box).  :func:`recording` wraps ``Figure.savefig`` so that a test running a
command audits each figure it writes, by file name.
"""
import contextlib
import pathlib

import numpy as np


def _texts(fig):
    renderer = fig.canvas.get_renderer()
    out = []

    def add(artist, what):
        if artist is None or not artist.get_visible() or not artist.get_text().strip():
            return
        out.append((what, artist.get_window_extent(renderer)))

    if fig._suptitle is not None:
        add(fig._suptitle, "suptitle")
    for k, ax in enumerate(fig.axes):
        if not ax.get_visible() or not ax.axison:
            continue
        for loc in ("left", "center", "right"):
            add(ax._left_title if loc == "left" else ax.title if loc == "center"
                else ax._right_title, f"axes {k} title")
        add(ax.xaxis.label, f"axes {k} xlabel")
        add(ax.yaxis.label, f"axes {k} ylabel")
        add(ax.xaxis.get_offset_text(), f"axes {k} x offset")
        add(ax.yaxis.get_offset_text(), f"axes {k} y offset")
        for axis, name in ((ax.xaxis, "x"), (ax.yaxis, "y")):
            lo, hi = sorted(axis.get_view_interval())
            for tick in axis.get_major_ticks():
                if lo - 1e-9 * abs(hi - lo) <= tick.get_loc() <= hi + 1e-9 * abs(hi - lo):
                    add(tick.label1, f"axes {k} {name} tick {tick.label1.get_text()}")
        for t in ax.texts:
            add(t, f"axes {k} text {t.get_text()[:20]!r}")
        leg = ax.get_legend()
        if leg is not None and leg.get_visible():
            out.append((f"axes {k} legend", leg.get_window_extent(renderer)))
    return out


def _legend_over_data(fig):
    renderer = fig.canvas.get_renderer()
    found = []
    for k, ax in enumerate(fig.axes):
        leg = ax.get_legend()
        if leg is None or not leg.get_visible():
            continue
        box = leg.get_window_extent(renderer)
        for line in ax.get_lines():
            xy = np.asarray(line.get_xydata(), float)
            if not xy.size:
                continue
            pts = line.get_transform().transform(xy)
            inside = ((pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0)
                      & (pts[:, 1] < box.y1))
            if inside.any():
                found.append(f"axes {k}: the legend covers {int(inside.sum())} point(s) of "
                             f"{line.get_label()!r}")
        for coll in ax.collections:
            offs = np.asarray(coll.get_offsets(), float)
            if not offs.size:
                continue
            pts = coll.get_offset_transform().transform(offs)
            inside = ((pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0)
                      & (pts[:, 1] < box.y1))
            if inside.any():
                found.append(f"axes {k}: the legend covers {int(inside.sum())} marker(s)")
    return found


def audit(fig):
    """The faults of ``fig`` (an empty list when it passes)."""
    fig.canvas.draw()
    faults = []
    titled = fig._suptitle is not None and fig._suptitle.get_text().strip()
    for k, ax in enumerate(fig.axes):
        if not ax.get_visible() or not ax.axison:
            continue
        if ax.get_label() == "<colorbar>":
            if not (ax.get_ylabel() or ax.get_xlabel()):
                faults.append(f"axes {k} (colour bar): no label")
            continue
        titled = titled or any(t.get_text().strip() for t in
                               (ax.title, ax._left_title, ax._right_title))
        if not ax.get_xlabel().strip():
            faults.append(f"axes {k}: no x label")
        if not ax.get_ylabel().strip():
            faults.append(f"axes {k}: no y label")
    if not titled:
        faults.append("no title")
    texts = _texts(fig)
    for a in range(len(texts)):
        for b in range(a + 1, len(texts)):
            (na, ba), (nb, bb) = texts[a], texts[b]
            if ba.overlaps(bb):
                # overlap by more than a pixel each way (touching boxes are fine)
                w = min(ba.x1, bb.x1) - max(ba.x0, bb.x0)
                h = min(ba.y1, bb.y1) - max(ba.y0, bb.y0)
                if w > 1 and h > 1:
                    faults.append(f"text overlaps: {na} / {nb}")
    faults += _legend_over_data(fig)
    return faults


@contextlib.contextmanager
def recording(monkeypatch):
    """Audit every figure saved in the block: yields ``{file name: faults}``."""
    from matplotlib.figure import Figure

    seen = {}
    real = Figure.savefig

    def savefig(self, fname, *args, **kwargs):
        seen[pathlib.Path(str(fname)).name] = audit(self)
        return real(self, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    yield seen
