//! The standard benchmark scenes, built in code so benchmarks need no files.
//!
//! Same set in `linkbots bench` and the criterion bench in `benches/step.rs`: a free bot, N = 7
//! free, at a wall and with a disc, N = 3 and N = 31 at a wall, two and ten link-bots at a wall.

use crate::scene::{LinkbotSpec, ObjectSpec, Scene, Wall};

fn chain(n: usize, pos: [f64; 2]) -> LinkbotSpec {
    LinkbotSpec {
        n,
        x: pos[0],
        y: pos[1],
        ..LinkbotSpec::default_chain()
    }
}

fn wall() -> Wall {
    Wall::Segment {
        a: [-1.0e3, 0.0],
        b: [1.0e3, 0.0],
    }
}

/// A standard scene of N = `n` chains at `starts` heading toward the wall at y = 0.
fn at_wall(name: &'static str, n: usize, starts: &[[f64; 2]]) -> (&'static str, Scene) {
    let mut s = Scene::empty(name);
    for &p in starts {
        s.linkbots.push(chain(n, p));
    }
    s.walls.push(wall());
    (name, s)
}

/// (name, scene) for every standard scene.
pub fn standard_scenes() -> Vec<(&'static str, Scene)> {
    let mut out = Vec::new();
    let mut s = Scene::empty("free-bot");
    s.linkbots.push(LinkbotSpec::free_bot(0.0, 0.0, 0.0));
    out.push(("free-bot", s));
    let mut s = Scene::empty("n7-free");
    s.linkbots.push(chain(7, [0.0, 0.0]));
    out.push(("n7-free", s));
    out.push(at_wall("n7-wall", 7, &[[0.0, -1.5]]));
    let mut s = Scene::empty("n7-disc");
    s.linkbots.push(chain(7, [0.0, -3.5]));
    s.objects.push(ObjectSpec::disc(0.0, 0.0, 2.0, 0.5));
    out.push(("n7-disc", s));
    out.push(at_wall("n3-wall", 3, &[[0.0, -1.5]]));
    out.push(at_wall("n31-wall", 31, &[[0.0, -1.5]]));
    out.push(at_wall("two-linkbots", 7, &[[0.0, -1.5], [12.0, -1.5]]));
    // Ten chains side by side at one wall, 12 cm apart: inter-chain sterics through the
    // neighbour list, so the cost per bot-step should not grow with the number of chains.
    let ten: Vec<[f64; 2]> = (0..10).map(|k| [12.0 * k as f64, -1.5]).collect();
    out.push(at_wall("ten-linkbots", 7, &ten));
    out
}
