//! The time-step convergence study on evolved motions, in two parts (docs/physics.md §6,
//! §11): controllers are evolved at the step under study, then each best motion is
//!
//! (a) replayed open loop at dt/`refine`: the rule its controller chose at every control
//!     tick at dt is given at the same tick, so only the integration differs. Reported: the
//!     fitness change over the whole motion and over its first second, and the first tick
//!     where the centre of mass of the two paths is more than 1 cm apart ("where the paths
//!     part");
//! (b) run closed loop at dt/`refine` (the controller choosing again): the fitness change and
//!     the first tick whose rule choice differs from the motion at dt.
//!
//! Run: `cargo run --release --example step_study -- [budget] [model] [refine] [seeds] [dt ms]
//! [fixture.json]` (defaults: 4000 evaluations, `dynamic` (or `kinematic`), 10, 2 seeds, the
//! default step; with a fixture path the best controllers are written there, as
//! `tests/golden/evolved-dynamic.json` that tests/dynamic.rs audits) — five presets ×
//! jump, walk and leap × seeds, on two threads. Prints a row per motion and a summary per
//! problem.

use evomotion_core::fitness::problems;
use evomotion_core::physics::{PhysicsModel, PhysicsSettings};
use evomotion_core::scenario::{Config, Scenario};
use evomotion_core::search::{presets, run_preset};

const PRESETS: [&str; 5] = ["SPHC-1", "EP2-1", "SHC", "SSGA-1", "GGA-1"];
const PROBLEMS: [&str; 3] = ["jump", "walk", "leap"];

struct Row {
    genome: Vec<f64>,
    problem: &'static str,
    preset: &'static str,
    seed: u64,
    fitness: f64,
    open: f64,
    open_first: f64,
    first_second: f64,
    part: Option<f64>,
    closed: f64,
    rule_differs: Option<f64>,
}

fn scenario(problem: &str, model: PhysicsModel, dt: f64, duration: f64) -> Scenario {
    let fitness = problems::all().into_iter().find(|p| p.0 == problem).expect("a problem").2;
    let physics = PhysicsSettings { model, dt, duration, ..Default::default() };
    Scenario::new(Config { figure: evomotion_core::figure::presets::star_man(), physics, fitness }).expect("valid")
}

/// Rules chosen at every tick and the centre of mass at every tick of `genome` in `s`.
fn closed_loop(s: &Scenario, genome: &[f64]) -> (Vec<usize>, Vec<(f64, f64)>) {
    let (mut rules, mut com) = (Vec::new(), Vec::new());
    let mut sim = s.start(genome, |w, c, _| {
        rules.push(c.active);
        com.push((w.state.com.x, w.state.com.y));
    });
    sim.advance(
        s,
        usize::MAX,
        |w, c, _| {
            rules.push(c.active);
            com.push((w.state.com.x, w.state.com.y));
        },
        |_| {},
    );
    (rules, com)
}

/// Fitness of `genome` in `s` with the rules given per tick, and its centre of mass per tick.
fn open_loop(s: &Scenario, genome: &[f64], rules: &[usize]) -> (f64, Vec<(f64, f64)>) {
    let per_tick = s.config.physics.steps_per_tick();
    let mut com = vec![(s.initial_world().state.com.x, s.initial_world().state.com.y)];
    let mut steps = 0;
    let mut sim = s.start(genome, |_, _, _| {});
    sim.advance_open_loop(s, rules, |w| {
        steps += 1;
        if steps % per_tick == 0 {
            com.push((w.state.com.x, w.state.com.y));
        }
    });
    (sim.finish(s).fitness, com)
}

