//! Time-step convergence on evolved controllers: for each candidate step, evolve
//! controllers for jump and walk with several algorithms, then audit each best one
//! (re-simulated at dt/10 and with the contact parameters scaled by ¼ and 4; push-off
//! force, landing impulse, take-off speed against the kinematic bound).
//!
//! Run: `cargo run --release --example convergence [-- budget [steps in ms, comma-separated]
//! [fixture.json or -] [seeds] [check]]` (defaults: 4000 evaluations; 5, 2.5 and 1 ms; seeds
//! 0–2; no check). A check (`double`, `half`: the step ×2 or ½; `perturbed`: gravity ×1.01 and
//! friction ×0.97) scores each controller by the lower of its fitness and the check's.
//! With a fixture path, the controllers evolved at the default step are written there
//! (tests/golden/evolved.json, which tests/evolved.rs audits).

use evomotion_core::audit::{audit, Audit};
use evomotion_core::fitness::problems;
use evomotion_core::physics::PhysicsSettings;
use evomotion_core::scenario::{Config, Scenario};
use evomotion_core::search::{presets, run_preset};

const PRESETS: [&str; 5] = ["SPHC-1", "EP2-1", "SHC", "SSGA-1", "GGA-1"];

fn config(problem: &str, dt: f64) -> Config {
    let fitness = problems::all().into_iter().find(|p| p.0 == problem).unwrap().2;
    Config {
        figure: evomotion_core::figure::presets::star_man(),
        physics: PhysicsSettings { dt, ..Default::default() },
        fitness,
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let budget: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(4000);
    let steps: Vec<f64> =
        args.get(2).map(|s| s.split(',').filter_map(|x| x.parse().ok()).collect()).unwrap_or(vec![5.0, 2.5, 1.0]);
    let seeds: u64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(3);
    // Optionally score every controller by the lower of its fitness and that of a second
    // simulation under changed physics (an experiment on robust scoring, not the product's).
    let check: Option<fn(&Config) -> Config> = match args.get(5).map(String::as_str) {
        None | Some("none") => None,
        Some("double") => {
            Some(|c| Config { physics: PhysicsSettings { dt: c.physics.dt * 2.0, ..c.physics.clone() }, ..c.clone() })
        }
        Some("half") => {
            Some(|c| Config { physics: PhysicsSettings { dt: c.physics.dt / 2.0, ..c.physics.clone() }, ..c.clone() })
        }
        Some("perturbed") => Some(|c| Config {
            physics: PhysicsSettings {
                gravity: c.physics.gravity * 1.01,
                friction: c.physics.friction * 0.97,
                ..c.physics.clone()
            },
            ..c.clone()
        }),
        Some(other) => panic!("unknown check {other:?}: none, double, half or perturbed"),
    };
    for ms in steps {
        let dt = ms * 1e-3;
        println!("## dt = {ms} ms: best controllers after {budget} evaluations, audited at dt/10");
        println!("| problem | preset | seed | fitness | at dt/10 | change | contact spread | push-off (BW, 20 ms) | landing (BW·s) | flights | take-off / bound (m/s) |");
        println!("|---|---|---|---|---|---|---|---|---|---|---|");
        let jobs: Vec<(&str, &str, u64)> = ["jump", "walk"]
            .iter()
            .flat_map(|p| PRESETS.iter().flat_map(move |a| (0..seeds).map(move |s| (*p, *a, s))))
            .collect();
        let results: Vec<(usize, Audit, Vec<f64>)> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..2)
                .map(|t| {
                    let jobs = &jobs;
                    scope.spawn(move || {
                        let mut out = vec![];
                        for (k, &(problem, preset, seed)) in jobs.iter().enumerate().filter(|(k, _)| k % 2 == t) {
                            let c = config(problem, dt);
                            let s = Scenario::new(c.clone()).unwrap();
                            let spec = presets::preset(preset).unwrap();
                            let check = check.as_ref().map(|f| Scenario::new(f(&c)).unwrap());
                            let fitness = |g: &[f64]| {
                                let f = s.evaluate(g).fitness;
                                check.as_ref().map_or(f, |cs| f.min(cs.evaluate(g).fitness))
                            };
                            let r = run_preset(&spec, s.ops(), &mut |g| fitness(g), budget, seed).unwrap();
                            out.push((k, audit(&c, &r.best_genome, 10).unwrap(), r.best_genome));
                        }
                        out
                    })
                })
                .collect();
            let mut all: Vec<(usize, Audit, Vec<f64>)> = handles.into_iter().flat_map(|h| h.join().unwrap()).collect();
            all.sort_by_key(|r| r.0);
            all
        });
        let (mut fine, mut spread, mut by_problem) = (vec![], vec![], vec![vec![], vec![]]);
        for (k, a, _) in &results {
            let (problem, preset, seed) = jobs[*k];
            let f = a.variant("dt/10").unwrap();
            let st = &a.stats;
            println!(
                "| {problem} | {preset} | {seed} | {:.4} | {:.4} | {:.2}% | {:.2}% | {:.1} | {:.3} | {} | {:.2} / {:.2} |",
                st.fitness,
                f.fitness,
                100.0 * f.change,
                100.0 * a.contact_spread(),
                st.push_force,
                st.landing_impulse,
                st.flights,
                st.takeoff_speed,
                st.takeoff_bound
            );
            fine.push(f.change);
            by_problem[usize::from(problem == "walk")].push(f.change);
            spread.push(a.contact_spread());
        }
        let n = fine.len() as f64;
        let under3 = fine.iter().filter(|&&c| c < 0.03).count() as f64 / n;
        let under5 = spread.iter().filter(|&&c| c < 0.05).count() as f64 / n;
        println!();
        println!(
            "dt = {ms} ms: dt/10 median change {:.2}%, {:.0}% under 3%; contact spread median {:.2}%, {:.0}% under 5%",
            100.0 * median(&mut fine),
            100.0 * under3,
            100.0 * median(&mut spread),
            100.0 * under5
        );
        for (problem, changes) in ["jump", "walk"].iter().zip(&mut by_problem) {
            let under3 = changes.iter().filter(|&&c| c < 0.03).count() as f64 / changes.len() as f64;
            println!(
                "  {problem}: dt/10 median change {:.2}%, {:.0}% under 3%",
                100.0 * median(changes),
                100.0 * under3
            );
        }
        println!();
        if let Some(path) = args.get(3).filter(|p| *p != "-").filter(|_| dt == PhysicsSettings::default().dt) {
            let controllers: Vec<_> = results
                .iter()
                .map(|(k, a, g)| {
                    let (problem, preset, seed) = jobs[*k];
                    serde_json::json!({ "problem": problem, "preset": preset, "seed": seed, "fitness": a.stats.fitness, "genome": g })
                })
                .collect();
            let fixture = serde_json::json!({
                "about": "Best controllers evolved on the default physics by examples/convergence.rs; tests/evolved.rs audits them.",
                "physicsVersion": evomotion_core::PHYSICS_VERSION,
                "budget": budget,
                "controllers": controllers,
            });
            std::fs::write(path, serde_json::to_string_pretty(&fixture).unwrap() + "\n").unwrap();
            println!("wrote {path}");
        }
    }
}
