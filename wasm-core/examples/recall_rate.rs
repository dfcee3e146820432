//! A search's evaluation rate with recalled evaluations and with every genome simulated
//! (docs/physics.md §10), on either physics model, in rounds:
//! `cargo run --release --example recall_rate -- [model] [preset] [budget] [rounds]`
//! (defaults: dynamic, SPHC-1, 2000 evaluations of the default problem, 2 rounds). Both
//! runs give the same bits (checked); the ratio is taken within each round.
use evomotion_core::experiment::{Algorithm, Run, RunSpec};
use evomotion_core::physics::PhysicsModel;
use evomotion_core::scenario::Config;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let model = match args.get(1).map(String::as_str) {
        None | Some("dynamic") => PhysicsModel::Dynamic,
        Some("kinematic") => PhysicsModel::Kinematic,
        Some(other) => panic!("unknown model {other:?}: dynamic or kinematic"),
    };
    let preset = args.get(2).cloned().unwrap_or_else(|| "SPHC-1".into());
    let budget: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let rounds: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(2);
    let mut config = Config::default_problem();
    config.physics.model = model;
    let spec = RunSpec { config, algorithm: Algorithm::Preset { preset: preset.clone() }, budget, seed: 0, grid: None };
    for round in 1..=rounds {
        let mut rates = [0.0; 2];
        let mut curves = Vec::new();
        for (k, recall) in [false, true].into_iter().enumerate() {
            let mut run = Run::new(&spec).expect("a valid run");
            run.set_recall(recall);
            let t = Instant::now();
            run.step(usize::MAX);
            rates[k] = budget as f64 / t.elapsed().as_secs_f64();
            curves.push(run.driver().curve().iter().map(|f| f.to_bits()).collect::<Vec<_>>());
            if recall {
                let (hits, misses) = run.recall_counts();
                println!("round {round}: {model:?} {preset} {budget}: recalled {hits}, simulated {misses}");
            }
        }
        assert_eq!(curves[0], curves[1], "recall changed the run");
        println!(
            "round {round}: simulated {:.1} evaluations/s, with recall {:.1} evaluations/s, ratio {:.2}",
            rates[0],
            rates[1],
            rates[1] / rates[0]
        );
    }
}
