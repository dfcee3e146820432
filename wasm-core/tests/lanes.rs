//! Evaluation in SIMD lanes (docs/physics.md §9) gives every genome bit for bit the
//! evaluation of the scalar path: `Scenario::evaluate_batch` against `Scenario::evaluate`
//! one genome at a time, on every problem, every preset figure, the evolved controllers of
//! `tests/golden/evolved.json`, garbage genomes, guards that end motions early, and random
//! figures with random physics. Run with `cargo test --release --test lanes`.

mod common;

use evomotion_core::figure::{presets, Figure};
use evomotion_core::fitness::{problems, Fitness, Term, WeightedTerm};
use evomotion_core::physics::{Invalid, PhysicsSettings};
use evomotion_core::rng::Rng;
use evomotion_core::scenario::{Config, Evaluation, Scenario};
use serde_json::Value;

/// Tallies of what the lanes were checked on.
#[derive(Default, Debug)]
struct Seen {
    evaluations: usize,
    valid: usize,
    reasons: [usize; 5],
}

fn bits(e: &Evaluation) -> (u64, Option<Invalid>, Vec<u64>) {
    (e.fitness.to_bits(), e.invalid, e.terms.iter().map(|t| t.to_bits()).collect())
}

/// `genomes` through the lanes and one by one: the same bits, for the fitness and the
/// descriptors.
fn check(scenario: &Scenario, genomes: &[Vec<f64>], what: &str, seen: &mut Seen) {
    let rows: Vec<&[f64]> = genomes.iter().map(|g| g.as_slice()).collect();
    let lanes = scenario.evaluate_batch(&rows);
    assert_eq!(lanes.len(), genomes.len());
    for (k, (g, lane)) in genomes.iter().zip(&lanes).enumerate() {
        let one = scenario.evaluate(g);
        assert_eq!(bits(lane), bits(&one), "{what}, genome {k}: lanes {lane:?}, scalar {one:?}");
        seen.evaluations += 1;
        match one.invalid {
            None => seen.valid += 1,
            Some(r) => seen.reasons[r.code() as usize] += 1,
        }
    }
}

/// Like [`check`], with behaviour descriptors.
fn check_described(scenario: &Scenario, genomes: &[Vec<f64>], what: &str) {
    let rows: Vec<&[f64]> = genomes.iter().map(|g| g.as_slice()).collect();
    for (k, (g, (eval, d))) in genomes.iter().zip(scenario.evaluate_batch_described(&rows)).enumerate() {
        let (one, d1) = scenario.evaluate_described(g);
        assert_eq!(bits(&eval), bits(&one), "{what}, genome {k}");
        assert_eq!(d.map(f64::to_bits), d1.map(f64::to_bits), "{what}, genome {k}: descriptors");
    }
}

fn scenario(figure: Figure, physics: PhysicsSettings, fitness: Fitness) -> Scenario {
    Scenario::new(Config { figure, physics, fitness }).expect("a valid configuration")
}

/// Random genomes from `seed`, every `spoiled`-th one with garbage genes, one of the wrong
/// length in the middle.
fn genomes(s: &Scenario, n: usize, seed: u64, spoiled: usize) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, -5.0, 7.0, 0.0, -0.0];
    let mut out: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            let mut g = s.random_genome(rng.next_u64());
            if spoiled > 0 && k % spoiled == 0 {
                for x in g.iter_mut() {
                    if rng.chance(0.05) {
                        *x = bad[rng.below(bad.len())];
                    }
                }
            }
            g
        })
        .collect();
    if n > 2 {
        out[n / 2].pop();
    }
    out
}

/// The evolved controllers of the fixture (Mr. Star-Man, the jump and the walk).
fn evolved() -> Vec<Vec<f64>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/golden/evolved.json");
    let fixture: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("evolved.json")).unwrap();
    fixture["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["genome"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
        .collect()
}

