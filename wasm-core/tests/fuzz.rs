//! Fuzz: 100,000 random genomes (valid and garbage) on 1,000 random valid figures with
//! random physics settings. Nothing may panic, and nothing non-finite may be scored as a
//! valid evaluation. Run with `cargo test --release --test fuzz`.

mod common;

use evomotion_core::fitness::{Fitness, Term, WeightedTerm};
use evomotion_core::physics::PhysicsSettings;
use evomotion_core::rng::Rng;
use evomotion_core::scenario::{Config, Scenario};

const FIGURES: u64 = 1_000;
const GENOMES_PER_FIGURE: u64 = 100;

fn random_fitness(rng: &mut Rng) -> Fitness {
    let all = [
        Term::MaxHeight,
        Term::Distance { direction: 1.0 },
        Term::Clearance,
        Term::Airtime,
        Term::Leap,
        Term::Rotation { direction: -1.0, upright_only: true, upright_tolerance: 0.5 },
        Term::MeanSpeed,
        Term::Effort,
        Term::NoTouch,
    ];
    let terms = (0..1 + rng.below(4))
        .map(|_| WeightedTerm { weight: rng.range(-5.0, 5.0), term: all[rng.below(all.len())].clone() })
        .collect();
    Fitness { terms }
}

fn random_physics(rng: &mut Rng) -> PhysicsSettings {
    let dt = [0.001, 0.002, 0.0025, 0.005, 0.01][rng.below(5)];
    PhysicsSettings {
        dt,
        duration: [0.5, 1.0, 2.0][rng.below(3)],
        gravity: rng.range(0.0, 30.0),
        friction: rng.range(0.0, 2.0),
        omega_max: rng.range(1.0, 40.0),
        alpha_max: rng.range(1.0, 1e4),
        ..Default::default()
    }
}

/// Garbage genes: out of range, huge, infinite, NaN.
fn spoil(rng: &mut Rng, g: &mut [f64]) {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, -5.0, 7.0, 1e6, 0.0, -0.0];
    for x in g.iter_mut() {
        if rng.chance(0.05) {
            *x = bad[rng.below(bad.len())];
        }
    }
}

#[test]
fn hundred_thousand_random_genomes_never_panic_or_score_nan_as_valid() {
    let mut rng = Rng::new(20261213);
    let (mut valid, mut invalid) = (0u64, 0u64);
    let (mut clean, mut clean_valid) = (0u64, 0u64);
    let mut reasons = [0u64; 5];
    for _ in 0..FIGURES {
        let config = Config {
            figure: common::random_figure(&mut rng, "fuzz"),
            physics: random_physics(&mut rng),
            fitness: random_fitness(&mut rng),
        };
        let s = Scenario::new(config.clone()).unwrap_or_else(|e| panic!("generated figure rejected: {e}\n{config:?}"));
        for k in 0..GENOMES_PER_FIGURE {
            let mut g = s.random_genome(rng.next_u64());
            if k % 3 == 0 {
                spoil(&mut rng, &mut g);
            }
            let e = s.evaluate(&g);
            if k % 3 != 0 {
                clean += 1;
                clean_valid += e.invalid.is_none() as u64;
            }
            if let Some(r) = e.invalid {
                reasons[r.code() as usize] += 1;
            }
            if e.invalid.is_none() {
                valid += 1;
                assert!(e.fitness.is_finite(), "valid evaluation with fitness {}", e.fitness);
                assert!(e.terms.iter().all(|t| t.is_finite()), "valid evaluation with terms {:?}", e.terms);
            } else {
                invalid += 1;
                assert_eq!(e.fitness, f64::NEG_INFINITY);
            }
            if g.iter().any(|x| !x.is_finite()) {
                assert!(e.invalid.is_some(), "non-finite genes must be invalid");
            }
        }
    }
    assert_eq!(valid + invalid, FIGURES * GENOMES_PER_FIGURE);
    println!(
        "fuzz: {valid} valid, {invalid} invalid (non-finite {}, too deep {}, too fast {}, bad genome {}); unspoiled genomes valid {clean_valid}/{clean}",
        reasons[1], reasons[2], reasons[3], reasons[4]
    );
    // The guards catch violent motion on extreme random figures, but most unspoiled
    // controllers still simulate to the end.
    assert!(clean_valid * 2 > clean, "only {clean_valid} of {clean} unspoiled genomes were valid");
}

#[test]
fn wrong_genome_length_is_invalid_not_a_panic() {
    let s = Scenario::new(Config::default_problem()).unwrap();
    for len in [0, 1, 289, 291, 10_000] {
        assert!(s.evaluate(&vec![0.5; len]).invalid.is_some());
    }
}
