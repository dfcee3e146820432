//! Time-step convergence study (issue 3): for each dt, the mean fitness of a fixed set of
//! random controllers and the trajectories of a few fixed ones, against dt = 0.1 ms.
//!
//! Run: `cargo run --release --example convergence [-- controllers]` (default 200).

use evomotion_core::figure::presets;
use evomotion_core::fitness::problems;
use evomotion_core::physics::PhysicsSettings;
use evomotion_core::scenario::{Config, Scenario};

const STEPS_MS: [f64; 9] = [0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 2.5, 5.0, 10.0];

fn scenario(problem: &str, dt: f64) -> Scenario {
    let fitness = problems::all().into_iter().find(|p| p.0 == problem).unwrap().2;
    Scenario::new(Config { figure: presets::star_man(), physics: PhysicsSettings { dt, ..Default::default() }, fitness }).unwrap()
}

/// A controller whose every box is "don't care", so rule 1 stays active all along:
/// a smooth motion (no rule switching to amplify tiny differences) toward `targets`
/// (degrees, per joint) with time constant `tau` (s).
fn scripted(s: &Scenario, targets_deg: [f64; 4], tau: f64) -> Vec<f64> {
    let l = &s.layout;
    let mut g = vec![0.0; l.len()];
    for rule in 0..l.rules {
        for k in 0..l.senses {
            g[l.lo(rule, k)] = -0.1;
            g[l.hi(rule, k)] = 1.1;
        }
        for j in 0..l.joints {
            g[l.target_offset(rule, j)] = targets_deg[j].to_radians();
        }
        g[l.tau_offset(rule)] = tau;
    }
    g
}

fn main() {
    let count: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(200);
    for problem in ["jump"] {
        println!("## Mr. Star-Man {problem}: {count} random controllers (seeds 0..{count})");
        let reference = scenario(problem, STEPS_MS[0] * 1e-3);
        let genomes: Vec<Vec<f64>> = (0..count).map(|s| reference.random_genome(s)).collect();
        let standing = reference.initial_world().com.y;
        // Fixed controllers for trajectories: three scripted, smooth motions (a two-leg
        // kick, a lopsided push that tips and slides, a slow swing).
        let fixed = [
            scripted(&reference, [170.0, -170.0, 175.0, -175.0], 0.1),
            scripted(&reference, [20.0, -100.0, 100.0, -170.0], 0.3),
            scripted(&reference, [170.0, -10.0, 120.0, -120.0], 1.0),
        ];
        let ref_traces: Vec<_> = fixed.iter().map(|g| reference.trace(g).1).collect();
        let mut converged = None;
        println!("| dt (ms) | mean fitness | rel. to 0.1 ms | invalid | mean gain over standing (m) | max COM deviation of 3 scripted controllers (m) | evals/s |");
        println!("|---|---|---|---|---|---|---|");
        for &ms in &STEPS_MS {
            let s = scenario(problem, ms * 1e-3);
            let t = std::time::Instant::now();
            let fits: Vec<f64> = genomes.iter().map(|g| s.evaluate(g).fitness).collect();
            let rate = genomes.len() as f64 / t.elapsed().as_secs_f64();
            let valid: Vec<f64> = fits.iter().copied().filter(|f| f.is_finite()).collect();
            let mean = valid.iter().sum::<f64>() / valid.len() as f64;
            let conv = *converged.get_or_insert(mean);
            let gain = mean - standing;
            let mut dev: f64 = 0.0;
            for (k, g) in fixed.iter().enumerate() {
                let frames = s.trace(g).1;
                for (a, b) in frames.iter().zip(&ref_traces[k]) {
                    dev = dev.max(((a.com[0] - b.com[0]).powi(2) + (a.com[1] - b.com[1]).powi(2)).sqrt());
                }
            }
            println!(
                "| {ms} | {mean:.5} | {:+.3}% | {} | {} | {dev:.4} | {rate:.0} |",
                100.0 * (mean - conv) / conv.abs(),
                fits.len() - valid.len(),
                format!("{gain:.5}")
            );
        }
        println!();
    }
    // Evolved controllers exploit whatever the integrator does; a step that only looks
    // converged on random controllers would show here as fitness lost at dt = 0.1 ms.
    println!("## Evolved controllers (SPHC-1, 4,000 evaluations at each dt), re-evaluated at dt = 0.1 ms");
    println!("| evolved at dt (ms) | seed | fitness at that dt | fitness at 0.1 ms | change |");
    println!("|---|---|---|---|---|");
    let reference = scenario("jump", 1e-4);
    let spec = evomotion_core::search::presets::preset("SPHC-1").unwrap();
    for ms in [1.0, 2.0, 5.0, 10.0] {
        let s = scenario("jump", ms * 1e-3);
        for seed in 0..3 {
            let result = evomotion_core::search::run_preset(&spec, s.ops(), &mut |g| s.evaluate(g).fitness, 4000, seed).unwrap();
            let at_ref = reference.evaluate(&result.best_genome).fitness;
            println!(
                "| {ms} | {seed} | {:.4} | {at_ref:.4} | {:+.1}% |",
                result.best_fitness,
                100.0 * (at_ref - result.best_fitness) / result.best_fitness
            );
        }
    }
}
