//! Scene builders shared by the engine's integration tests.
#![allow(dead_code, clippy::unwrap_used)]

use linkbots_sim::scene::{LinkbotSpec, Scene, Wall};

/// A chain with the given angles (degrees) at `pos`, heading `heading_deg`.
pub fn chain(n: usize, theta_c: f64, alpha_s: f64, pos: [f64; 2], heading_deg: f64) -> LinkbotSpec {
    LinkbotSpec {
        n,
        theta_c: theta_c.to_radians(),
        alpha_s: alpha_s.to_radians(),
        x: pos[0],
        y: pos[1],
        heading: heading_deg.to_radians(),
        ..LinkbotSpec::default_chain()
    }
}

/// One free bot.
pub fn free_bot_scene(duration: f64) -> Scene {
    let mut s = Scene::empty("free-bot");
    s.linkbots.push(LinkbotSpec::free_bot(0.0, 0.0, 0.0));
    s.integrator.duration = duration;
    s
}

/// An N = 7 chain heading +y toward a wall at y = 0.
pub fn wall_scene(theta_c: f64, alpha_s: f64, duration: f64) -> Scene {
    let mut s = Scene::empty("wall");
    s.linkbots
        .push(chain(7, theta_c, alpha_s, [0.0, -3.0], 90.0));
    s.walls.push(Wall::Segment {
        a: [-200.0, 0.0],
        b: [200.0, 0.0],
    });
    s.integrator.duration = duration;
    s
}
