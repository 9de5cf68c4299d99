//! Chain topology: which bots a link joins, each link's crest window, and the joints that notches
//! act on. Built once per scene; identical for every replica, which is what lets replicas share
//! SIMD lanes.
//!
//! Geometry (see `docs/model.md`): bots of a chain are numbered 0..N-1, the centre bot is
//! c = (N-1)/2, and link j joins bots j and j+1. Each link has an *inner* bot (closer to the
//! centre) and an *outer* bot; its bar direction psi points from inner to outer. Its crest window is
//! centred at `psi + s (pi - alpha)` with width theta, where `s = -1` on the left arm (bots < c),
//! `+1` on the right arm, flipped for an inverted link and for a mirrored chain. The centre links
//! use alpha_c = asin(d/2L) + theta_c/2 and theta_c, the side links alpha_s and theta_s.
//! Windows act on the crest's axis (modulo pi, see [`wrap_half_open`]), so a 180 deg notch imposes no
//! constraint at all, which is the paper's reading of "link angles 180 deg".

use crate::scene::{LinkbotSpec, Scene};
use std::f64::consts::PI;

/// One rigid link, with the crest window it imposes on both its bots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Global index of the bot nearer the centre.
    pub inner: usize,
    /// Global index of the bot farther from the centre.
    pub outer: usize,
    /// Rest length (cm).
    pub rest: f64,
    /// Window centre offset from the bar direction: `s (pi - alpha)` (rad).
    pub offset: f64,
    /// Window width theta (rad).
    pub width: f64,
}

/// A bot held by two links: its heading must lie in both windows, and the notch force acts when
/// the windows stop overlapping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Global bot index.
    pub bot: usize,
    /// First link (index into [`Topology::links`]).
    pub a: usize,
    /// Second link.
    pub b: usize,
}

/// An end bot, held by one link only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndBot {
    /// Global bot index.
    pub bot: usize,
    /// Its only link.
    pub link: usize,
}

/// The static structure of all chains in a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Topology {
    /// Total bots.
    pub bots: usize,
    /// First global bot index of each chain.
    pub chain_start: Vec<usize>,
    /// Bots of each chain.
    pub chain_len: Vec<usize>,
    /// Every link of every chain.
    pub links: Vec<Link>,
    /// Bots with two links.
    pub joints: Vec<Joint>,
    /// Bots with one link.
    pub ends: Vec<EndBot>,
    /// Chain index of every bot.
    pub chain_of: Vec<usize>,
}

/// Side sign and spread/width of link j of a chain.
fn link_window(ch: &LinkbotSpec, d: f64, j: usize) -> (f64, f64, f64) {
    let c = (ch.n - 1) / 2;
    let centre_link = j + 1 == c || j == c;
    let left = j < c;
    let mut s = if left { -1.0 } else { 1.0 };
    if ch.inverted.contains(&j) {
        s = -s;
    }
    s *= ch.chirality;
    let (alpha, theta) = if centre_link {
        (ch.alpha_c(d), ch.theta_c)
    } else {
        (ch.alpha_s, ch.theta_s)
    };
    (s, alpha, theta)
}

impl Topology {
    /// Builds the topology of every chain of a scene.
    pub fn new(scene: &Scene) -> Topology {
        let d = scene.physics.d;
        let mut t = Topology {
            bots: 0,
            chain_start: Vec::new(),
            chain_len: Vec::new(),
            links: Vec::new(),
            joints: Vec::new(),
            ends: Vec::new(),
            chain_of: Vec::new(),
        };
        for (ci, ch) in scene.linkbots.iter().enumerate() {
            let base = t.bots;
            t.chain_start.push(base);
            t.chain_len.push(ch.n);
            t.chain_of.extend(std::iter::repeat_n(ci, ch.n));
            t.bots += ch.n;
            if ch.n < 2 {
                continue;
            }
            let c = (ch.n - 1) / 2;
            let first_link = t.links.len();
            for j in 0..ch.n - 1 {
                let (s, alpha, theta) = link_window(ch, d, j);
                let (inner, outer) = if j < c { (j + 1, j) } else { (j, j + 1) };
                t.links.push(Link {
                    inner: base + inner,
                    outer: base + outer,
                    rest: ch.l,
                    offset: s * (PI - alpha),
                    width: theta,
                });
            }
            // Bot i sits in links i-1 and i (where they exist).
            for i in 0..ch.n {
                let left = (i > 0).then(|| first_link + i - 1);
                let right = (i + 1 < ch.n).then(|| first_link + i);
                match (left, right) {
                    (Some(a), Some(b)) => t.joints.push(Joint {
                        bot: base + i,
                        a,
                        b,
                    }),
                    (Some(link), None) | (None, Some(link)) => t.ends.push(EndBot {
                        bot: base + i,
                        link,
                    }),
                    (None, None) => {}
                }
            }
        }
        t
    }

