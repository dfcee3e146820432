//! The five problem presets (the study used five, names not given [paper]).

use super::{Fitness, Term, WeightedTerm};

fn fitness(terms: Vec<(f64, Term)>) -> Fitness {
    Fitness { terms: terms.into_iter().map(|(weight, term)| WeightedTerm { weight, term }).collect() }
}

/// Jump: highest centre-of-mass height (the study's example; the default problem).
pub fn jump() -> Fitness {
    fitness(vec![(1.0, Term::MaxHeight)])
}
/// Walk: distance to the right, minus 0.5 m per second a head touches the ground.
pub fn walk() -> Fitness {
    fitness(vec![(1.0, Term::Distance { direction: 1.0 }), (-0.5, Term::NoTouch)])
}
/// Clearance: get every node as high off the ground as possible.
pub fn clearance() -> Fitness {
    fitness(vec![(1.0, Term::Clearance)])
}
/// Somersault: counter-clockwise turns, counted only when landing upright.
pub fn somersault() -> Fitness {
    fitness(vec![
        (1.0, Term::Rotation { direction: 1.0, upright_only: true, upright_tolerance: core::f64::consts::FRAC_PI_4 }),
        (-0.2, Term::NoTouch),
    ])
}
/// Leap: horizontal distance covered in the air.
pub fn leap() -> Fitness {
    fitness(vec![(1.0, Term::Leap)])
}

/// All problems as (id, name, fitness), the default first.
pub fn all() -> Vec<(&'static str, &'static str, Fitness)> {
    vec![
        ("jump", "Jump", jump()),
        ("walk", "Walk", walk()),
        ("clearance", "Clearance", clearance()),
        ("somersault", "Somersault", somersault()),
        ("leap", "Leap", leap()),
    ]
}
