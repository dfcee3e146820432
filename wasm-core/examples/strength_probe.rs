//! Evolve one controller on the strength-limited model (docs/physics.md §11) and audit its
//! best motion at dt and dt/10, counting every step: the 20 ms ground force and the largest
//! one-step force in body weights, the fastest rise of the centre of mass, the energy
//! balance's worst residual, the ground's largest work in a step, the energy the step's
//! correction removed and the peak motor power per kilogram; and the steps over 20 body
//! weights.
//!
//! Run: `cargo run --release --example strength_probe -- [problem] [budget] [preset] [seed]
//! [kinematic]` (defaults: jump, 2000, SPHC-1, 1; the dynamic model unless `kinematic`).
use evomotion_core::fitness::problems;
use evomotion_core::physics::{PhysicsModel, PhysicsSettings, World};
use evomotion_core::scenario::{Config, Scenario};
use evomotion_core::search::{presets, run_preset};
use std::time::Instant;

fn stats(scenario: &Scenario, genome: &[f64]) -> String {
    let m = scenario.initial_world().body.mass;
    let weight = m * scenario.config.physics.gravity;
    let dt = scenario.config.physics.dt;
    let window = (0.02 / dt).round() as usize;
    let mut impulses = vec![];
    let (mut res, mut cw, mut corr, mut pp, mut peak_step, mut vmax) =
        (f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0, 0.0f64, 0.0f64, 0.0f64);
    let e = scenario.evaluate_observed(genome, |w: &World| {
        let b = &w.motors.balance;
        res = res.max(b.residual());
        cw = cw.max(b.contact_work);
        corr += b.correction;
        pp = pp.max(b.peak_power);
        impulses.push(b.ground_impulse);
        peak_step = peak_step.max(b.ground_impulse / dt / weight);
        vmax = vmax.max(w.state.vel.y);
    });
    let mut peak20: f64 = 0.0;
    let mut at = 0;
    for k in window..=impulses.len() {
        let s: f64 = impulses[k - window..k].iter().sum();
        if s / (window as f64 * dt) / weight > peak20 {
            peak20 = s / (window as f64 * dt) / weight;
            at = k;
        }
    }
    let big: Vec<String> = impulses
        .iter()
        .enumerate()
        .filter(|(_, i)| **i / dt / weight > 20.0)
        .take(8)
        .map(|(k, i)| format!("{:.4}s:{:.0}", (k + 1) as f64 * dt, i / dt / weight))
        .collect();
    println!("    peak window ends {:.4}s; steps over 20 BW: {}", at as f64 * dt, big.join(" "));
    format!("fitness {:.4} ({:?}) | 20ms force {peak20:.1} BW | one-step {peak_step:.1} BW | vy max {vmax:.2} m/s | residual {res:.1e} J | contact work {cw:.1e} J | correction {corr:.2e} J | peak power {:.1} W/kg", e.fitness, e.invalid, pp / m)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let problem = args.get(1).map(String::as_str).unwrap_or("jump");
    let budget: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let preset = args.get(3).map(String::as_str).unwrap_or("SPHC-1");
    let seed: u64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(1);
    let model = if args.get(5).map(String::as_str) == Some("kinematic") {
        PhysicsModel::Kinematic
    } else {
        PhysicsModel::Dynamic
    };
    let fitness = problems::all().into_iter().find(|p| p.0 == problem).unwrap().2;
    let config = |dt: f64| Config {
        figure: evomotion_core::figure::presets::star_man(),
        physics: PhysicsSettings { model, dt, ..Default::default() },
        fitness: fitness.clone(),
    };
    let scenario = Scenario::new(config(0.0025)).unwrap();
    let fine = Scenario::new(config(0.00025)).unwrap();
    let spec = presets::preset(preset).unwrap();
    let t = Instant::now();
    let r = run_preset(&spec, scenario.ops(), &mut |g| scenario.evaluate(g).fitness, budget, seed).unwrap();
    println!("{preset} seed {seed} {problem} {budget} ({model:?}): {:.1}s", t.elapsed().as_secs_f64());
    println!("  dt    : {}", stats(&scenario, &r.best_genome));
    println!("  dt/10 : {}", stats(&fine, &r.best_genome));
}
