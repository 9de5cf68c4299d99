//! The clip: one run as a sequence of frames to draw, in the plane's units (cm, s, rad), with no
//! reference to the engine or the files it came from. The command line builds clips from runs
//! (recorded or re-simulated, `linkbots_formats::replay`); the movie encoders and the HTML viewer
//! only read them, so both show exactly the same thing.

/// One chain of the run: a contiguous range of bots, linked in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Index of the chain's first bot in a frame's bot list.
    pub first: usize,
    /// Number of bots (1 for a free bot).
    pub n: usize,
    /// Index of the centre bot within the chain (its trail is drawn).
    pub centre: usize,
}

/// A passive object: its outline in its own frame, and its pose per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// Outline vertices (cm) about the object's centroid, at angle 0.
    pub outline: Vec<[f64; 2]>,
    /// Pose per frame: x, y (cm), angle (rad).
    pub pose: Vec<[f64; 3]>,
}

/// One run, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Clip {
    /// What the tile shows, e.g. "gaits point 3, seed 0".
    pub label: String,
    /// Bot diameter (cm).
    pub d: f64,
    /// The chains, in bot order.
    pub chains: Vec<Chain>,
    /// Static walls as polylines (cm).
    pub walls: Vec<Vec<[f64; 2]>>,
    /// Passive objects.
    pub objects: Vec<Object>,
    /// Time of every frame (s), increasing.
    pub time: Vec<f64>,
    /// Bot centres per frame, `[frame][bot]` (cm); non-finite after a failed run's last frame.
    pub bots: Vec<Vec<[f64; 2]>>,
    /// Bot headings per frame (rad).
    pub heading: Vec<Vec<f64>>,
}

/// The plane's box a picture shows: x from `x0` to `x1`, y from `y0` to `y1` (cm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Left edge (cm).
    pub x0: f64,
    /// Right edge (cm).
    pub x1: f64,
    /// Bottom edge (cm).
    pub y0: f64,
    /// Top edge (cm).
    pub y1: f64,
}

impl Bounds {
    /// Grows the box about its centre to the aspect ratio `width / height` (pixels), so one
    /// centimetre is as many pixels along x as along y.
    pub fn with_aspect(self, width: f64, height: f64) -> Bounds {
        let (w, h) = (self.x1 - self.x0, self.y1 - self.y0);
        let (cx, cy) = ((self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0);
        let want = width / height;
        let (w, h) = if w / h < want {
            (h * want, h)
        } else {
            (w, w / want)
        };
        Bounds {
            x0: cx - w / 2.0,
            x1: cx + w / 2.0,
            y0: cy - h / 2.0,
            y1: cy + h / 2.0,
        }
    }

    /// The pixel (column, row) of a point of the plane in a `width` x `height` picture of this
    /// box: x grows to the right, y upwards (row 0 is the top). The viewer's JavaScript uses the
    /// same formula, and its browser test checks it.
    pub fn to_pixel(&self, p: [f64; 2], width: f64, height: f64) -> (f64, f64) {
        (
            (p[0] - self.x0) / (self.x1 - self.x0) * width,
            (self.y1 - p[1]) / (self.y1 - self.y0) * height,
        )
    }
}

impl Clip {
    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.time.len()
    }

