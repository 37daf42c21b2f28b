#!/usr/bin/env python3
"""Fit the camera pose of a robot-frame cloud from its sensor's pixel rows.

Usage: fit_camera_pose.py CLOUD -c GUESS.json [-o OUT.json] [--json REPORT.json]

A depth camera's cloud, transformed into a robot frame and stripped of its
empty pixels, usually keeps the image's order: row after row, each row's points
from left to right. Seen from the true camera centre, the points of one row all
lie at the same image height (y/z), consecutive points of a row one pixel
apart, and the rows equally spaced. This script finds the camera pose that
makes them so, starting from a guess (GUESS.json's input.T_zup_camera, frame
zup, as config/haf-zup.json), and writes a configuration with the fitted
T_zup_camera (OUT.json; standard output without -o), for `geograsp-cli -c`.

It prints, before and after: the rows' spread in image height (median over
rows, mrad; a fraction of a pixel when the pose is right), and the pixel pitch
found along and across the rows. Exit status 0; 1 when the cloud cannot be
read, has no usable rows (fewer than 20 of 100 points or more: not in image
order, or the guess is far off), or the fit finds no camera: the rows spread by
more than a third of a pixel, no pixel lattice along them (sharpness below
0.5), pixels outside 0.2-20 mrad or points outside 0.05-20 m of it (the guess
was too far, or the cloud is not one depth image's).
Needs numpy and the geograsp Python module (reading the cloud).
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

MIN_ROW_POINTS = 100  # default of --min-row-points


def rotation(w: np.ndarray) -> np.ndarray:
    """The rotation matrix of rotation vector w (axis times angle, rad)."""
    theta = float(np.linalg.norm(w))
    if theta < 1e-12:
        return np.eye(3)
    k = w / theta
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def minimize(f, x0: np.ndarray, step: np.ndarray, iterations: int) -> tuple[np.ndarray, float]:
    """Nelder-Mead on f from x0, with an initial simplex of the given steps, until the simplex is smaller
    than 1e-9 (rad, m) or after `iterations`; deterministic."""
    n = len(x0)
    simplex = [x0] + [x0 + step[k] * np.eye(n)[k] for k in range(n)]
    values = [f(x) for x in simplex]
    for _ in range(iterations):
        order = np.argsort(values, kind="stable")
        simplex, values = [simplex[k] for k in order], [values[k] for k in order]
        if max(float(np.abs(x - simplex[0]).max()) for x in simplex[1:]) < 1e-9:
            break
        centre = np.mean(simplex[:-1], axis=0)
        reflected = centre + (centre - simplex[-1])
        fr = f(reflected)
        if fr < values[0]:
            expanded = centre + 2 * (centre - simplex[-1])
            fe = f(expanded)
            simplex[-1], values[-1] = (expanded, fe) if fe < fr else (reflected, fr)
        elif fr < values[-2]:
            simplex[-1], values[-1] = reflected, fr
        else:
            contracted = centre + 0.5 * (simplex[-1] - centre)
            fc = f(contracted)
            if fc < values[-1]:
                simplex[-1], values[-1] = contracted, fc
            else:
                simplex = [simplex[0]] + [simplex[0] + 0.5 * (x - simplex[0]) for x in simplex[1:]]
                values = [values[0]] + [f(x) for x in simplex[1:]]
    best = int(np.argmin(values))
    return simplex[best], float(values[best])


def find_rows(q: np.ndarray, back_px: float, min_points: int = MIN_ROW_POINTS):
    """The rows of camera-frame points q in image order: runs of min_points or more between places where
    the image x runs back by more than back_px pixels (a new row starts at the left again), and the pairs
    of consecutive points of a row about one pixel apart. Returns (row starts, row ends, pairs)."""
    ok = q[:, 2] > 0.05
    a = np.where(ok, q[:, 0] / np.where(ok, q[:, 2], 1.0), np.nan)
    da = np.diff(a)
    finite = np.isfinite(da)
    if not finite.any():
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0, int)
    forward = 1.0 if np.median(da[finite]) >= 0 else -1.0
    step = max(float(np.median(np.abs(da[finite]))), 1e-6)
    breaks = np.nonzero(~finite | (forward * np.nan_to_num(da) < -back_px * step))[0] + 1
    starts = np.concatenate([[0], breaks])
    ends = np.concatenate([breaks, [len(q)]])
    keep = (ends - starts) >= min_points
    starts, ends = starts[keep], ends[keep]
    row_of = np.full(len(q), -1)
    for k, (b, e) in enumerate(zip(starts, ends)):
        row_of[b:e] = k
    i = np.arange(len(q) - 1)
    same = (row_of[i] >= 0) & (row_of[i] == row_of[i + 1])
    pairs = np.zeros(0, int)
    if same.any():
        s = forward * da[same]
        m = np.median(s)
        pairs = i[same][(s > 0.8 * m) & (s < 1.25 * m)]
    return starts, ends, pairs


class RowFit:
    """The cloud's rows and the cost of a correction x (rotation vector, translation) of the guess's pose."""

    def __init__(self, points_zup: np.ndarray, T_zup_camera: np.ndarray, min_row_points: int, back_px: float):
        self.T = T_zup_camera
        self.min_row_points = min_row_points
        inv = np.linalg.inv(T_zup_camera)
        self.q0 = points_zup @ inv[:3, :3].T + inv[:3, 3]  # in the guess's camera frame
        self.set_rows(np.zeros(6), back_px)

    def set_rows(self, x: np.ndarray, back_px: float):
        """Finds the rows seen from the guess corrected by x, and keeps only their points."""
        if hasattr(self, "starts"):  # back to all the points
            self.q0 = self.all_q0
        self.all_q0 = self.q0
        starts, ends, pairs = find_rows(self.camera_points(x), back_px, self.min_row_points)
        index = np.concatenate([np.arange(b, e) for b, e in zip(starts, ends)]) if len(starts) else np.zeros(0, int)
        # Renumbered into the rows' points only: position of each kept point.
        position = np.full(len(self.q0), -1)
        position[index] = np.arange(len(index))
        self.q0 = self.q0[index]
        self.pairs = position[pairs]
        self.counts = (ends - starts).astype(float)
        self.offsets = np.concatenate([[0], np.cumsum(ends - starts)[:-1]]).astype(int)
        self.starts = starts

    def camera_points(self, x: np.ndarray) -> np.ndarray:
        R, t = rotation(x[:3]), x[3:]
        return (self.q0 - t) @ R.T

    def _parts(self, x: np.ndarray):
        q = self.camera_points(x)
        if not (q[:, 2] > 0.05).all():
            return None
        a, b = q[:, 0] / q[:, 2], q[:, 1] / q[:, 2]
        mean = np.add.reduceat(b, self.offsets) / self.counts
        var = np.maximum(np.add.reduceat(b * b, self.offsets) / self.counts - mean * mean, 0.0)
        along = np.abs(a[self.pairs + 1] - a[self.pairs])
        across = np.abs(np.diff(mean))
        m = np.median(across)
        across = across[(across > 0.8 * m) & (across < 1.25 * m)]
        return var, along, across

    def measures(self, x: np.ndarray):
        """(row spread, median mrad; pitch along rows, median mrad; pitch across rows, mrad; its relative
        spread)."""
        var, along, across = self._parts(x)
        return (float(np.median(np.sqrt(var))) * 1e3, float(np.median(along)) * 1e3, float(np.mean(across)) * 1e3,
                float(np.std(across) / np.mean(across)))

    def cost(self, x: np.ndarray) -> float:
        parts = self._parts(x)
        if parts is None or len(parts[2]) < 2:
            return 1e12
        var, along, across = parts
        # Rows at one height each (mean variance, mrad^2), pixels equally spaced along and across them.
        return float(np.mean(var) / 1e-6 + 10 * np.var(along) / np.mean(along) ** 2 +
                     100 * np.var(across) / np.mean(across) ** 2)

    def fitted_T(self, x: np.ndarray) -> np.ndarray:
        # Camera point c = R (q0 - t), q0 = T^-1 p: p = T (R^T c + t).
        M = np.eye(4)
        M[:3, :3] = rotation(x[:3]).T
        M[:3, 3] = x[3:]
        return self.T @ M


def lattice_shift(q: np.ndarray, pitch: float):
    """Rows fix the camera's pose but for its position along its own x axis (the rows' direction), which
    moves each point's image x by dx / z: the points stay on their rows. Seen from the right position,
    every point's image x lies on the pixel lattice (a multiple of the pitch, plus one offset): the dx
    (m) and pitch (rad) that make the lattice sharpest, and its sharpness (1: every point on it)."""
    q = q[:: max(1, len(q) // 50000)]
    x, z = q[:, 0], q[:, 2]

    def sharpness(dx: float, p: float) -> float:
        return float(np.abs(np.mean(np.exp(2j * np.pi * (x - dx) / z / p))))

    best = (sharpness(0.0, pitch), 0.0, pitch)
    for dx in np.arange(-0.1, 0.1 + 1e-9, 0.0005):
        best = max(best, (sharpness(float(dx), pitch), float(dx), pitch))
    _, dx0, _ = best
    for dx in dx0 + np.arange(-0.0005, 0.0005 + 1e-9, 0.00005):
        for p in pitch * (1 + np.arange(-0.002, 0.002 + 1e-9, 0.0002)):
            best = max(best, (sharpness(float(dx), float(p)), float(dx), float(p)))
    return best[1], best[2], best[0]


def fit_pose(points: np.ndarray, T: np.ndarray, min_row_points: int, back_px: float, iterations: int):
    """The fit from rows found where the guess's image x runs back by back_px pixels: a dict with the
    measures before and after, the lattice's sharpness, shift and pitch, and the fitted T_zup_camera; None
    without 20 rows."""
    fit = RowFit(points, T, min_row_points, back_px)
    if len(fit.starts) < 20 or len(fit.pairs) < 100:
        return None
    x = np.zeros(6)
    before = fit.measures(x)
    x, _ = minimize(fit.cost, x, np.array([0.02, 0.02, 0.02, 0.03, 0.03, 0.03]), iterations)
    # The rows again, from the fitted pose (where each runs straight and forward), and the fit again.
    fit.set_rows(x, 5.0)
    if len(fit.starts) < 20 or len(fit.pairs) < 100:
        return None
    x, _ = minimize(fit.cost, x, np.array([0.005, 0.005, 0.005, 0.01, 0.01, 0.01]), iterations)
    # Along the rows: the pixel lattice.
    q = fit.camera_points(x)
    pitch0 = fit.measures(x)[2] * 1e-3
    sharp_before = float(np.abs(np.mean(np.exp(2j * np.pi * q[:, 0] / q[:, 2] / pitch0))))
    dx, pitch, sharp = lattice_shift(q, pitch0)
    if sharp >= 0.5:
        x[3:] += rotation(x[:3]).T @ np.array([dx, 0.0, 0.0])
    else:
        dx, pitch = 0.0, pitch0
    return {"rows": len(fit.starts), "before": before, "after": fit.measures(x), "sharpness_before": sharp_before,
            "sharpness": sharp, "dx": dx, "pitch": pitch, "T": fit.fitted_T(x)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cloud")
    ap.add_argument("-c", "--config", required=True, help="a configuration with the guess: input.T_zup_camera")
    ap.add_argument("-o", "--output", help="write the fitted configuration here (default: standard output)")
    ap.add_argument("--json", help="write the measures before and after here")
    ap.add_argument("--min-row-points", type=int, default=MIN_ROW_POINTS,
                    help="shorter runs are not rows (an isolated object's rows are short)")
    ap.add_argument("--iterations", type=int, default=1500, help="Nelder-Mead iterations per round (two rounds)")
    a = ap.parse_args()

    import geograsp  # after argparse: --help works without the module

    try:
        with open(a.config) as f:
            guess = json.load(f)
        T = np.array(guess["input"]["T_zup_camera"], dtype=float)
        if T.shape != (4, 4) or not np.isfinite(T).all():
            raise ValueError("input.T_zup_camera: expected a 4 x 4 matrix")
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"fit_camera_pose: {a.config}: {e}", file=sys.stderr)
        return 1
    try:
        cloud = geograsp.read_cloud(a.cloud)
    except (geograsp.Error, OSError, ValueError) as e:
        print(f"fit_camera_pose: {a.cloud}: {e}", file=sys.stderr)
        return 1
    points = np.asarray(cloud.points, dtype=float).reshape(-1, 3)
    points = points[np.isfinite(points).all(axis=1)]
    # Rows found in the guess's view where the image x runs back by 50 pixels, and by 20 (short rows:
    # an isolated object); the fit with the sharper pixel lattice (then the straighter rows) is kept.
    fits = [f for f in (fit_pose(points, T, max(2, a.min_row_points), back, a.iterations) for back in (50.0, 20.0))
            if f is not None]
    if not fits:
        print(f"fit_camera_pose: {a.cloud}: fewer than 20 rows of {a.min_row_points} points or more: "
              f"not a depth image's points in order, or the guess is far off", file=sys.stderr)
        return 1
    best = max(fits, key=lambda f: (round(f["sharpness"], 3), -f["after"][0]))
    before, after, sharp, dx, pitch = best["before"], best["after"], best["sharpness"], best["dx"], best["pitch"]
    T_fit = best["T"]
    if sharp < 0.5:
        print(f"{a.cloud}: no pixel lattice along the rows (sharpness {sharp:.2f}): the camera's position "
              f"along them is the guess's", file=sys.stderr)
    names = ("row spread (mrad, median)", "pitch along rows (mrad)", "pitch across rows (mrad)",
             "its relative spread")
    print(f"{a.cloud}: {best['rows']} rows", file=sys.stderr)
    for n, b0, b1 in zip(names, before, after):
        print(f"  {n:28s} {b0:9.4f} -> {b1:9.4f}", file=sys.stderr)
    print(f"  {'pixel lattice along rows':28s} {best['sharpness_before']:9.4f} -> {sharp:9.4f} (sharpness; "
          f"moved {dx * 1000:.1f} mm along the rows, pitch {pitch * 1e3:.4f} mrad)", file=sys.stderr)
    moved = float(np.linalg.norm(T_fit[:3, 3] - T[:3, 3]))
    turned = float(np.degrees(np.arccos(np.clip((np.trace(T[:3, :3].T @ T_fit[:3, :3]) - 1) / 2, -1, 1))))
    print(f"  camera moved {moved * 100:.1f} cm, turned {turned:.1f} degrees from the guess", file=sys.stderr)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rows": best["rows"], "before": dict(zip(names, before)), "after": dict(zip(names, after)),
                       "lattice_sharpness": sharp, "lattice_shift_m": dx,
                       "moved_m": moved, "turned_deg": turned, "T_zup_camera": T_fit.tolist()}, f, indent=1)
    if after[0] > after[2] / 3:
        print(f"fit_camera_pose: {a.cloud}: the rows stay spread by {after[0]:.3f} mrad, more than a third of a "
              f"pixel ({after[2]:.3f} mrad): the guess is too far, or the cloud is not one depth image's",
              file=sys.stderr)
        return 1
    # A pose far from the points makes any cloud look like rows of tiny pixels: a depth image's own pose
    # puts its points on a pixel lattice, pixels of a camera's size, at a camera's range.
    inv = np.linalg.inv(T_fit)
    depth = float(np.median((points @ inv[:3, :3].T + inv[:3, 3])[:, 2]))
    if sharp < 0.5 or not (0.2 <= after[2] <= 20.0) or not (0.05 <= depth <= 20.0):
        print(f"fit_camera_pose: {a.cloud}: no camera found (pixel lattice sharpness {sharp:.2f}, pixels "
              f"{after[2]:.3f} mrad, points {depth:.2f} m away): the guess is too far, or the cloud is not one "
              f"depth image's", file=sys.stderr)
        return 1
    out = {k: v for k, v in guess.items() if k != "input"}
    out["input"] = dict(guess["input"])
    out["input"]["T_zup_camera"] = [[round(float(v), 6) for v in row] for row in T_fit]
    text = json.dumps(out, indent=2) + "\n"
    if a.output:
        with open(a.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
