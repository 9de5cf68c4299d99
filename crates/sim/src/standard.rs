//! The standard benchmark scenes, built in code so benchmarks need no files.
//!
//! Same set in `linkbots bench` and the criterion bench in `benches/step.rs`: a free bot, N = 7
//! free, at a wall and with a disc, N = 3 and N = 31 at a wall, two and ten link-bots at a wall.

use crate::scene::{LinkbotSpec, ObjectShape, ObjectSpec, Scene, Wall};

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

/// (name, scene) for every standard scene.
pub fn standard_scenes() -> Vec<(&'static str, Scene)> {
    let mut out = Vec::new();
    let mut s = Scene::empty("free-bot");
    s.linkbots.push(LinkbotSpec::free_bot(0.0, 0.0, 0.0));
    out.push(("free-bot", s));
    let mut s = Scene::empty("n7-free");
    s.linkbots.push(chain(7, [0.0, 0.0]));
    out.push(("n7-free", s));
    let mut s = Scene::empty("n7-wall");
    s.linkbots.push(chain(7, [0.0, -1.5]));
    s.walls.push(wall());
    out.push(("n7-wall", s));
    let mut s = Scene::empty("n7-disc");
    s.linkbots.push(chain(7, [0.0, -3.5]));
    s.objects.push(ObjectSpec {
        kind: "disc".into(),
        shape: ObjectShape::Disc { radius: 2.0 },
        x: 0.0,
        y: 0.0,
        angle: 0.0,
        mobility: 0.5,
        rot_mobility: 1.0,
        jitter: Default::default(),
    });
    out.push(("n7-disc", s));
    let mut s = Scene::empty("n3-wall");
    s.linkbots.push(chain(3, [0.0, -1.5]));
    s.walls.push(wall());
    out.push(("n3-wall", s));
    let mut s = Scene::empty("n31-wall");
    s.linkbots.push(chain(31, [0.0, -1.5]));
    s.walls.push(wall());
    out.push(("n31-wall", s));
    let mut s = Scene::empty("two-linkbots");
    s.linkbots.push(chain(7, [0.0, -1.5]));
    s.linkbots.push(chain(7, [12.0, -1.5]));
    s.walls.push(wall());
    out.push(("two-linkbots", s));
    // Ten chains side by side at one wall, 12 cm apart: inter-chain sterics through the
    // neighbour list, so the cost per bot-step should not grow with the number of chains.
    let mut s = Scene::empty("ten-linkbots");
    for k in 0..10 {
        s.linkbots.push(chain(7, [12.0 * k as f64, -1.5]));
    }
    s.walls.push(wall());
    out.push(("ten-linkbots", s));
    out
}