    /// Global index of a chain's centre bot.
    pub fn centre_bot(&self, chain: usize) -> usize {
        self.chain_start[chain] + (self.chain_len[chain] - 1) / 2
    }

    /// Whether two bots are joined by a link.
    pub fn linked(&self, i: usize, j: usize) -> bool {
        self.chain_of[i] == self.chain_of[j] && i.abs_diff(j) == 1
    }
}

/// Wraps an angle into (-pi, pi].
#[inline]
pub fn wrap(a: f64) -> f64 {
    let mut x = a % (2.0 * PI);
    if x > PI {
        x -= 2.0 * PI;
    } else if x <= -PI {
        x += 2.0 * PI;
    }
    x
}

/// Wraps an angle into the half-open (-pi/2, pi/2]: the difference of two crest *axes*. Scalar,
/// with `%` and branches (initial shapes, analysis); the step's kernels use the branch-free
/// `math::wrap_half_closed`, whose range also includes -pi/2.
///
/// A crest is a cuboid sitting in a ribbon-shaped notch, so its orientation in the notch is an
/// axis, defined modulo pi; window arithmetic is done modulo pi.
#[inline]
pub fn wrap_half_open(a: f64) -> f64 {
    let h = PI / 2.0;
    let mut x = a % PI;
    if x > h {
        x -= PI;
    } else if x <= -h {
        x += PI;
    }
    x
}

/// Neutral positions of one chain: every link along the direction that centres its window on the
/// chain heading. Returns (x, y) per bot of the chain.
pub fn neutral_positions(ch: &LinkbotSpec, d: f64) -> Vec<[f64; 2]> {
    shape_positions(ch, d, |_| 0.0)
}

/// Chain positions with each link's neutral direction perturbed by `delta(j)` (rad).
pub fn shape_positions(ch: &LinkbotSpec, d: f64, delta: impl Fn(usize) -> f64) -> Vec<[f64; 2]> {
    let mut pos = vec![[ch.x, ch.y]; ch.n];
    if ch.n < 2 {
        return pos;
    }
    let c = (ch.n - 1) / 2;
    // Walk outward from the centre on each arm. A link's window is centred on the heading h when
    // psi + s (pi - alpha) = h, so its bar points along psi = h - s (pi - alpha).
    let dir = |j: usize| {
        let (s, alpha, _) = link_window(ch, d, j);
        ch.heading - s * (PI - alpha) + delta(j)
    };
    for j in (0..c).rev() {
        let psi = dir(j);
        let [x, y] = pos[j + 1];
        pos[j] = [x + ch.l * psi.cos(), y + ch.l * psi.sin()];
    }
    for j in c..ch.n - 1 {
        let psi = dir(j);
        let [x, y] = pos[j];
        pos[j + 1] = [x + ch.l * psi.cos(), y + ch.l * psi.sin()];
    }
    pos
}

/// A straight chain perpendicular to the heading, centred on the centre bot.
pub fn straight_positions(ch: &LinkbotSpec) -> Vec<[f64; 2]> {
    let c = (ch.n as f64 - 1.0) / 2.0;
    // Perpendicular to the heading, left arm on the left.
    let (px, py) = (-ch.heading.sin(), ch.heading.cos());
    (0..ch.n)
        .map(|i| {
            let t = (c - i as f64) * ch.l;
            [ch.x + t * px, ch.y + t * py]
        })
        .collect()
}

