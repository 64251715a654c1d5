"""Rainflow cycle counting, ASTM E1049-85 §5.4.4 (three-point method).

The signal is first reduced to its turning points (local extrema; repeated
values and points on a monotone run are dropped). Then, reading peaks and valleys
in order, with X the range between the newest point and the one before it and Y
the range of the previous pair:

- while at least three points are held and X ≥ Y: if Y contains the starting point
  S (the first point held), count Y as one half cycle and discard its first point;
  otherwise count Y as one cycle and discard both of its points;
- at the end every range of the residue is counted as one half cycle.

A cycle is reported as (range, mean, count) with count 1.0 or 0.5, range = |a − b|
and mean = (a + b)/2 of its two points. This is the algorithm of the standard's
§5.4.4 and of the ``rainflow`` package, against which the tests check it.
"""

import numpy as np


def turning_points(x):
    """The turning points of ``x``: first and last sample and every local extremum
    (plateaus collapse to one point)."""
    x = np.asarray(x, dtype=np.float64)
    if x.size < 3:
        return x.copy()
    keep = np.flatnonzero(np.diff(x) != 0.0)
    if keep.size == 0:
        return x[:1].copy()
    # Drop repeated values: y[j] are the values where the signal changes.
    y = np.concatenate((x[keep], x[-1:]))
    d = np.diff(y)
    extremum = np.flatnonzero(d[1:] * d[:-1] < 0.0) + 1
    return np.concatenate((y[:1], y[extremum], y[-1:]))


def cycles(x):
    """Rainflow cycles of ``x`` as three arrays (range, mean, count)."""
    points = turning_points(x).tolist()
    ranges, means, counts = [], [], []
    stack = []
    for p in points:
        stack.append(p)
        while len(stack) >= 3:
            x_range = abs(stack[-1] - stack[-2])
            y_range = abs(stack[-2] - stack[-3])
            if x_range < y_range:
                break
            a, b = stack[-3], stack[-2]
            ranges.append(y_range)
            means.append(0.5 * (a + b))
            if len(stack) == 3:
                counts.append(0.5)
                del stack[0]
            else:
                counts.append(1.0)
                del stack[-3:-1]
    for a, b in zip(stack[:-1], stack[1:]):
        ranges.append(abs(b - a))
        means.append(0.5 * (a + b))
        counts.append(0.5)
    return np.array(ranges), np.array(means), np.array(counts)
