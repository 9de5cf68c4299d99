//! What the bots meet: `[[wall]]` segments (with gaps) and arcs, and `[[object]]` bodies.

use crate::field::FieldPath;
use crate::read::Cx;
use crate::{Problem, SceneError};
use linkbots_sim::geometry::{OBJECT_KINDS, named_shape};
use linkbots_sim::scene::{ObjectSpec, Wall};
use toml::{Table, Value};

impl Cx<'_> {
    /// One `[[wall]]` entry. A segment may have a centred `gap` (cm) at `gap_at` (fraction of
    /// its length, default 0.5): it then becomes two segments, so a gap width is one number a
    /// sweep can vary.
    pub(crate) fn wall(&self, t: &Table, i: usize) -> Result<Vec<Wall>, SceneError> {
        let at = FieldPath::item("wall", i, "");
        self.unknown_keys(t, &["segment", "arc", "gap", "gap_at"], &at)?;
        if t.get("arc").is_some() && (t.get("gap").is_some() || t.get("gap_at").is_some()) {
            return Err(self.err(&FieldPath::item("wall", i, "gap"), Problem::GapOnArc));
        }
        match (t.get("segment"), t.get("arc")) {
            (Some(Value::Array(ab)), None) if ab.len() == 2 => {
                let p = FieldPath::item("wall", i, "segment");
                let a = self.point(&ab[0], &p)?;
                let b = self.point(&ab[1], &p)?;
                if a == b {
                    return Err(self.err(&p, Problem::ZeroLengthSegment));
                }
                let len = linkbots_sim::geometry::dist2(a, b).sqrt();
                let gap = self.ranged(t, "gap", 0.0, (0.0, len), "cm", &at)?;
                let gap_at = self.ranged(t, "gap_at", 0.5, (0.0, 1.0), "-", &at)?;
                if gap == 0.0 {
                    return Ok(vec![Wall::Segment { a, b }]);
                }
                let lerp = |f: f64| [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
                let (f0, f1) = (gap_at - 0.5 * gap / len, gap_at + 0.5 * gap / len);
                if f0 < 0.0 || f1 > 1.0 {
                    return Err(self.err(
                        &FieldPath::item("wall", i, "gap"),
                        Problem::GapDoesNotFit { gap, gap_at, len },
                    ));
                }
                let mut out = Vec::new();
                if f0 > 0.0 {
                    out.push(Wall::Segment { a, b: lerp(f0) });
                }
                if f1 < 1.0 {
                    out.push(Wall::Segment { a: lerp(f1), b });
                }
                Ok(out)
            }
            (None, Some(Value::Table(arc))) => {
                let p = FieldPath::item("wall", i, "arc");
                self.unknown_keys(arc, &["center", "radius", "start", "sweep"], &p)?;
                let mut cp = p.clone();
                cp.key = Some("center".into());
                let center = match arc.get("center") {
                    Some(v) => self.point(v, &cp)?,
                    None => [0.0, 0.0],
                };
                let radius = self.ranged(arc, "radius", f64::NAN, (1e-3, 1e4), "cm", &p)?;
                if radius.is_nan() {
                    return Err(self.err(&p, Problem::ArcWithoutRadius));
                }
                let start = self.ranged(arc, "start", 0.0, (-360.0, 360.0), "deg", &p)?;
                let sweep = self.ranged(arc, "sweep", 360.0, (1e-6, 360.0), "deg", &p)?;
                Ok(vec![Wall::Arc {
                    center,
                    radius,
                    start: start.to_radians(),
                    sweep: sweep.to_radians(),
                }])
            }
            _ => Err(self.err(&at, Problem::NotAWall)),
        }
    }

    pub(crate) fn object(&self, t: &Table, i: usize) -> Result<ObjectSpec, SceneError> {
        let at = FieldPath::item("object", i, "");
        self.unknown_keys(
            t,
            &[
                "shape",
                "size",
                "aspect",
                "position",
                "angle",
                "mobility",
                "rot_mobility",
                "jitter",
            ],
            &at,
        )?;
        let kind = self.string(t, "shape", &at)?.unwrap_or("disc").to_string();
        let size = self.ranged(t, "size", 4.0, (0.1, 100.0), "cm", &at)?;
        let aspect = self.ranged(t, "aspect", 0.5, (0.05, 1.0), "-", &at)?;
        let shape = named_shape(&kind, size, aspect).ok_or_else(|| {
            self.err(
                &FieldPath::item("object", i, "shape"),
                Problem::UnknownShape {
                    shape: kind.clone(),
                    allowed: OBJECT_KINDS.iter().map(|k| k.to_string()).collect(),
                },
            )
        })?;
        let mut p = at.clone();
        p.key = Some("position".into());
        let pos = match t.get("position") {
            Some(v) => self.point(v, &p)?,
            None => [0.0, 0.0],
        };
        let angle = self
            .ranged(t, "angle", 0.0, (-360.0, 360.0), "deg", &at)?
            .to_radians();
        let jitter = self.jitter(t, &at)?;
        Ok(ObjectSpec {
            kind,
            shape,
            x: pos[0],
            y: pos[1],
            angle,
            mobility: self.ranged(t, "mobility", 0.5, (0.0, 100.0), "-", &at)?,
            rot_mobility: self.ranged(t, "rot_mobility", 1.0, (0.0, 100.0), "-", &at)?,
            jitter,
        })
    }
}
