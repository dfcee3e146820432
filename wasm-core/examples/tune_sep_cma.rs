//! Choosing sep-CMA-ES's initial step size σ₀ on a problem the comparison does not report
//! (Mr. Star-Man, clearance: the highest moment at which every node is off the ground), so
//! the reported problems (jump, walk) are not tuned on.
//!
//! Run: `cargo run --release --example tune_sep_cma [-- budget [σ₀, comma-separated] [seeds]]`
//! (defaults: 40,000 evaluations; σ₀ 0.01, 0.02, 0.05, 0.1, 0.2, 0.3; seeds 0–4). Two
//! threads. Prints the final best fitness per σ₀ (mean, median, min, max over the seeds),
//! the restarts, and the whole tuning budget in evaluations.

use evomotion_core::fitness::problems;
use evomotion_core::scenario::{Config, Scenario};
use evomotion_core::search::{presets, run_preset, AlgorithmSpec};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let budget: usize = args.get(1).map(|s| s.parse().expect("budget")).unwrap_or(40_000);
    let sigmas: Vec<f64> = args
        .get(2)
        .map(|s| s.split(',').map(|x| x.parse().expect("σ₀")).collect())
        .unwrap_or_else(|| vec![0.01, 0.02, 0.05, 0.1, 0.2, 0.3]);
    let seeds: u64 = args.get(3).map(|s| s.parse().expect("seeds")).unwrap_or(5);
    let config = Config {
        figure: evomotion_core::figure::presets::star_man(),
        physics: Default::default(),
        fitness: problems::all().into_iter().find(|p| p.0 == "clearance").unwrap().2,
    };
    let jobs: Vec<(f64, u64)> = sigmas.iter().flat_map(|&s| (0..seeds).map(move |seed| (s, seed))).collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| {
                let scenario = Scenario::new(config.clone()).unwrap();
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&(sigma0, seed)) = jobs.get(k) else { break };
                    let spec = AlgorithmSpec { sigma0: Some(sigma0), ..presets::preset("sep-CMA-ES").unwrap() };
                    let r =
                        run_preset(&spec, scenario.ops(), &mut |g| scenario.evaluate(g).fitness, budget, seed).unwrap();
                    results.lock().unwrap().push((sigma0, seed, r.best_fitness));
                }
            });
        }
    });
    let results = results.into_inner().unwrap();
    println!("| σ₀ | runs | mean | median | min | max |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for &s in &sigmas {
        let mut v: Vec<f64> = results.iter().filter(|r| r.0 == s).map(|r| r.2).collect();
        v.sort_by(|a, b| a.total_cmp(b));
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        println!("| {s} | {} | {mean:.4} | {:.4} | {:.4} | {:.4} |", v.len(), v[v.len() / 2], v[0], v[v.len() - 1]);
    }
    println!("\ntuning budget: {} runs × {budget} = {} evaluations", jobs.len(), jobs.len() * budget);
}