    /// Frames up to the last one where every bot is finite (a failed run's tail is not drawn).
    pub fn finite_frames(&self) -> usize {
        self.bots
            .iter()
            .position(|f| f.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())))
            .unwrap_or(self.bots.len())
    }

    /// Simulated time the clip spans (s): its first to its last finite frame.
    pub fn span(&self) -> f64 {
        match self.finite_frames() {
            0 => 0.0,
            n => self.time[n - 1] - self.time[0],
        }
    }

    /// The frame shown at time `t` (s): the last finite frame recorded at or before `t`.
    pub fn frame_at(&self, t: f64) -> usize {
        let n = self.finite_frames().max(1);
        let k = self.time[..n.min(self.time.len())].partition_point(|&s| s <= t);
        k.saturating_sub(1)
    }

    /// The box around every finite bot and object position of the run, padded by two bot
    /// diameters (walls are drawn clipped to it: a 200 cm wall would shrink the run to a dot).
    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds {
            x0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y0: f64::INFINITY,
            y1: f64::NEG_INFINITY,
        };
        let mut grow = |x: f64, y: f64| {
            if x.is_finite() && y.is_finite() {
                b.x0 = b.x0.min(x);
                b.x1 = b.x1.max(x);
                b.y0 = b.y0.min(y);
                b.y1 = b.y1.max(y);
            }
        };
        let n = self.finite_frames();
        for frame in &self.bots[..n] {
            for p in frame {
                grow(p[0], p[1]);
            }
        }
        for o in &self.objects {
            let r = o
                .outline
                .iter()
                .map(|v| v[0].hypot(v[1]))
                .fold(0.0, f64::max);
            for p in o.pose.iter().take(n) {
                grow(p[0] - r, p[1] - r);
                grow(p[0] + r, p[1] + r);
            }
        }
        if !b.x0.is_finite() {
            return Bounds {
                x0: -1.0,
                x1: 1.0,
                y0: -1.0,
                y1: 1.0,
            };
        }
        let pad = 2.0 * self.d.max(0.1);
        Bounds {
            x0: b.x0 - pad,
            x1: b.x1 + pad,
            y0: b.y0 - pad,
            y1: b.y1 + pad,
        }
    }

    /// The box of the picture at frame `f` for a `width` x `height` picture: the whole run
    /// ([`Clip::bounds`]), or, when `follow` gives a window width (cm), that window centred on
    /// the mean of the frame's bots (a translating chain that walks 200 cm along a wall stays
    /// large enough to see).
    pub fn view(&self, f: usize, follow: Option<f64>, width: f64, height: f64) -> Bounds {
        let Some(win) = follow else {
            return self.bounds().with_aspect(width, height);
        };
        let frame = &self.bots[f.min(self.bots.len().saturating_sub(1))];
        let finite: Vec<&[f64; 2]> = frame
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .collect();
        let k = finite.len().max(1) as f64;
        let cx = finite.iter().map(|p| p[0]).sum::<f64>() / k;
        let cy = finite.iter().map(|p| p[1]).sum::<f64>() / k;
        let half_h = win / 2.0 * height / width;
        Bounds {
            x0: cx - win / 2.0,
            x1: cx + win / 2.0,
            y0: cy - half_h,
            y1: cy + half_h,
        }
    }

    /// A window that follows the chains when the run wanders far beyond them: `Some(width)` (cm)
    /// when the run's box is more than four times the first frame's chains (plus a bot), with the
    /// window three times the chains' size and at least 15 cm; `None` (the whole run) otherwise.
    pub fn auto_follow(&self) -> Option<f64> {
        let first = self.bots.first()?;
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in first
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
        {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
        let size = ((x1 - x0).max(y1 - y0) + self.d).max(self.d);
        let b = self.bounds();
        let extent = (b.x1 - b.x0).max(b.y1 - b.y0);
        (extent > 4.0 * size + 4.0 * self.d).then(|| (3.0 * size).max(15.0))
    }

    /// Links of the run as pairs of bot indices (consecutive bots of a chain).
    pub fn links(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.chains
            .iter()
            .flat_map(|c| (1..c.n).map(move |i| (c.first + i - 1, c.first + i)))
    }

    /// Checks the clip's arrays agree with each other (frames, bots, chains, object poses), so
    /// drawing never indexes out of range.
    pub fn check(&self) -> Result<(), String> {
        let frames = self.time.len();
        if frames == 0 {
            return Err(format!("{}: the run has no frames", self.label));
        }
        if self.bots.len() != frames || self.heading.len() != frames {
            return Err(format!(
                "{}: {} times, {} bot frames, {} heading frames",
                self.label,
                frames,
                self.bots.len(),
                self.heading.len()
            ));
        }
        let bots: usize = self.chains.iter().map(|c| c.n).sum();
        for (f, (b, h)) in self.bots.iter().zip(&self.heading).enumerate() {
            if b.len() != bots || h.len() != bots {
                return Err(format!(
                    "{}: frame {f} has {} bots and {} headings, the chains {bots}",
                    self.label,
                    b.len(),
                    h.len()
                ));
            }
        }
        if let Some(c) = self.chains.iter().find(|c| c.centre >= c.n.max(1)) {
            return Err(format!(
                "{}: a chain's centre bot {} is outside its {} bots",
                self.label, c.centre, c.n
            ));
        }
        if let Some((i, o)) = self
            .objects
            .iter()
            .enumerate()
            .find(|(_, o)| o.pose.len() != frames)
        {
            return Err(format!(
                "{}: object {i} has {} poses for {frames} frames",
                self.label,
                o.pose.len()
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_clip::walker;

    #[test]
    fn frame_at_picks_the_last_frame_at_or_before_a_time() {
        let c = walker();
        assert_eq!(c.frame_at(-1.0), 0);
        assert_eq!(c.frame_at(0.0), 0);
        assert_eq!(c.frame_at(0.74), 1);
        assert_eq!(c.frame_at(5.0), 10);
        assert_eq!(c.frame_at(99.0), 10);
        assert_eq!(c.span(), 5.0);
    }

    #[test]
    fn a_failed_tail_is_not_shown_or_bounded() {
        let mut c = walker();
        for f in 6..11 {
            c.bots[f][1] = [f64::NAN, f64::NAN];
        }
        assert_eq!(c.finite_frames(), 6);
        assert_eq!(c.frame_at(99.0), 5);
        let b = c.bounds();
        assert_eq!((b.x0, b.x1), (-2.0, 2.5 + 2.0));
    }

    #[test]
    fn pixels_keep_one_scale_and_put_y_up() {
        let b = Bounds {
            x0: 0.0,
            x1: 10.0,
            y0: 0.0,
            y1: 5.0,
        }
        .with_aspect(400.0, 400.0);
        assert_eq!((b.y0, b.y1), (-2.5, 7.5));
        let (px, py) = b.to_pixel([10.0, 7.5], 400.0, 400.0);
        assert_eq!((px, py), (400.0, 0.0));
        let (px, py) = b.to_pixel([5.0, 2.5], 400.0, 400.0);
        assert_eq!((px, py), (200.0, 200.0));
    }

    #[test]
    fn a_wandering_run_is_followed_and_a_local_one_is_not() {
        let c = walker();
        // 5 cm of walk for a 2 cm chain: shown whole.
        assert_eq!(c.auto_follow(), None);
        let mut far = walker();
        for (k, f) in far.bots.iter_mut().enumerate() {
            for p in f.iter_mut() {
                p[0] = 20.0 * k as f64;
            }
        }
        assert_eq!(far.auto_follow(), Some(15.0));
        let v = far.view(3, Some(15.0), 300.0, 150.0);
        assert_eq!((v.x0, v.x1, v.y0, v.y1), (52.5, 67.5, -2.75, 4.75));
    }

    #[test]
    fn check_catches_ragged_arrays() {
        let mut c = walker();
        assert!(c.check().is_ok());
        c.bots[3].pop();
        assert!(c.check().expect_err("an error").contains("frame 3"));
        let mut c = walker();
        c.chains[0].centre = 2;
        assert!(c.check().is_err());
    }
}