fn change(a: f64, b: f64) -> f64 {
    evomotion_core::audit::relative_change(a, b)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let budget: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(4000);
    let model = match args.get(2).map(String::as_str) {
        None | Some("dynamic") => PhysicsModel::Dynamic,
        Some("kinematic") => PhysicsModel::Kinematic,
        Some(other) => panic!("unknown model {other:?}: dynamic or kinematic"),
    };
    let refine: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let seeds: u64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(2);
    let dt = args.get(5).and_then(|s| s.parse::<f64>().ok()).map_or(PhysicsSettings::default().dt, |ms| ms * 1e-3);
    let jobs: Vec<(&'static str, &'static str, u64)> =
        PROBLEMS.iter().flat_map(|p| PRESETS.iter().flat_map(move |a| (0..seeds).map(move |s| (*p, *a, s)))).collect();
    let rows: Vec<Row> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2)
            .map(|t| {
                let jobs = &jobs;
                scope.spawn(move || {
                    let mut out = Vec::new();
                    for &(problem, preset, seed) in jobs.iter().skip(t).step_by(2) {
                        let coarse = scenario(problem, model, dt, 5.0);
                        let spec = presets::preset(preset).expect("a preset");
                        let run = run_preset(&spec, coarse.ops(), &mut |g| coarse.evaluate(g).fitness, budget, seed)
                            .expect("runs");
                        let g = &run.best_genome;
                        let (rules, com) = closed_loop(&coarse, g);
                        let fine = scenario(problem, model, dt / refine, 5.0);
                        let (open, open_com) = open_loop(&fine, g, &rules);
                        let part = com
                            .iter()
                            .zip(&open_com)
                            .position(|(a, b)| libm::hypot(a.0 - b.0, a.1 - b.1) > 0.01)
                            .map(|k| k as f64 * coarse.config.physics.control_interval);
                        let first = scenario(problem, model, dt, 1.0);
                        let first_fine = scenario(problem, model, dt / refine, 1.0);
                        let first_second = first.evaluate(g).fitness;
                        let (open_first, _) = open_loop(&first_fine, g, &rules);
                        let (fine_rules, _) = closed_loop(&fine, g);
                        let closed = fine.evaluate(g).fitness;
                        let rule_differs = rules
                            .iter()
                            .zip(&fine_rules)
                            .position(|(a, b)| a != b)
                            .map(|k| k as f64 * coarse.config.physics.control_interval);
                        out.push(Row {
                            genome: g.clone(),
                            problem,
                            preset,
                            seed,
                            fitness: run.best_fitness,
                            open,
                            open_first,
                            first_second,
                            part,
                            closed,
                            rule_differs,
                        });
                    }
                    out
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().expect("a worker")).collect()
    });
    if let Some(path) = args.get(6) {
        let controllers: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "problem": r.problem, "preset": r.preset, "seed": r.seed,
                    "fitness": r.fitness, "genome": r.genome,
                })
            })
            .collect();
        let fixture = serde_json::json!({
            "about": "Best controllers evolved on the strength-limited model by examples/step_study.rs; tests/dynamic.rs audits them.",
            "model": model, "budget": budget, "dt": dt, "controllers": controllers,
        });
        std::fs::write(path, serde_json::to_string_pretty(&fixture).expect("json") + "\n")
            .expect("the fixture is written");
    }
    println!("## {model:?} model, dt = {} ms, {budget} evaluations, audited at dt/{refine}", dt * 1e3);
    println!("| problem | preset | seed | fitness | (a) open loop | change | first 1 s change | paths part at | (b) closed loop | change | rule first differs at |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let t = |x: Option<f64>| x.map_or("never".to_string(), |s| format!("{s:.2} s"));
    for r in &rows {
        println!(
            "| {} | {} | {} | {:.4} | {:.4} | {:.2}% | {:.2}% | {} | {:.4} | {:.2}% | {} |",
            r.problem,
            r.preset,
            r.seed,
            r.fitness,
            r.open,
            100.0 * change(r.fitness, r.open),
            100.0 * change(r.first_second, r.open_first),
            t(r.part),
            r.closed,
            100.0 * change(r.fitness, r.closed),
            t(r.rule_differs),
        );
    }
    println!();
    for problem in PROBLEMS {
        let rs: Vec<&Row> = rows.iter().filter(|r| r.problem == problem).collect();
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let open: Vec<f64> = rs.iter().map(|r| change(r.fitness, r.open)).collect();
        let first: Vec<f64> = rs.iter().map(|r| change(r.first_second, r.open_first)).collect();
        let closed: Vec<f64> = rs.iter().map(|r| change(r.fitness, r.closed)).collect();
        let within = |v: &[f64], limit: f64| v.iter().filter(|&&x| x <= limit).count();
        println!(
            "{problem}: (a) open loop median {:.2}%, {} of {} within 1%, {} within 3%; first second median {:.2}%, {} within 1%; (b) closed loop median {:.2}%, {} within 3%",
            100.0 * median(open.clone()),
            within(&open, 0.01),
            rs.len(),
            within(&open, 0.03),
            100.0 * median(first.clone()),
            within(&first, 0.01),
            100.0 * median(closed.clone()),
            within(&closed, 0.03),
        );
    }
}
