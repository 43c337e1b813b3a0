"""An independent checker for planner output (paths and trees), numpy only.

It shares no code with the planner: it reads the map's arrays and the robot's numbers
and re-derives everything (unicycle arcs, footprint geometry, collisions) itself, so a
bug in the Rust core cannot hide behind the same bug here.

Conventions (docs/INTERFACES.md): state = (x, y, theta, v, omega); a control
(v, omega, duration) is held constant over the segment, so the state at the end of a
segment carries that control's v and omega. A bicycle's state has a sixth column, the
steering angle phi, and its control is (v, phi, duration): the rear axle then follows
the arc of turn rate v·tan(phi)/wheelbase, which this checker derives itself. A car towing
a trailer has a seventh column, the trailer's heading beta; the checker integrates
beta' = (v / hitch)·sin(theta − beta) on its own (RK4, with x, y and theta), holds the
hitch angle within the jack-knife limit and sweeps the trailer's body, its axle `hitch`
behind the car's rear axle. Touching an obstacle (distance exactly 0) is not a collision;
overlapping it by any amount is.
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from mtrrt.maps import MapData
    from mtrrt.problem import Robot

START_TOL = 1e-9
END_TOL = 1e-6
SLACK = 1e-9
MAX_ARC_STEP = 0.05  # map units of travel between collision samples
MAX_TURN_STEP = 0.01  # radians of heading between collision samples
MIN_SAMPLES = 20
CHUNK = 8192  # samples per vectorised collision batch (bounds memory)


def wrap_angle(a: np.ndarray | float) -> np.ndarray:
    """Angle difference folded into [-pi, pi)."""
    return (np.asarray(a, dtype=np.float64) + math.pi) % (2 * math.pi) - math.pi


def arc_end(state: np.ndarray, v: np.ndarray, omega: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Exact unicycle motion from (x, y, theta) under constant (v, omega) for time t.

    The chord has length v t sinc(omega t / 2) and leaves at the mid-arc heading; this
    form has no 1/omega, so it is exact and stable for omega -> 0 too.
    """
    state = np.asarray(state, dtype=np.float64)
    x, y, th = state[..., 0], state[..., 1], state[..., 2]
    half = np.asarray(omega) * t / 2
    chord = np.asarray(v) * t * np.sinc(half / math.pi)  # np.sinc(u) = sin(pi u)/(pi u)
    mid = th + half
    return np.stack([x + chord * np.cos(mid), y + chord * np.sin(mid), th + 2 * half], axis=-1)


def rk4_end(state: np.ndarray, v: np.ndarray, omega: np.ndarray, t: np.ndarray, steps: int = 1000) -> np.ndarray:
    """The same motion by classical Runge-Kutta, to cross-check `arc_end`."""
    s = np.array(state, dtype=np.float64)[..., :3]
    v, omega = np.asarray(v, dtype=np.float64), np.asarray(omega, dtype=np.float64)
    h = np.asarray(t, dtype=np.float64) / steps

    def f(q: np.ndarray) -> np.ndarray:
        return np.stack([v * np.cos(q[..., 2]), v * np.sin(q[..., 2]), np.broadcast_to(omega, q[..., 2].shape)], -1)

    hh = h[..., None]
    for _ in range(steps):
        k1 = f(s)
        k2 = f(s + hh / 2 * k1)
        k3 = f(s + hh / 2 * k2)
        k4 = f(s + hh * k3)
        s = s + hh / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return s


# ---------------------------------------------------------------- footprint geometry


def _body_polygon(robot: Robot) -> np.ndarray | None:
    """Counter-clockwise body-frame polygon, or None for a disk."""
    fp = robot.footprint
    if fp.kind == "disk":
        return None
    if fp.kind == "rectangle":
        hl, hw = fp.length / 2, fp.width / 2
        return np.array([[hl, -hw], [hl, hw], [-hl, hw], [-hl, -hw]], dtype=np.float64)
    poly = np.array(fp.vertices, dtype=np.float64)
    area2 = np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    return poly if area2 > 0 else poly[::-1]


