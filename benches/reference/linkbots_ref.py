"""NumPy reference implementation of the linkbots dt-consistent model.

This is a plain, readable re-implementation of what the Rust engine (`crates/sim`) computes for
the consistent scheme with the continuous notch form, written the way a scientist would write it:
state arrays of shape (R, N) (R replicas stepped together, N bots), one function per effect, a
`step()` and a `run()`. It follows `docs/model.md` and the Rust kernels line by line:

  forces from the positions at the start of the step
    links    F_i += k_link (|r_ij| - L) r_ij/|r_ij|                  (forces.rs `links`)
    sterics  F_i -= k_steric (d - |r_ij|) r_ij/|r_ij|, every pair < d  (`sterics`)
    notch    F_k -= kappa (exp(g) - 1) dg/dr_k at every joint, g > 0    (`notch`)
  update (Euler-Maruyama, `update`)
    r   += (v0 u(phi) + F) dt + sqrt(2 D_t dt) eta
    phi += (u x F) dt / l_a + sqrt(2 D_r dt) xi
  walls: project bots closer than d/2 back out along the normal        (`walls`)
  crest: clamp each heading into its window(s), modulo pi              (`crest`, `clamp_heading`)

Units: cm, s, radians inside (scene values are given in degrees where the scene files use them).
Random numbers come from numpy's default_rng; they cannot reproduce the Rust Xoshiro streams,
so only statistics are comparable.

Only the features the two benchmark scenes need are implemented: chains and free bots, straight
wall segments. Objects, arcs and the paper's literal map are not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

PI = math.pi

# Defaults of the PARAMS table (crates/sim/src/params.rs), interface units.
DEFAULTS = dict(
    d=1.5,  # cm, bot diameter
    v0=8.0,  # cm/s
    d_t=0.02,  # cm^2/s
    d_r=2.0,  # rad^2/s
    link_rate=200.0,  # 1/s
    steric_rate=200.0,  # 1/s
    notch_rate=400.0,  # cm^2/s
    notch_onset=0.0,  # deg
    align_length=2.0,  # cm
    n=7,
    l=1.6,  # cm
    theta_c=20.0,  # deg
    theta_s=60.0,  # deg
    alpha_s=15.0,  # deg
    dt=1.0e-3,  # s
    record_every=10,  # steps
)


# --------------------------------------------------------------------------------------------
# Scene description and geometry (topology.rs)
# --------------------------------------------------------------------------------------------


@dataclass
class Chain:
    """One link-bot (n >= 3, odd) or a free bot (n = 1). Angles in degrees."""

    n: int = DEFAULTS["n"]
    l: float = DEFAULTS["l"]
    theta_c: float = DEFAULTS["theta_c"]
    theta_s: float = DEFAULTS["theta_s"]
    alpha_s: float = DEFAULTS["alpha_s"]
    x: float = 0.0
    y: float = 0.0
    heading: float = 90.0  # direction the vertex points
    inverted: tuple = ()  # link indices whose window is mirrored
    chirality: float = 1.0


@dataclass
class Scene:
    name: str
    chains: list
    walls: list = field(default_factory=list)  # segments ((ax, ay), (bx, by))
    dt: float = DEFAULTS["dt"]
    physics: dict = field(default_factory=dict)  # overrides of DEFAULTS

    def param(self, key):
        return self.physics.get(key, DEFAULTS[key])


def standard_scene(name: str) -> Scene:
    """The two standard scenes of crates/sim/src/standard.rs that this reference implements."""
    if name == "free-bot":
        # LinkbotSpec::free_bot(0, 0, 0): a single bot at the origin, heading 0 (+x).
        return Scene("free-bot", [Chain(n=1, x=0.0, y=0.0, heading=0.0)])
    if name == "n7-wall":
        # Default chain (N = 7, theta_c 20, theta_s 60, alpha_s 15, L 1.6), centre at (0, -1.5),
        # heading +y, a wall segment from (-1000, 0) to (1000, 0).
        return Scene(
            "n7-wall",
            [Chain(n=7, x=0.0, y=-1.5, heading=90.0)],
            walls=[((-1.0e3, 0.0), (1.0e3, 0.0))],
        )
    raise ValueError(f"unknown scene {name}; known: free-bot, n7-wall")


def wrap_half(a):
    """Wrap an angle difference of two crest axes into (-pi/2, pi/2] (topology.rs `wrap_half_open`)."""
    x = np.fmod(a, PI)  # same sign as a, like Rust's %
    x = np.where(x > PI / 2, x - PI, x)
    x = np.where(x <= -PI / 2, x + PI, x)
    return x


def alpha_c(ch: Chain, d: float) -> float:
    """Centre spread angle alpha_c = asin(d / 2L) + theta_c / 2 (radians)."""
    return math.asin(d / (2.0 * ch.l)) + math.radians(ch.theta_c) / 2.0


def link_window(ch: Chain, d: float, j: int):
    """Side sign s, spread alpha and width theta (radians) of link j (topology.rs `link_window`)."""
    c = (ch.n - 1) // 2
    centre_link = (j + 1 == c) or (j == c)
    s = -1.0 if j < c else 1.0
    if j in ch.inverted:
        s = -s
    s *= ch.chirality
    if centre_link:
        return s, alpha_c(ch, d), math.radians(ch.theta_c)
    return s, math.radians(ch.alpha_s), math.radians(ch.theta_s)


def neutral_positions(ch: Chain, d: float) -> np.ndarray:
    """Every link along psi = h - s (pi - alpha), walking outward from the centre bot."""
    pos = np.tile([ch.x, ch.y], (ch.n, 1)).astype(float)
    if ch.n < 2:
        return pos
    c = (ch.n - 1) // 2
    h = math.radians(ch.heading)

    def psi(j):
        s, alpha, _ = link_window(ch, d, j)
        return h - s * (PI - alpha)

    for j in range(c - 1, -1, -1):  # left arm: bot j from bot j+1
        pos[j] = pos[j + 1] + ch.l * np.array([math.cos(psi(j)), math.sin(psi(j))])
    for j in range(c, ch.n - 1):  # right arm: bot j+1 from bot j
        pos[j + 1] = pos[j] + ch.l * np.array([math.cos(psi(j)), math.sin(psi(j))])
    return pos


class Model:
    """A scene compiled into arrays: links, joints, ends, pairs and every constant."""

    def __init__(self, scene: Scene):
        self.scene = scene
        p = scene.param
        self.d = p("d")
        self.radius = self.d / 2.0
        self.v0 = p("v0")
        self.dt = scene.dt
        self.k_link = p("link_rate")
        self.k_steric = p("steric_rate")
        self.kappa = p("notch_rate")
        self.onset = math.radians(p("notch_onset"))
        self.trans_amp = math.sqrt(2.0 * p("d_t") * self.dt)
        self.rot_amp = math.sqrt(2.0 * p("d_r") * self.dt)
        self.inv_la = 1.0 / p("align_length")

        inner, outer, rest, offset, width = [], [], [], [], []
        joints, ends = [], []  # (bot, link a, link b), (bot, link)
        chain_of, pos0, phi0 = [], [], []
        base = 0
        for ci, ch in enumerate(scene.chains):
            c = (ch.n - 1) // 2
            first = len(inner)
            for j in range(ch.n - 1):
                s, alpha, theta = link_window(ch, self.d, j)
                i_in, i_out = (j + 1, j) if j < c else (j, j + 1)
                inner.append(base + i_in)
                outer.append(base + i_out)
                rest.append(ch.l)
                offset.append(s * (PI - alpha))
                width.append(theta)
            if ch.n >= 2:
                for i in range(ch.n):
                    left = first + i - 1 if i > 0 else None
                    right = first + i if i + 1 < ch.n else None
                    if left is not None and right is not None:
                        joints.append((base + i, left, right))
                    else:
                        ends.append((base + i, left if left is not None else right))
            chain_of += [ci] * ch.n
            pos0.append(neutral_positions(ch, self.d))
            phi0 += [math.radians(ch.heading)] * ch.n
            base += ch.n

        self.nbots = base
        self.nlinks = len(inner)
        self.inner = np.array(inner, dtype=int)
        self.outer = np.array(outer, dtype=int)
        self.rest = np.array(rest)
        self.offset = np.array(offset)
        self.width = np.array(width)
        self.pos0 = np.concatenate(pos0)
        self.phi0 = np.array(phi0)

        # Incidence matrix B (links x bots): +1 at the outer bot, -1 at the inner one, so the bar
        # vectors are r @ B.T and a per-link force f on the outer bot (and -f on the inner one)
        # is f @ B.
        self.B = np.zeros((self.nlinks, self.nbots))
        self.B[np.arange(self.nlinks), self.outer] = 1.0
        self.B[np.arange(self.nlinks), self.inner] = -1.0

        # Joints: the bot and its two links; D = Jb - Ja maps link window centres to differences.
        self.joint_bot = np.array([j[0] for j in joints], dtype=int)
        self.joint_a = np.array([j[1] for j in joints], dtype=int)
        self.joint_b = np.array([j[2] for j in joints], dtype=int)
        self.D = np.zeros((len(joints), self.nlinks))
        self.D[np.arange(len(joints)), self.joint_b] += 1.0
        self.D[np.arange(len(joints)), self.joint_a] -= 1.0
        self.half = 0.5 * (self.width[self.joint_a] + self.width[self.joint_b])
        self.end_bot = np.array([e[0] for e in ends], dtype=int)
        self.end_link = np.array([e[1] for e in ends], dtype=int)

        # Sterics act between every pair of bots, i != j: plan.rs splits them into same-chain
        # `pairs` and `inter_pairs`, but both run the same kernel.
        self.pair_mask = ~np.eye(base, dtype=bool)
        # Sign of the fallback direction (1, 0) for coincident bots, antisymmetric like Rust's.
        idx = np.arange(base)
        self.coincident_sign = np.sign(idx[None, :] - idx[:, None]).astype(float)

        self.walls = [(np.array(a, float), np.array(b, float)) for a, b in scene.walls]
        self.has_forces = self.nlinks > 0 or base > 1  # plan.rs `has_forces`
        self.has_crest = self.nlinks > 0


# --------------------------------------------------------------------------------------------
# Effects
# --------------------------------------------------------------------------------------------


def bars(m: Model, x, y):
    """Bar vectors inner -> outer of every link, shape (R, L) each."""
    return x @ m.B.T, y @ m.B.T


def link_forces(m: Model, x, y, fx, fy):
    """Link springs: f = k (r - L) along the bar, +f on the inner bot, -f on the outer one."""
    dx, dy = bars(m, x, y)
    r = np.hypot(dx, dy)
    safe = np.where(r > 0.0, r, 1.0)
    ux = np.where(r > 0.0, dx / safe, 1.0)
    uy = np.where(r > 0.0, dy / safe, 0.0)
    f = m.k_link * (r - m.rest)
    fx -= (f * ux) @ m.B
    fy -= (f * uy) @ m.B


def steric_forces(m: Model, x, y, fx, fy):
    """One-sided overlap springs between every pair closer than d (all pairs, not only i, i+1)."""
    dx = x[:, None, :] - x[:, :, None]  # dx[r, i, j] = x_j - x_i
    dy = y[:, None, :] - y[:, :, None]
    r2 = dx * dx + dy * dy
    close = (r2 < m.d * m.d) & m.pair_mask
    r = np.sqrt(r2)
    safe = np.where(r > 0.0, r, 1.0)
    ux = np.where(r > 0.0, dx / safe, m.coincident_sign)
    uy = np.where(r > 0.0, dy / safe, 0.0)
    f = np.where(close, m.k_steric * (m.d - r), 0.0)
    fx -= (f * ux).sum(axis=2)
    fy -= (f * uy).sum(axis=2)


def notch_forces(m: Model, x, y, fx, fy):
    """Notch barrier: at every joint whose two crest windows stopped overlapping by g > 0,
    F_k -= kappa (exp(g) - 1) dg/dr_k; dpsi/dr = (-dy, dx)/r^2 on the outer bot, minus on the
    inner one, so the force is a pure bending force."""
    dx, dy = bars(m, x, y)
    r2 = np.maximum(dx * dx + dy * dy, 1e-300)
    psi = np.arctan2(dy, dx)
    centre = psi + m.offset
    delta = wrap_half(centre @ m.D.T)  # (R, joints): c_b - c_a, modulo pi
    g = np.abs(delta) - m.half + m.onset
    mag = np.where(g > 0.0, m.kappa * np.expm1(np.maximum(g, 0.0)) * np.sign(delta), 0.0)
    # grad g = sign(delta) (grad psi_b - grad psi_a): per link coefficient -mag (as b), +mag (as a)
    coef = -(mag @ m.D)  # (R, L)
    gx, gy = -dy / r2, dx / r2  # gradient of psi w.r.t. the outer bot
    fx += (coef * gx) @ m.B
    fy += (coef * gy) @ m.B


def update(m: Model, x, y, phi, fx, fy, noise):
    """Euler-Maruyama: propulsion + forces + translational noise; heading self-aligns with the
    force at rate (u x F)/l_a and diffuses."""
    c, s = np.cos(phi), np.sin(phi)
    turn = m.inv_la * m.dt if m.has_forces else 0.0
    x += (m.v0 * c + fx) * m.dt + m.trans_amp * noise[0]
    y += (m.v0 * s + fy) * m.dt + m.trans_amp * noise[1]
    phi += turn * (c * fy - s * fx) + m.rot_amp * noise[2]


def walls(m: Model, x, y):
    """Bots closer than d/2 to a wall segment are moved out along the normal; heading untouched."""
    r = m.radius
    for a, b in m.walls:
        t = b - a
        len2 = t @ t
        u = ((x - a[0]) * t[0] + (y - a[1]) * t[1]) / len2 if len2 > 0 else np.zeros_like(x)
        u = np.clip(u, 0.0, 1.0)
        qx, qy = a[0] + u * t[0], a[1] + u * t[1]
        ex, ey = x - qx, y - qy
        d2 = ex * ex + ey * ey
        inside = d2 < r * r
        if not inside.any():
            continue
        dist = np.sqrt(d2)
        tl = max(math.sqrt(len2), 1e-300)
        on = dist <= 1e-12  # exactly on the wall: leave along its normal (-ty, tx)
        safe = np.where(on, 1.0, dist)
        nx = np.where(on, -t[1] / tl, ex / safe)
        ny = np.where(on, t[0] / tl, ey / safe)
        x[...] = np.where(inside, qx + r * nx, x)
        y[...] = np.where(inside, qy + r * ny, y)


def clamp_one(phi, ca, wa):
    """Clamp headings into one window (centre ca, width wa), crest axes modulo pi."""
    ha = 0.5 * wa
    a = wrap_half(phi - ca)
    inside = (wa >= PI) | (np.abs(a) <= ha)
    target = np.where(a > 0.0, ha, -ha)
    return np.where(inside, phi, phi + wrap_half(target - a))


def clamp_two(phi, ca, wa, cb, wb):
    """Project headings onto the intersection of two windows (modulo pi) by the smallest axis
    rotation; if the intersection is empty, go to the midpoint of the gap between them
    (crest.rs `clamp_heading`)."""
    ha, hb = 0.5 * wa, 0.5 * wb
    a = wrap_half(phi - ca)  # heading relative to window a
    delta = wrap_half(cb - ca)  # centre of window b relative to window a

    def in_a(v):
        return (wa >= PI) | (np.abs(v) <= ha)

    def in_b(v):
        return (wb >= PI) | (np.abs(wrap_half(v - delta)) <= hb)

    ok = in_a(a) & in_b(a)
    # Candidate targets: the edges of both windows that lie in the other window.
    shape = delta.shape
    cands = np.stack([np.broadcast_to(c, shape) for c in (ha, -ha, delta + hb, delta - hb)])
    exists = np.stack([np.broadcast_to(e, shape) for e in (wa < PI, wa < PI, wb < PI, wb < PI)])
    valid = exists & in_a(wrap_half(cands) * (1.0 - 1e-12)) & in_b(cands - 1e-12 * (cands - delta))
    dist = np.where(valid, np.abs(wrap_half(cands - a)), np.inf)
    best = np.argmin(dist, axis=0)  # first minimum, like the strict < in Rust
    target = np.take_along_axis(cands, best[None], axis=0)[0]
    gap_mid = np.where(delta > 0.0, 0.5 * (ha + delta - hb), 0.5 * (-ha + delta + hb))
    target = np.where(valid.any(axis=0), target, gap_mid)
    return np.where(ok, phi, phi + wrap_half(target - a))


def crest(m: Model, x, y, phi):
    """Crest limits at the current positions: joints use both windows, end bots their one."""
    dx, dy = bars(m, x, y)
    centre = np.arctan2(dy, dx) + m.offset  # (R, L)
    if len(m.joint_bot):
        ja, jb = m.joint_a, m.joint_b
        phi[:, m.joint_bot] = clamp_two(
            phi[:, m.joint_bot], centre[:, ja], m.width[ja], centre[:, jb], m.width[jb]
        )
    if len(m.end_bot):
        el = m.end_link
        phi[:, m.end_bot] = clamp_one(phi[:, m.end_bot], centre[:, el], m.width[el])


# --------------------------------------------------------------------------------------------
# Step and run
# --------------------------------------------------------------------------------------------


@dataclass
class State:
    x: np.ndarray  # (R, N) cm
    y: np.ndarray
    phi: np.ndarray  # (R, N) rad, unwrapped
    step: int = 0


def initial_state(m: Model, replicas: int) -> State:
    """Neutral shapes (no jitter: the standard scenes have none), headings clamped into windows."""
    x = np.tile(m.pos0[:, 0], (replicas, 1))
    y = np.tile(m.pos0[:, 1], (replicas, 1))
    phi = np.tile(m.phi0, (replicas, 1))
    if m.has_crest:
        crest(m, x, y, phi)
    return State(x, y, phi)


def step(m: Model, st: State, rng: np.random.Generator):
    """One step of the consistent model, in the order of Batch::step."""
    x, y, phi = st.x, st.y, st.phi
    fx = np.zeros_like(x)
    fy = np.zeros_like(y)
    if m.nlinks:
        link_forces(m, x, y, fx, fy)
    if m.nbots > 1:
        steric_forces(m, x, y, fx, fy)
    if len(m.joint_bot):
        notch_forces(m, x, y, fx, fy)
    noise = rng.standard_normal((3,) + x.shape)
    update(m, x, y, phi, fx, fy, noise)
    if m.walls:
        walls(m, x, y)
    if m.has_crest:
        crest(m, x, y, phi)
    st.step += 1


def run(scene, steps: int, replicas: int = 1, seed: int = 0, record_every: int = 10):
    """Run `replicas` copies of a scene (a Scene or a standard scene name) for `steps` steps.

    Returns (t, x, y, phi) with x, y, phi of shape (frames, R, N), recorded at step 0 and every
    `record_every` steps, and t the frame times (s).
    """
    if isinstance(scene, str):
        scene = standard_scene(scene)
    m = Model(scene)
    rng = np.random.default_rng(seed)
    st = initial_state(m, replicas)
    frames = [(st.x.copy(), st.y.copy(), st.phi.copy())]
    for k in range(1, steps + 1):
        step(m, st, rng)
        if k % record_every == 0:
            frames.append((st.x.copy(), st.y.copy(), st.phi.copy()))
    x, y, phi = (np.array(a) for a in zip(*frames))
    t = np.arange(len(frames)) * record_every * m.dt
    if not (np.isfinite(x).all() and np.isfinite(y).all() and np.isfinite(phi).all()):
        raise FloatingPointError("non-finite state")
    return t, x, y, phi


if __name__ == "__main__":
    t, x, y, phi = run("n7-wall", 2000, replicas=4, seed=1)
    print("n7-wall after 2 s, replica 0 centre bot:", x[-1, 0, 3], y[-1, 0, 3])
