//! Native evaluation throughput of the default problem (Mr. Star-Man jump, default
//! physics), single thread: `cargo run --release --example bench_native -- [--genomes N]
//! [--min-seconds S] [--dt SECONDS]` (`--dt` replaces the default step, to compare the cost
//! of a step across physics versions at equal step counts). The genomes are `Scenario::random_genome(seed)` for seeds 0..N,
//! made before the clock starts; the whole set is evaluated again and again until at least
//! S seconds have passed. Prints one JSON line (read by `scripts/bench.mjs`) with the
//! wall-clock rate and, for a busy machine, the rate per CPU-second of this process.

use evomotion_core::scenario::{fnv1a_f64, Config, Scenario};

#[path = "../../bench/shared/cli.rs"]
mod cli;
use cli::{arg, timed_passes, Timing};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let genomes: u64 = arg(&args, "--genomes", 200);
    let min_seconds: f64 = arg(&args, "--min-seconds", 3.0);
    let mut config = Config::default_problem();
    config.physics.dt = arg(&args, "--dt", config.physics.dt);
    let scenario = Scenario::new(config).expect("the default problem is valid");
    let pool: Vec<Vec<f64>> = (0..genomes).map(|seed| scenario.random_genome(seed)).collect();

    // One untimed pass: warms caches and gives the per-genome fitness values.
    let fits: Vec<f64> = pool.iter().map(|g| scenario.evaluate(g).fitness).collect();
    let valid: Vec<f64> = fits.iter().copied().filter(|f| f.is_finite()).collect();
    let mean = valid.iter().sum::<f64>() / valid.len().max(1) as f64;
    let best = valid.iter().copied().fold(f64::NEG_INFINITY, f64::max);

    let Timing { evals, passes, seconds, cpu } =
        timed_passes(&pool, min_seconds, |g| std::hint::black_box(scenario.evaluate(g)).fitness);
    let p = &scenario.config.physics;
    println!(
        "{{\"engine\":\"native\",\"evaluations\":{evals},\"seconds\":{seconds:.4},\"evalsPerSec\":{:.2},\"cpuSeconds\":{cpu:.2},\"evalsPerCpuSec\":{:.2},\"genomes\":{genomes},\"passes\":{passes},\"stepsPerEval\":{},\"dt\":{},\"duration\":{},\"meanFitness\":{mean:.6},\"bestFitness\":{best:.6},\"invalid\":{},\"fitnessHash\":\"{:016x}\"}}",
        evals as f64 / seconds,
        evals as f64 / cpu,
        p.steps(),
        p.dt,
        p.duration,
        fits.len() - valid.len(),
        fnv1a_f64(&fits),
    );
}
