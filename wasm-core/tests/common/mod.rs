//! What several integration tests share.

use evomotion_core::figure::{Figure, Rod};
use evomotion_core::rng::Rng;
use std::f64::consts::PI;

/// A random valid tree of 1–16 rods: lengths 0.05–3 m and masses 0.05–30 kg (log-uniform),
/// random joint ranges and angles, about one node in five that must not touch.
pub fn random_figure(rng: &mut Rng, name: &str) -> Figure {
    let n = 1 + rng.below(16);
    let mut rods = Vec::with_capacity(n);
    for k in 0..n {
        // Rod k joins an existing node to the new node k + 1: always a tree.
        let old = rng.below(k + 1);
        let (a, b) = if rng.chance(0.5) { (old, k + 1) } else { (k + 1, old) };
        let lo = rng.range(-PI, PI - 0.01);
        let hi = rng.range(lo, (lo + 2.0 * PI).min(PI + 2.0));
        rods.push(Rod {
            a,
            b,
            length: libm::exp(rng.range(libm::log(0.05), libm::log(3.0))),
            mass: libm::exp(rng.range(libm::log(0.05), libm::log(30.0))),
            angle: rng.range(lo, hi),
            min: lo,
            max: hi,
        });
    }
    let reference = rng.below(n);
    rods[reference].angle = rng.range(-PI, PI);
    let no_touch = (0..=n).filter(|_| rng.chance(0.2)).collect();
    Figure { name: name.into(), rods, reference, no_touch }
}
