//! The whole scene document: top-level keys, the integrator, physics and paper tables, then
//! every chain, free bot, wall and object, and the checks that span tables.

use crate::field::FieldPath;
use crate::read::{Cx, section_keys, wrong_type};
use crate::{Problem, SceneError};
use linkbots_sim::params::{Fields, Section};
use linkbots_sim::scene::{
    ClosingWalls, Increments, Jitter, LinkbotSpec, NotchForm, Scene, Scheme,
};
use toml::{Table, Value};

/// Keys allowed at the top of a scene file.
const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "integrator",
    "physics",
    "paper",
    "linkbot",
    "bot",
    "wall",
    "object",
];

impl Cx<'_> {
    pub(crate) fn scene(&mut self, root: &Table, name: &str) -> Result<Scene, SceneError> {
        self.unknown_keys(
            root,
            TOP_KEYS,
            &FieldPath {
                table: None,
                index: None,
                key: None,
            },
        )?;
        let mut scene = Scene::empty(
            self.string(root, "name", &FieldPath::top(""))?
                .unwrap_or(name),
        );
        if let Some(t) = self.subtable(root, "integrator")? {
            let at = FieldPath::table("integrator");
            self.unknown_keys(
                t,
                &[
                    "scheme",
                    "dt",
                    "duration",
                    "record_every",
                    "substeps",
                    "increments",
                    "closing_walls",
                ],
                &at,
            )?;
            let it = &mut scene.integrator;
            it.scheme = self.choice(t, "scheme", &Scheme::ALL, Scheme::Consistent, &at)?;
            it.increments =
                self.choice(t, "increments", &Increments::ALL, Increments::Normal, &at)?;
            it.closing_walls = self.choice(
                t,
                "closing_walls",
                &ClosingWalls::ALL,
                ClosingWalls::On,
                &at,
            )?;
            it.set_all(|s| self.param(t, s, &at))?;
        }
        if let Some(t) = self.subtable(root, "physics")? {
            let at = FieldPath::table("physics");
            let mut keys = section_keys(Section::Physics);
            keys.push("notch_form");
            self.unknown_keys(t, &keys, &at)?;
            let ph = &mut scene.physics;
            ph.set_all(|s| self.param(t, s, &at))?;
            ph.notch_form = self.choice(
                t,
                "notch_form",
                &[
                    ("literal", NotchForm::Literal),
                    ("continuous", NotchForm::Continuous),
                ],
                NotchForm::Continuous,
                &at,
            )?;
        }
        if let Some(t) = self.subtable(root, "paper")? {
            let at = FieldPath::table("paper");
            self.unknown_keys(t, &section_keys(Section::Paper), &at)?;
            scene.paper.set_all(|s| self.param(t, s, &at))?;
        }
        let d = scene.physics.d;
        for (i, t) in self
            .array_of_tables(root, "linkbot")?
            .into_iter()
            .enumerate()
        {
            let ch = self.linkbot(t, i, d)?;
            scene.linkbots.push(ch);
        }
        for (i, t) in self.array_of_tables(root, "bot")?.into_iter().enumerate() {
            let at = FieldPath::item("bot", i, "");
            self.unknown_keys(t, &["position", "heading", "jitter"], &at)?;
            let (pos, heading, jitter) = self.placement(t, &at)?;
            let mut b = LinkbotSpec::free_bot(pos[0], pos[1], heading);
            b.jitter = jitter;
            scene.linkbots.push(b);
        }
        for (i, t) in self.array_of_tables(root, "wall")?.into_iter().enumerate() {
            scene.walls.extend(self.wall(t, i)?);
        }
        for (i, t) in self
            .array_of_tables(root, "object")?
            .into_iter()
            .enumerate()
        {
            scene.objects.push(self.object(t, i)?);
        }
        // The barrier must switch off when a joint's windows are aligned, or it never vanishes
        // and flips sign at delta = 0: the onset must stay below every joint's half-width sum.
        for (i, ch) in scene.linkbots.iter().enumerate().filter(|(_, c)| c.n > 1) {
            let limit = if ch.n > 3 {
                ch.theta_c.min(ch.theta_s)
            } else {
                ch.theta_c
            };
            if scene.physics.notch_onset >= limit {
                return Err(self.err(
                    &FieldPath::key("physics", "notch_onset"),
                    Problem::NotchOnsetTooWide {
                        onset_deg: scene.physics.notch_onset.to_degrees(),
                        chain: i,
                        limit_deg: limit.to_degrees(),
                    },
                ));
            }
        }
        if scene.linkbots.is_empty() {
            return Err(self.err(&FieldPath::top("linkbot"), Problem::NoBots));
        }
        Ok(scene)
    }

    pub(crate) fn placement(
        &self,
        t: &Table,
        at: &FieldPath,
    ) -> Result<([f64; 2], f64, Jitter), SceneError> {
        let mut p = at.clone();
        p.key = Some("position".into());
        let pos = match t.get("position") {
            Some(v) => self.point(v, &p)?,
            None => [0.0, 0.0],
        };
        let heading = self
            .ranged(t, "heading", 90.0, (-360.0, 360.0), "deg", at)?
            .to_radians();
        let jitter = self.jitter(t, at)?;
        Ok((pos, heading, jitter))
    }

    pub(crate) fn jitter(&self, t: &Table, at: &FieldPath) -> Result<Jitter, SceneError> {
        let mut jp = at.clone();
        jp.key = Some("jitter".into());
        match t.get("jitter") {
            None => Ok(Jitter::default()),
            Some(Value::Table(j)) => {
                self.unknown_keys(j, &["position", "heading", "shape"], &jp)?;
                Ok(Jitter {
                    position: self.ranged(j, "position", 0.0, (0.0, 100.0), "cm", &jp)?,
                    heading: self
                        .ranged(j, "heading", 0.0, (0.0, 180.0), "deg", &jp)?
                        .to_radians(),
                    shape: self
                        .ranged(j, "shape", 0.0, (0.0, 90.0), "deg", &jp)?
                        .to_radians(),
                })
            }
            Some(other) => Err(self.err(
                &jp,
                wrong_type("a table { position, heading, shape }", other.type_str()),
            )),
        }
    }
}