/// The V angle at the centre bot of a chain given positions (rad): the angle between the two
/// centre links.
pub fn v_angle(pos: &[[f64; 2]]) -> f64 {
    let c = (pos.len() - 1) / 2;
    let a = [pos[c - 1][0] - pos[c][0], pos[c - 1][1] - pos[c][1]];
    let b = [pos[c + 1][0] - pos[c][0], pos[c + 1][1] - pos[c][1]];
    (a[0] * b[1] - a[1] * b[0])
        .abs()
        .atan2(a[0] * b[0] + a[1] * b[1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    fn chain(n: usize, theta_c: f64, alpha_s: f64) -> LinkbotSpec {
        LinkbotSpec {
            n,
            theta_c: theta_c.to_radians(),
            alpha_s: alpha_s.to_radians(),
            ..LinkbotSpec::default_chain()
        }
    }

    #[test]
    fn neutral_v_angle_is_twice_alpha_c() {
        let d = 1.5;
        for &(tc, as_) in &[
            (20.0_f64, 15.0_f64),
            (90.0, 75.0),
            (10.0, 45.0),
            (180.0, 90.0),
        ] {
            let ch = chain(7, tc, as_);
            let pos = neutral_positions(&ch, d);
            let expect = 2.0 * ((d / (2.0 * 1.6_f64)).asin() + tc.to_radians() / 2.0);
            // The V angle is reported in [0, pi]; 2 alpha_c above pi is measured from the other side.
            let expect = if expect > PI {
                2.0 * PI - expect
            } else {
                expect
            };
            assert!((v_angle(&pos) - expect).abs() < 1e-12, "theta_c {tc}");
            // Side links make angle alpha_s with the backward heading.
            let back = [0.0, -1.0];
            let link = [pos[1][0] - pos[2][0], pos[1][1] - pos[2][1]];
            let ang = ((link[0] * back[0] + link[1] * back[1]) / 1.6).acos();
            assert!((ang - as_.to_radians()).abs() < 1e-9);
        }
    }

    #[test]
    fn centre_window_overlap_is_the_paper_breathing_range() {
        // The centre joint's windows overlap exactly while the V angle lies in
        // [2 alpha_c - theta_c, 2 alpha_c + theta_c]; the lower end is the steric minimum
        // 2 asin(d/2L) = 55.9 deg.
        let d = 1.5;
        for &tc in &[10.0_f64, 20.0, 45.0, 80.0, 90.0, 120.0] {
            let mut s = Scene::empty("t");
            s.linkbots.push(chain(3, tc, 15.0));
            let t = Topology::new(&s);
            let ch = &s.linkbots[0];
            let (lo, hi) = (
                2.0 * ch.alpha_c(d) - ch.theta_c,
                2.0 * ch.alpha_c(d) + ch.theta_c,
            );
            assert!((lo.to_degrees() - 55.9).abs() < 0.01);
            let (la, lb) = (t.links[0], t.links[1]);
            let excess = |gamma: f64| {
                // Heading +y; left link at half-angle gamma/2 from -y on the left, right mirrored.
                let psi_a = 1.5 * PI - gamma / 2.0;
                let psi_b = 1.5 * PI + gamma / 2.0;
                wrap_half_open(psi_b + lb.offset - psi_a - la.offset).abs()
                    - 0.5 * (la.width + lb.width)
            };
            assert!(excess(lo + 1e-6) < 0.0 && excess(hi - 1e-6) < 0.0);
            if tc < 90.0 {
                assert!(excess(lo - 1e-3) > 0.0, "theta_c {tc}");
                assert!(excess(hi + 1e-3) > 0.0, "theta_c {tc}");
                // Over the whole circle of signed V angles the windows overlap on exactly two
                // bands: the breathing range and, because crests are axes, the snapped-through
                // V 180 deg away (docs/model.md, "Crest axes").
                for k in 0..3600 {
                    let v = (k as f64 * 0.1).to_radians();
                    // Band membership modulo a full turn.
                    let inside = |a: f64, b: f64| {
                        [v - 2.0 * PI, v, v + 2.0 * PI]
                            .iter()
                            .any(|&w| w > a + 1e-9 && w < b - 1e-9)
                    };
                    let outside = |a: f64, b: f64| {
                        [v - 2.0 * PI, v, v + 2.0 * PI]
                            .iter()
                            .all(|&w| w < a - 1e-9 || w > b + 1e-9)
                    };
                    let g = excess(v);
                    if inside(lo, hi) || inside(lo + PI, hi + PI) {
                        assert!(g <= 1e-12, "V {} deg g {g} tc {tc}", v.to_degrees());
                    } else if outside(lo, hi) && outside(lo + PI, hi + PI) {
                        assert!(
                            g > 0.0,
                            "V {} deg g {g} tc {tc} lo {} hi {}",
                            v.to_degrees(),
                            lo.to_degrees(),
                            hi.to_degrees()
                        );
                    }
                }
            } else {
                // Two windows of at least 90 deg always share an axis: no breathing limit.
                for k in 0..360 {
                    assert!(excess((k as f64).to_radians()) <= 1e-12);
                }
            }
        }
    }

    #[test]
    fn topology_counts() {
        let mut s = Scene::empty("t");
        s.linkbots.push(chain(7, 20.0, 15.0));
        s.linkbots.push(LinkbotSpec::free_bot(5.0, 0.0, 0.0));
        s.linkbots.push(chain(3, 20.0, 15.0));
        let t = Topology::new(&s);
        assert_eq!(t.bots, 11);
        assert_eq!(t.links.len(), 6 + 2);
        assert_eq!(t.joints.len(), 5 + 1);
        assert_eq!(t.ends.len(), 4);
        assert_eq!(t.centre_bot(2), 9);
        assert!(t.linked(8, 9) && !t.linked(7, 8));
    }
}