def _place(body: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """World vertices (S, K, 2) of the body polygon at each pose (x, y, theta)."""
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    x = poses[:, 0:1] + c * body[None, :, 0] - s * body[None, :, 1]
    y = poses[:, 1:2] + s * body[None, :, 0] + c * body[None, :, 1]
    return np.stack([x, y], axis=-1)


def _normals(poly: np.ndarray) -> np.ndarray:
    e = np.roll(poly, -1, axis=-2) - poly
    return np.stack([e[..., 1], -e[..., 0]], axis=-1)


def _sat_overlap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Interiors of convex polygons a[p] (P, Ka, 2) and b[p] (P, Kb, 2) overlap (separating axis test)."""
    axes = np.concatenate([_normals(a), _normals(b)], axis=1)
    pa = np.einsum("pad,pkd->pak", axes, a)
    pb = np.einsum("pad,pkd->pak", axes, b)
    separated = (pa.max(-1) <= pb.min(-1)) | (pb.max(-1) <= pa.min(-1))
    return ~separated.any(-1)


def _disk_polygon_overlap(centre: np.ndarray, radius: np.ndarray | float, poly: np.ndarray) -> np.ndarray:
    """Disk (P, 2), radius overlaps convex CCW polygon (P, K, 2): centre inside or an edge nearer than r."""
    e = np.roll(poly, -1, axis=1) - poly
    w = centre[:, None, :] - poly
    t = np.clip(np.sum(w * e, -1) / np.sum(e * e, -1), 0.0, 1.0)
    d2 = np.sum((w - t[..., None] * e) ** 2, -1).min(-1)
    inside = np.all(e[..., 0] * w[..., 1] - e[..., 1] * w[..., 0] > 0, axis=-1)
    return inside | (d2 < np.asarray(radius) ** 2)


def _raster_hits(
    occ: np.ndarray, res: float, origin: tuple[float, float], robot: Robot, body: np.ndarray | None, poses: np.ndarray
) -> np.ndarray:
    """Footprint overlaps an occupied pixel square; works in pixel units (y up)."""
    rows, cols = occ.shape
    u = (poses[:, 0] - origin[0]) / res
    w = (poses[:, 1] - origin[1]) / res
    if body is None:
        rp = robot.footprint.radius / res
        lo_u, lo_w, hi_u, hi_w = u - rp, w - rp, u + rp, w + rp
    else:
        verts = _place(body / res, np.stack([u, w, poses[:, 2]], axis=1))
        lo_u, lo_w = verts[..., 0].min(1), verts[..., 1].min(1)
        hi_u, hi_w = verts[..., 0].max(1), verts[..., 1].max(1)
    n = math.ceil(float(np.max(np.maximum(hi_u - lo_u, hi_w - lo_w), initial=0.0))) + 2
    off = np.arange(n)
    j = np.floor(lo_u).astype(np.int64)[:, None, None] + off[None, None, :]  # column
    k = np.floor(lo_w).astype(np.int64)[:, None, None] + off[None, :, None]  # row counted from the bottom
    inside = (j >= 0) & (j < cols) & (k >= 0) & (k < rows)
    occupied = occ[np.clip(rows - 1 - k, 0, rows - 1), np.clip(j, 0, cols - 1)] & inside
    if body is None:
        dx = np.clip(u[:, None, None], j, j + 1) - u[:, None, None]
        dy = np.clip(w[:, None, None], k, k + 1) - w[:, None, None]
        return np.any(occupied & (dx * dx + dy * dy < rp * rp), axis=(1, 2))
    # Only occupied squares whose box overlaps the footprint's box need the full test.
    occupied &= (j + 1 > lo_u[:, None, None]) & (j < hi_u[:, None, None])
    occupied &= (k + 1 > lo_w[:, None, None]) & (k < hi_w[:, None, None])
    s, kk, jj = np.nonzero(occupied)
    hits = np.zeros(len(poses), dtype=bool)
    if len(s):
        x0, y0 = j[s, 0, jj].astype(np.float64), k[s, kk, 0].astype(np.float64)
        squares = np.stack(
            [
                np.stack([x0, y0], -1),
                np.stack([x0 + 1, y0], -1),
                np.stack([x0 + 1, y0 + 1], -1),
                np.stack([x0, y0 + 1], -1),
            ],
            axis=1,
        )
        hits[s[_sat_overlap(verts[s], squares)]] = True
    return hits


def _convex_parts(poly: np.ndarray) -> list[np.ndarray]:
    """A convex polygon as itself; a simple non-convex one as triangles by ear clipping (this
    checker's own, sharing no code with the core). Their union is the polygon, so overlapping
    the polygon's interior is overlapping some part's interior."""
    p = [tuple(v) for v in np.asarray(poly, dtype=np.float64)]
    area2 = sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(p, p[1:] + p[:1], strict=True))
    if area2 < 0:
        p.reverse()

    def cross(o: tuple, a: tuple, b: tuple) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    n = len(p)
    if all(cross(p[i - 1], p[i], p[(i + 1) % n]) > 0 for i in range(n)):
        return [np.array(p)]
    parts, idx = [], list(range(n))
    while len(idx) > 3:
        m = len(idx)
        for k in range(m):
            a, b, c = p[idx[k - 1]], p[idx[k]], p[idx[(k + 1) % m]]
            if cross(a, b, c) <= 0:
                continue
            inside = any(
                q not in (a, b, c) and cross(a, b, q) >= 0 and cross(b, c, q) >= 0 and cross(c, a, q) >= 0
                for q in (p[j] for j in idx)
            )
            if not inside:
                parts.append(np.array([a, b, c]))
                del idx[k]
                break
        else:
            raise ValueError(f"cannot triangulate {poly!r}")
    parts.append(np.array([p[j] for j in idx]))
    return parts


def _shape_hits(map: MapData, robot: Robot, body: np.ndarray | None, poses: np.ndarray) -> np.ndarray:
    """Footprint overlaps a vector obstacle (rectangle, circle or convex polygon)."""
    hits = np.zeros(len(poses), dtype=bool)
    centre = poses[:, :2]
    if body is None:
        r = robot.footprint.radius
        lo, hi = centre - r, centre + r
    else:
        verts = _place(body, poses)
        lo, hi = verts.min(1), verts.max(1)
    rect_polys = [np.array([[a, b], [c, b], [c, d], [a, d]], dtype=np.float64) for a, b, c, d in map.rectangles]
    parts = [part for p in map.polygons for part in _convex_parts(p)]
    for poly in rect_polys + parts:
        near = np.nonzero(np.all(hi > poly.min(0), 1) & np.all(lo < poly.max(0), 1) & ~hits)[0]
        if not len(near):
            continue
        stacked = np.broadcast_to(poly, (len(near), *poly.shape))
        if body is None:
            hits[near[_disk_polygon_overlap(centre[near], r, stacked)]] = True
        else:
            hits[near[_sat_overlap(verts[near], stacked)]] = True
    for cx, cy, cr in map.circles:
        near = np.nonzero(np.all(hi > (cx - cr, cy - cr), 1) & np.all(lo < (cx + cr, cy + cr), 1) & ~hits)[0]
        if not len(near):
            continue
        if body is None:
            d2 = (centre[near, 0] - cx) ** 2 + (centre[near, 1] - cy) ** 2
            hits[near[d2 < (r + cr) ** 2]] = True
        else:
            pts = np.broadcast_to(np.array([cx, cy]), (len(near), 2))
            hits[near[_disk_polygon_overlap(pts, cr, verts[near])]] = True
    return hits


def collision_mask(map: MapData, robot: Robot, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For poses (S, 3): (overlaps an obstacle, leaves the map bounds), each (S,) bool."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    body = _body_polygon(robot)
    xmin, ymin = map.origin
    xmax, ymax = xmin + map.width, ymin + map.height
    hit = np.zeros(len(poses), dtype=bool)
    out = np.zeros(len(poses), dtype=bool)
    for a in range(0, len(poses), CHUNK):
        chunk = poses[a : a + CHUNK]
        if body is None:
            r = robot.footprint.radius
            lo, hi = chunk[:, :2] - r, chunk[:, :2] + r
        else:
            verts = _place(body, chunk)
            lo, hi = verts.min(1), verts.max(1)
        out[a : a + CHUNK] = np.any(lo < (xmin - SLACK, ymin - SLACK), 1) | np.any(hi > (xmax + SLACK, ymax + SLACK), 1)
        if map.occupancy is not None:
            hit[a : a + CHUNK] |= _raster_hits(map.occupancy, map.resolution, map.origin, robot, body, chunk)
        hit[a : a + CHUNK] |= _shape_hits(map, robot, body, chunk)
    return hit, out


def _sample_counts(length: np.ndarray, turn: np.ndarray) -> np.ndarray:
    steps = np.maximum.reduce(
        [
            np.full(length.shape, MIN_SAMPLES),
            np.ceil(np.abs(length) / MAX_ARC_STEP),
            np.ceil(np.abs(turn) / MAX_TURN_STEP),
        ]
    )
    return steps.astype(np.int64) + 1


def _fractions(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Edge index and fraction in [0, 1] (both ends included) of every sample."""
    edge = np.repeat(np.arange(len(counts)), counts)
    first = np.repeat(np.cumsum(counts) - counts, counts)
    return edge, (np.arange(counts.sum()) - first) / (counts[edge] - 1)


def _collision_messages(
    map: MapData, robot: Robot, poses: np.ndarray, edge: np.ndarray, frac: np.ndarray, label: str
) -> list[str]:
    hit, out = collision_mask(map, robot, poses)
    messages = []
    for mask, what in ((hit, "collides with an obstacle"), (out, "leaves the map bounds")):
        if not mask.any():
            continue
        idx = np.nonzero(mask)[0]
        firsts = idx[np.unique(edge[idx], return_index=True)[1]]
        for i in firsts:
            x, y, th = poses[i]
            messages.append(
                f"{label} {edge[i]}: footprint {what} at fraction {frac[i]:.4f}, pose ({x:.4f}, {y:.4f}, {th:.4f})"
            )
    return messages


def _fmt(values: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.9g}" for v in values) + ")"


def _limit_messages(robot: Robot, v: np.ndarray, omega: np.ndarray, labels: list[str]) -> list[str]:
    messages = []
    for lab, vi, wi in zip(labels, v, omega, strict=False):
        if not robot.v_min - SLACK <= vi <= robot.v_max + SLACK:
            messages.append(f"{lab}: v = {vi:.9g} outside [v_min, v_max] = [{robot.v_min:g}, {robot.v_max:g}]")
        if abs(wi) > robot.omega_max + SLACK:
            messages.append(f"{lab}: |omega| = {abs(wi):.9g} exceeds omega_max = {robot.omega_max:g}")
    return messages


def _accel_messages(robot: Robot, before: np.ndarray, after: np.ndarray, labels: list[str]) -> list[str]:
    messages = []
    dv, dw = np.abs(after[:, 0] - before[:, 0]), np.abs(after[:, 1] - before[:, 1])
    for lab, a, b in zip(labels, dv, dw, strict=False):
        if a > robot.a_v * robot.dt + SLACK:
            messages.append(f"{lab}: |dv| = {a:.9g} exceeds a_v * dt = {robot.a_v * robot.dt:g}")
        if b > robot.a_omega * robot.dt + SLACK:
            messages.append(f"{lab}: |d omega| = {b:.9g} exceeds a_omega * dt = {robot.a_omega * robot.dt:g}")
    return messages


def _car_state_messages(robot: Robot, states: np.ndarray, labels: list[str]) -> list[str]:
    """A bicycle's states (M, 6) against its speeds and steering lock, and their turn
    rate against the one v and phi give."""
    assert robot.wheelbase is not None and robot.steer_max is not None
    v, omega, phi = states[:, 3], states[:, 4], states[:, 5]
    want = v * np.tan(phi) / robot.wheelbase
    messages = []
    for i in np.nonzero((v < robot.v_min - SLACK) | (v > robot.v_max + SLACK))[0]:
        messages.append(f"{labels[i]}: v = {v[i]:.9g} outside [v_min, v_max] = [{robot.v_min:g}, {robot.v_max:g}]")
    for i in np.nonzero(np.abs(phi) > robot.steer_max + SLACK)[0]:
        messages.append(f"{labels[i]}: |phi| = {abs(phi[i]):.9g} exceeds steer_max = {robot.steer_max:g}")
    for i in np.nonzero(np.abs(omega - want) > SLACK * (1 + np.abs(want)))[0]:
        messages.append(f"{labels[i]}: omega = {omega[i]:.9g} is not v tan(phi) / wheelbase = {want[i]:.9g}")
    return messages


def _car_step_messages(robot: Robot, before: np.ndarray, after: np.ndarray, labels: list[str]) -> list[str]:
    """A bicycle's steps: the change of speed and of steering angle, each at most its rate x dt."""
    assert robot.steer_rate is not None
    messages = []
    for col, name, rate in ((3, "v", robot.a_v), (5, "phi", robot.steer_rate)):
        change = np.abs(after[:, col] - before[:, col])
        for i in np.nonzero(change > rate * robot.dt + SLACK)[0]:
            limit = "a_v" if name == "v" else "steer_rate"
            messages.append(f"{labels[i]}: |d {name}| = {change[i]:.9g} exceeds {limit} * dt = {rate * robot.dt:g}")
    return messages


def _steering_messages(robot: Robot, path: np.ndarray, controls: np.ndarray, labels: list[str]) -> list[str]:
    """A bicycle's path (N, 6) driven by (v, phi) controls: every state's limits, every
    step's changes, and each state holding its segment's control."""
    messages = _car_state_messages(robot, path, ["path[0]", *labels])
    for i in np.nonzero(np.any(np.abs(path[1:, [3, 5]] - controls[:, :2]) > SLACK, axis=1))[0]:
        messages.append(f"{labels[i]}: path[{i + 1}] (v, phi) differs from the control {_fmt(controls[i, :2])}")
    return messages + _car_step_messages(robot, path[:-1], path[1:], labels)


def _turn_controls(robot: Robot, path: np.ndarray, controls: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """The (v, omega, duration) each segment holds, with the model's own limit checks."""
    labels = [f"segment {i}" for i in range(len(controls))]
    if robot.model == "bicycle":
        assert robot.wheelbase is not None
        omega = controls[:, 0] * np.tan(controls[:, 1]) / robot.wheelbase
        turns = np.column_stack([controls[:, 0], omega, controls[:, 2]])
        return turns, _steering_messages(robot, path, controls, labels)
    messages = _limit_messages(robot, path[:1, 3], path[:1, 4], ["path[0]"])
    messages += _limit_messages(robot, controls[:, 0], controls[:, 1], labels)
    for i in np.nonzero(np.any(np.abs(path[1:, 3:] - controls[:, :2]) > SLACK, axis=1))[0]:
        messages.append(
            f"segment {i}: path[{i + 1}] (v, omega) = {_fmt(path[i + 1, 3:])} "
            f"differs from the control {_fmt(controls[i, :2])}"
        )
    return controls, messages + _accel_messages(robot, path[:-1, 3:], path[1:, 3:], labels)


def state_columns(robot: Robot) -> int:
    """5 for a unicycle, 6 for a car (its steering angle), 7 towing a trailer (its heading)."""
    return 5 if robot.model != "bicycle" else 6 if robot.trailer is None else 7


TRAILER_SUBSTEPS = 4  # RK4 steps between two trailer samples


def _trailer_flow(q: np.ndarray, v: np.ndarray, omega: np.ndarray, hitch: float) -> np.ndarray:
    """d/dt of (x, y, theta, beta) for a car at (v, omega) towing on `hitch`."""
    return np.stack([v * np.cos(q[:, 2]), v * np.sin(q[:, 2]), omega, v / hitch * np.sin(q[:, 2] - q[:, 3])], axis=1)


def _trailer_messages(
    map: MapData, robot: Robot, starts: np.ndarray, ends: np.ndarray, turns: np.ndarray, labels: list[str]
) -> list[str]:
    """Edges from `starts` to `ends` (E, 7) holding `turns` (E, 3: v, omega, duration): the
    trailer's heading integrated on its own lands on the end's, the hitch angle stays within
    the jack-knife limit and the trailer's body stays free, at samples along each edge."""
    t = robot.trailer
    assert t is not None
    v, omega, dt = turns[:, 0], turns[:, 1], turns[:, 2]
    samples = int(min(400, max(MIN_SAMPLES, np.max(_sample_counts(v * dt * (1 + 1 / t.hitch), omega * dt), initial=0))))
    q = starts[:, [0, 1, 2, 6]].copy()
    h = dt / (samples * TRAILER_SUBSTEPS)
    trail = [q]
    for _ in range(samples):
        for _ in range(TRAILER_SUBSTEPS):
            k1 = _trailer_flow(q, v, omega, t.hitch)
            k2 = _trailer_flow(q + 0.5 * h[:, None] * k1, v, omega, t.hitch)
            k3 = _trailer_flow(q + 0.5 * h[:, None] * k2, v, omega, t.hitch)
            k4 = _trailer_flow(q + h[:, None] * k3, v, omega, t.hitch)
            q = q + h[:, None] / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        trail.append(q)
    along = np.stack(trail, axis=1)  # (E, samples + 1, 4)
    messages = []
    for i in np.nonzero(np.abs(wrap_angle(along[:, -1, 3] - ends[:, 6])) > END_TOL)[0]:
        messages.append(f"{labels[i]}: the trailer's heading ends at {along[i, -1, 3]:.9g}, not at {ends[i, 6]:.9g}")
    psi = np.abs(wrap_angle(along[:, :, 2] - along[:, :, 3]))
    for i in np.nonzero(np.any(psi > t.jackknife + SLACK, axis=1))[0]:
        messages.append(f"{labels[i]}: hitch angle {psi[i].max():.6g} beyond the jack-knife limit {t.jackknife:g}")
    flat = along.reshape(-1, 4)
    beta = flat[:, 3]
    poses = np.column_stack([flat[:, 0] - t.hitch * np.cos(beta), flat[:, 1] - t.hitch * np.sin(beta), beta])
    hit, out = collision_mask(map, SimpleNamespace(footprint=t.footprint), poses)  # type: ignore[arg-type]
    edge = np.repeat(np.arange(len(starts)), samples + 1)
    for mask, what in ((hit, "collides with an obstacle"), (out, "leaves the map bounds")):
        for e in np.unique(edge[mask]):
            messages.append(f"{labels[e]}: the trailer's footprint {what}")
    return messages


def _trailer_edge_messages(
    map: MapData, robot: Robot, starts: np.ndarray, ends: np.ndarray, labels: list[str]
) -> list[str]:
    """`_trailer_messages` for tree edges (each end holding its (v, omega) for dt), in
    chunks that bound the integration's memory."""
    turns = np.column_stack([ends[:, 3], ends[:, 4], np.full(len(ends), robot.dt)])
    messages = []
    for a in range(0, len(ends), 256):
        cut = slice(a, a + 256)
        messages += _trailer_messages(map, robot, starts[cut], ends[cut], turns[cut], labels[cut])
    return messages


def _landing_messages(ends: np.ndarray, targets: np.ndarray, labels: list[str], names: list[str]) -> list[str]:
    messages = []
    dpos = np.hypot(ends[:, 0] - targets[:, 0], ends[:, 1] - targets[:, 1])
    dth = np.abs(wrap_angle(ends[:, 2] - targets[:, 2]))
    for i in np.nonzero((dpos > END_TOL) | (dth > END_TOL))[0]:
        messages.append(f"{labels[i]}: the arc ends at {_fmt(ends[i])}, not at {names[i]} {_fmt(targets[i, :3])}")
    return messages


def check_path(
    map: MapData,
    robot: Robot,
    path: np.ndarray,
    controls: np.ndarray,
    start: object,
    goal: Any,
) -> list[str]:
    """Every way `path` (N, 5) driven by `controls` (N-1, 3) breaks the problem; [] if valid.
    A bicycle's path is (N, 6) and its controls (v, phi, duration).

    `start` may be (x, y, theta) or the full state (x, y, theta, v, omega), a bicycle's
    (x, y, theta, v, phi); with v and omega (phi) they must match path[0]'s too. `goal` is
    read by its fields only (x, y, radius, heading, heading_tolerance, speed_tolerance,
    turn_rate_tolerance): the tolerances bound the final state's heading, |v| and |omega|."""
    path = np.asarray(path, dtype=np.float64)
    controls = np.asarray(controls, dtype=np.float64)
    columns = state_columns(robot)
    if path.ndim != 2 or path.shape[1] != columns or len(path) < 1:
        return [f"path must have shape (N >= 1, {columns}), got {path.shape}"]
    if controls.shape != (len(path) - 1, 3):
        return [f"controls must have shape ({len(path) - 1}, 3), got {controls.shape}"]
    if not (np.isfinite(path).all() and np.isfinite(controls).all()):
        return ["path or controls contain non-finite values"]
    messages = _start_messages(path, start)
    turns, limits = _turn_controls(robot, path, controls)
    messages += limits
    m = len(controls)
    if m:
        labels = [f"segment {i}" for i in range(m)]
        for i in np.nonzero(np.abs(controls[:, 2] - robot.dt) > SLACK)[0]:
            messages.append(f"segment {i}: duration {controls[i, 2]:.9g} != dt {robot.dt:g}")
        controls = turns
        ends = arc_end(path[:-1, :3], controls[:, 0], controls[:, 1], controls[:, 2])
        messages += _landing_messages(ends, path[1:], labels, [f"path[{i + 1}]" for i in range(m)])
        counts = _sample_counts(controls[:, 0] * controls[:, 2], controls[:, 1] * controls[:, 2])
        edge, frac = _fractions(counts)
        poses = arc_end(path[edge, :3], controls[edge, 0], controls[edge, 1], frac * controls[edge, 2])
        messages += _collision_messages(map, robot, poses, edge, frac, "segment")
        if robot.trailer is not None:
            messages += _trailer_messages(map, robot, path[:-1], path[1:], controls, labels)
    else:
        messages += _collision_messages(map, robot, path[:, :3], np.zeros(1, dtype=np.int64), np.zeros(1), "state")
        if robot.trailer is not None:
            still = np.array([[0.0, 0.0, robot.dt]])
            messages += _trailer_messages(map, robot, path, path, still, ["state 0"])
    return messages + _goal_messages(path[-1], goal)


def _start_messages(path: np.ndarray, start: object) -> list[str]:
    """path[0] against the start: its pose, and (v, omega) or a bicycle's (v, phi) for a
    full state."""
    messages = []
    s = np.asarray(start, dtype=np.float64)
    if np.max(np.abs(path[0, :2] - s[:2])) > START_TOL or abs(wrap_angle(path[0, 2] - s[2])) > START_TOL:
        messages.append(f"path[0] {_fmt(path[0, :3])} does not equal start {_fmt(s)}")
    held = path[0, [3, 5]] if path.shape[1] >= 6 else path[0, 3:]
    if len(s) >= 5 and np.max(np.abs(held - s[3:5])) > START_TOL:
        messages.append(f"path[0] controls {_fmt(held)} do not equal the start's {_fmt(s[3:5])}")
    # A trailer starts straight behind the car unless the start gives its heading.
    if path.shape[1] == 7:
        beta = s[5] if len(s) == 6 else s[2]
        if abs(wrap_angle(path[0, 6] - beta)) > START_TOL:
            messages.append(f"path[0] trailer heading {path[0, 6]:.9g} does not equal the start's {beta:.9g}")
    return messages


def _goal_messages(end: np.ndarray, goal: Any) -> list[str]:
    """The final state against the goal region, field by field."""
    messages = []
    dist = float(np.hypot(end[0] - goal.x, end[1] - goal.y))
    if dist > goal.radius + SLACK:
        messages.append(
            f"goal: the path ends {dist:.6g} from the goal ({goal.x:g}, {goal.y:g}), "
            f"more than its radius {goal.radius:g}"
        )
    if goal.heading is not None:
        err = abs(float(wrap_angle(end[2] - goal.heading)))
        if err > (goal.heading_tolerance or 0.0) + SLACK:
            messages.append(
                f"goal: final heading {end[2]:.6g} is {err:.6g} from the goal heading "
                f"{goal.heading:g}, more than the tolerance {goal.heading_tolerance}"
            )
    trailer_heading = getattr(goal, "trailer_heading", None)
    if trailer_heading is not None:
        err = abs(float(wrap_angle(end[6] - trailer_heading)))
        if err > (goal.trailer_heading_tolerance or 0.0) + SLACK:
            messages.append(
                f"goal: final trailer heading {end[6]:.6g} is {err:.6g} from {trailer_heading:g}, "
                f"more than the tolerance {goal.trailer_heading_tolerance}"
            )
    for name, tol, value in (
        ("speed |v|", goal.speed_tolerance, end[3]),
        ("turn rate |omega|", goal.turn_rate_tolerance, end[4]),
    ):
        if tol is not None and abs(float(value)) > tol + SLACK:
            messages.append(f"goal: final {name} = {abs(float(value)):.6g} exceeds the tolerance {tol:g}")
    return messages


def check_tree(map: MapData, robot: Robot, nodes: np.ndarray, parents: np.ndarray, kind: str) -> list[str]:
    """Tree invariants: one root, valid acyclic parents, nodes in bounds, free edges.

    "rooted" edges are re-integrated arcs (child's v, omega held for robot.dt from the
    parent) that must land on the child and respect the limits; "heuristic" and "goal"
    edges are straight segments swept by the footprint facing along the segment, which
    is the heading the child stores (the turn at a node is not part of these trees).
    """
    if kind not in ("rooted", "heuristic", "goal"):
        raise ValueError(f"kind must be rooted, heuristic or goal, got {kind!r}")
    nodes = np.asarray(nodes, dtype=np.float64)
    parents = np.asarray(parents)
    columns = state_columns(robot)
    if nodes.ndim != 2 or nodes.shape[1] != columns:
        return [f"nodes must have shape (M, {columns}), got {nodes.shape}"]
    m = len(nodes)
    if parents.shape != (m,) or (m and not np.issubdtype(parents.dtype, np.integer)):
        return [f"parents must be an integer array of shape ({m},), got {parents.dtype} {parents.shape}"]
    if not np.isfinite(nodes).all():
        return ["nodes contain non-finite values"]
    if m == 0:
        return ["the tree has no nodes"]
    parents = parents.astype(np.int64)
    idx = np.arange(m)
    bad = (parents < -1) | (parents >= m) | (parents == idx)
    if bad.any():
        return [f"node {i}: invalid parent {parents[i]}" for i in np.nonzero(bad)[0]]
    messages = []
    roots = np.nonzero(parents == -1)[0]
    if len(roots) != 1:
        messages.append(f"a tree needs exactly one root (parent -1), got {len(roots)}: {roots[:10].tolist()}")
    # Pointer doubling: after ceil(log2 m) + 1 rounds every node points at its root unless a cycle is in the way.
    anc = np.where(parents == -1, idx, parents)
    for _ in range(max(1, math.ceil(math.log2(m))) + 1):
        anc = anc[anc]
    cyclic = parents[anc] != -1
    if cyclic.any():
        messages.append(f"parent links form a cycle through nodes {np.nonzero(cyclic)[0][:10].tolist()}")
        return messages
    xmin, ymin = map.origin
    xmax, ymax = xmin + map.width, ymin + map.height
    outside = (nodes[:, 0] < xmin) | (nodes[:, 0] > xmax) | (nodes[:, 1] < ymin) | (nodes[:, 1] > ymax)
    messages += [f"node {i} {_fmt(nodes[i, :2])} is outside the map bounds" for i in np.nonzero(outside)[0]]
    messages += _collision_messages(map, robot, nodes[roots, :3], roots, np.zeros(len(roots)), "root")
    child = np.nonzero(parents >= 0)[0]
    if not len(child):
        return messages
    par = parents[child]
    labels = [f"edge {p}->{c}" for p, c in zip(par, child, strict=False)]
    if kind == "rooted":
        if robot.model == "bicycle":
            messages += _car_state_messages(robot, nodes[child], labels)
            messages += _car_step_messages(robot, nodes[par], nodes[child], labels)
        else:
            messages += _limit_messages(robot, nodes[child, 3], nodes[child, 4], labels)
            messages += _accel_messages(robot, nodes[par, 3:], nodes[child, 3:], labels)
        v, w = nodes[child, 3], nodes[child, 4]
        ends = arc_end(nodes[par, :3], v, w, robot.dt)
        messages += _landing_messages(ends, nodes[child], labels, [f"node {c}" for c in child])
        edge, frac = _fractions(_sample_counts(v * robot.dt, w * robot.dt))
        poses = arc_end(nodes[par[edge], :3], v[edge], w[edge], frac * robot.dt)
        if robot.trailer is not None:
            messages += _trailer_edge_messages(map, robot, nodes[par], nodes[child], labels)
    else:
        delta = nodes[child, :2] - nodes[par, :2]
        along = np.arctan2(delta[:, 1], delta[:, 0])
        for i in np.nonzero(np.abs(wrap_angle(nodes[child, 2] - along)) > END_TOL)[0]:
            messages.append(
                f"{labels[i]}: node heading {nodes[child[i], 2]:.6g} is not the edge's direction {along[i]:.6g}"
            )
        edge, frac = _fractions(_sample_counts(np.hypot(delta[:, 0], delta[:, 1]), np.zeros(len(child))))
        poses = np.column_stack([nodes[par[edge], :2] + frac[:, None] * delta[edge], nodes[child[edge], 2]])
    hit, out = collision_mask(map, robot, poses)
    for mask, what in ((hit, "collides with an obstacle"), (out, "leaves the map bounds")):
        idx_bad = np.nonzero(mask)[0]
        for e in np.unique(edge[idx_bad]):
            messages.append(f"{labels[e]}: footprint {what}")
    return messages