#[test]
fn every_problem_gives_the_scalar_bits_in_lanes() {
    let mut seen = Seen::default();
    let evolved = evolved();
    assert_eq!(evolved.len(), 30);
    for (id, _, fitness) in problems::all() {
        let s = scenario(presets::star_man(), PhysicsSettings::default(), fitness);
        let mut gs = genomes(&s, 1_001, 7 + id.len() as u64, 25);
        gs.extend(evolved.iter().cloned());
        check(&s, &gs, &format!("star-man {id}"), &mut seen);
        check_described(&s, &gs[..41], &format!("star-man {id}, described"));
    }
    println!("{seen:?}");
    assert!(seen.evaluations > 5_000 && seen.valid > 4_500, "{seen:?}");
    assert!(seen.reasons[Invalid::BadGenome.code() as usize] >= 5 * 40, "{seen:?}");
}

#[test]
fn every_figure_and_the_guards_give_the_scalar_bits_in_lanes() {
    let mut seen = Seen::default();
    for (id, figure) in presets::all() {
        let s = scenario(figure, PhysicsSettings::default(), problems::walk());
        check(&s, &genomes(&s, 301, 11, 0), &format!("{id} walk"), &mut seen);
    }
    // Guards that end many motions early, each at its own step: lanes refill mid-batch.
    let tight = [
        PhysicsSettings { speed_guard: 0.06, ..Default::default() },
        PhysicsSettings { dt: 0.02, control_interval: 0.02, depth_guard: 1e-4, ..Default::default() },
        PhysicsSettings { speed_guard: 0.1, depth_guard: 2e-4, duration: 2.0, ..Default::default() },
    ];
    for (k, physics) in tight.into_iter().enumerate() {
        for (id, _, fitness) in problems::all() {
            let s = scenario(presets::star_man(), physics.clone(), fitness);
            check(&s, &genomes(&s, 151, 100 + k as u64, 10), &format!("guards {k}, {id}"), &mut seen);
        }
    }
    println!("{seen:?}");
    assert!(seen.reasons[Invalid::TooFast.code() as usize] > 100, "{seen:?}");
    assert!(seen.reasons[Invalid::TooDeep.code() as usize] >= 40, "{seen:?}");
    assert!(seen.valid > 1_000, "{seen:?}");
}

#[test]
fn random_figures_and_physics_give_the_scalar_bits_in_lanes() {
    let mut rng = Rng::new(20261215);
    let mut seen = Seen::default();
    let terms = Term::defaults();
    for case in 0..150 {
        let dt = [0.001, 0.0025, 0.005, 0.01, 0.02][rng.below(5)];
        let physics = PhysicsSettings {
            dt,
            control_interval: dt.max(0.01),
            duration: [0.3, 0.7, 1.5][rng.below(3)],
            gravity: rng.range(0.0, 30.0),
            friction: rng.range(0.0, 2.0),
            omega_max: rng.range(1.0, 40.0),
            alpha_max: rng.range(1.0, 1e4),
            speed_guard: if rng.chance(0.3) { rng.range(0.02, 0.3) } else { rng.range(0.5, 6.0) },
            depth_guard: if rng.chance(0.3) { 1e-4 } else { 0.05 },
            contact_sweeps: 1 + rng.below(64) as u32,
            ..Default::default()
        };
        let fitness = Fitness {
            terms: (0..1 + rng.below(4))
                .map(|_| WeightedTerm { weight: rng.range(-5.0, 5.0), term: terms[rng.below(terms.len())].clone() })
                .collect(),
        };
        let s = scenario(common::random_figure(&mut rng, "random"), physics, fitness);
        check(&s, &genomes(&s, 7 + rng.below(8), rng.next_u64(), 4), &format!("random case {case}"), &mut seen);
    }
    println!("{seen:?}");
    assert!(seen.valid > 500, "{seen:?}");
    assert!(
        seen.reasons[Invalid::TooFast.code() as usize] > 20 && seen.reasons[Invalid::TooDeep.code() as usize] > 0,
        "{seen:?}"
    );
}

#[test]
fn batches_of_every_small_size_give_the_scalar_bits() {
    let mut seen = Seen::default();
    let s = scenario(presets::biped(), PhysicsSettings { duration: 0.5, ..Default::default() }, problems::leap());
    for n in 0..6 {
        check(&s, &genomes(&s, n, n as u64, 3), &format!("batch of {n}"), &mut seen);
    }
    assert_eq!(seen.evaluations, 15);
}
