//! One `[[linkbot]]` chain: size, joint angles, placement or explicit positions, inverted links.

use crate::field::FieldPath;
use crate::read::{Cx, describe, section_keys, wrong_type};
use crate::{Problem, SceneError};
use linkbots_sim::params::{Fields, Section};
use linkbots_sim::scene::{LinkbotSpec, Shape};
use toml::{Table, Value};

impl Cx<'_> {
    pub(crate) fn linkbot(&self, t: &Table, i: usize, d: f64) -> Result<LinkbotSpec, SceneError> {
        let at = FieldPath::item("linkbot", i, "");
        let mut keys = section_keys(Section::Linkbot);
        keys.extend([
            "inverted",
            "position",
            "heading",
            "shape",
            "positions",
            "jitter",
        ]);
        self.unknown_keys(t, &keys, &at)?;
        // Every per-chain model parameter (n, l and the angles), from the table of specs.
        let mut params = LinkbotSpec::default_chain();
        params.set_all(|s| self.param(t, s, &at))?;
        let n = params.n;
        if n.is_multiple_of(2) {
            return Err(self.err(
                &FieldPath::item("linkbot", i, "n"),
                Problem::EvenChain { n },
            ));
        }
        let l = params.l;
        if l <= d {
            return Err(self.err(
                &FieldPath::item("linkbot", i, "l"),
                Problem::LinkTooShort { l, d },
            ));
        }
        let (pos, heading, jitter) = self.placement(t, &at)?;
        let mut shape = self
            .choice(t, "shape", &[("neutral", 0u8), ("straight", 1u8)], 0u8, &at)
            .map(|k| {
                if k == 0 {
                    Shape::Neutral
                } else {
                    Shape::Straight
                }
            })?;
        if let Some(v) = t.get("positions") {
            let p = FieldPath::item("linkbot", i, "positions");
            if t.get("shape").is_some() {
                return Err(self.err(&p, Problem::ShapeAndPositions));
            }
            let Value::Array(items) = v else {
                return Err(self.err(
                    &p,
                    wrong_type(format!("a list of {n} points [x, y] in cm"), v.type_str()),
                ));
            };
            if items.len() != n {
                return Err(self.err(
                    &p,
                    Problem::PositionCount {
                        given: items.len(),
                        n,
                    },
                ));
            }
            let pts = items
                .iter()
                .map(|q| self.point(q, &p))
                .collect::<Result<Vec<_>, _>>()?;
            if jitter.shape != 0.0 {
                return Err(self.err(
                    &FieldPath::item("linkbot", i, "jitter"),
                    Problem::ShapeJitterWithPositions,
                ));
            }
            shape = Shape::Explicit(pts);
        }
        // With explicit positions the chain's reference point is its centre bot.
        let pos = match &shape {
            Shape::Explicit(p) => p[(n - 1) / 2],
            _ => pos,
        };
        let inverted = self.inverted(t, i, n)?;
        Ok(LinkbotSpec {
            inverted,
            chirality: 1.0,
            x: pos[0],
            y: pos[1],
            heading,
            shape,
            jitter,
            ..params
        })
    }

    /// `inverted = ["left_end"]`, `["right_end"]`, or link indices `[0, 5]`.
    pub(crate) fn inverted(&self, t: &Table, i: usize, n: usize) -> Result<Vec<usize>, SceneError> {
        let at = FieldPath::item("linkbot", i, "inverted");
        let Some(v) = t.get("inverted") else {
            return Ok(Vec::new());
        };
        let Value::Array(items) = v else {
            return Err(self.err(&at, wrong_type("a list of links", v.type_str())));
        };
        items
            .iter()
            .map(|v| match v {
                Value::String(s) if s == "left_end" => Ok(0),
                Value::String(s) if s == "right_end" => Ok(n - 2),
                Value::Integer(k) if *k >= 0 && (*k as usize) < n - 1 => Ok(*k as usize),
                other => Err(self.err(
                    &at,
                    Problem::InvalidLink {
                        given: describe(other),
                        max: n - 2,
                    },
                )),
            })
            .collect()
    }
}
