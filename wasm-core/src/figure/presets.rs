//! Figure presets the app ships, each standing on the ground at t = 0.
//! Geometry is a [default] choice (the study gives Mr. Star-Man's topology only).

use super::{Figure, Rod};

const DEG: f64 = core::f64::consts::PI / 180.0;

fn rod(a: usize, b: usize, length: f64, mass: f64, angle_deg: f64, min_deg: f64, max_deg: f64) -> Rod {
    Rod { a, b, length, mass, angle: angle_deg * DEG, min: min_deg * DEG, max: max_deg * DEG }
}

/// Mr. Star-Man [paper]: five 0.6 m, 1 kg rods meeting at one hub (node 0) — head
/// (reference, pointing up), two arms, two legs. 4 joint angles, 6 nodes, 12 senses.
pub fn star_man() -> Figure {
    Figure {
        name: "Mr. Star-Man".into(),
        rods: vec![
            rod(0, 1, 0.6, 1.0, 90.0, 0.0, 0.0),        // head (reference), absolute 90°
            rod(0, 2, 0.6, 1.0, 60.0, 5.0, 175.0),      // left arm
            rod(0, 3, 0.6, 1.0, -60.0, -175.0, -5.0),   // right arm
            rod(0, 4, 0.6, 1.0, 150.0, 95.0, 175.0),    // left leg
            rod(0, 5, 0.6, 1.0, -150.0, -175.0, -95.0), // right leg
        ],
        reference: 0,
        no_touch: vec![1],
    }
}

/// Lamp: a 3-rod hopper — a heavy foot on the ground, a lower and an upper arm.
pub fn lamp() -> Figure {
    Figure {
        name: "Lamp".into(),
        rods: vec![
            rod(0, 1, 0.4, 1.5, 0.0, 0.0, 0.0),         // foot (reference), horizontal
            rod(1, 2, 0.5, 0.5, 100.0, 20.0, 160.0),    // lower arm
            rod(2, 3, 0.4, 0.5, -120.0, -160.0, -20.0), // upper arm and shade
        ],
        reference: 0,
        no_touch: vec![3],
    }
}

/// Worm: a 5-rod chain lying on the ground, reference at the tail.
pub fn worm() -> Figure {
    Figure {
        name: "Worm".into(),
        rods: (0..5)
            .map(|i| rod(i, i + 1, 0.3, 0.5, 0.0, if i == 0 { 0.0 } else { -70.0 }, if i == 0 { 0.0 } else { 70.0 }))
            .collect(),
        reference: 0,
        no_touch: vec![],
    }
}

/// Biped: torso (reference, shoulder to hip, pointing down), thighs and shins with
/// knees, two arms hanging from the shoulder. The shoulder must not touch the ground.
pub fn biped() -> Figure {
    Figure {
        name: "Biped".into(),
        rods: vec![
            rod(0, 1, 0.6, 3.0, -90.0, 0.0, 0.0),      // torso (reference): shoulder 0 → hip 1
            rod(1, 2, 0.45, 1.0, 8.0, -80.0, 70.0),    // left thigh
            rod(2, 3, 0.45, 0.6, -8.0, -140.0, 0.0),   // left shin (knee bends one way)
            rod(1, 4, 0.45, 1.0, -8.0, -80.0, 70.0),   // right thigh
            rod(4, 5, 0.45, 0.6, 8.0, -140.0, 10.0),   // right shin
            rod(0, 6, 0.5, 0.5, 10.0, -170.0, 170.0),  // left arm
            rod(0, 7, 0.5, 0.5, -10.0, -170.0, 170.0), // right arm
        ],
        reference: 0,
        no_touch: vec![0],
    }
}

/// Table: a horizontal body on two legs with knees, quadruped-ish.
pub fn table() -> Figure {
    Figure {
        name: "Table".into(),
        rods: vec![
            rod(0, 1, 0.8, 2.0, 0.0, 0.0, 0.0),         // body (reference), back 0 → front 1
            rod(0, 2, 0.35, 0.5, -90.0, -150.0, -30.0), // back thigh
            rod(2, 3, 0.35, 0.4, 0.0, -90.0, 90.0),     // back shin
            rod(1, 4, 0.35, 0.5, -90.0, -150.0, -30.0), // front thigh
            rod(4, 5, 0.35, 0.4, 0.0, -90.0, 90.0),     // front shin
        ],
        reference: 0,
        no_touch: vec![0, 1],
    }
}

/// All presets as (id, figure), the default first.
pub fn all() -> Vec<(&'static str, Figure)> {
    vec![("star-man", star_man()), ("lamp", lamp()), ("worm", worm()), ("biped", biped()), ("table", table())]
}

/// A preset by id.
pub fn by_id(id: &str) -> Option<Figure> {
    all().into_iter().find(|(i, _)| *i == id).map(|(_, f)| f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_stand_on_the_ground() {
        for (id, f) in all() {
            let topo = f.validate().unwrap_or_else(|e| panic!("{id}: {e:?}"));
            let nodes = f.initial_nodes(&topo);
            let low = nodes.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
            assert!(low.abs() < 1e-12, "{id} lowest node at {low}");
            // At least two nodes on the ground, or a rod lying on it: a stable stance.
            let touching = nodes.iter().filter(|p| p.y < 1e-9).count();
            assert!(touching >= 2, "{id} stands on {touching} nodes");
        }
        let s = star_man();
        assert_eq!((s.rods.len(), s.node_count(), s.joint_count()), (5, 6, 4));
    }
}
