//! Native evaluation throughput of the default problem (Mr. Star-Man jump, default
//! physics), single thread: `cargo run --release --example bench_native -- [--genomes N]
//! [--min-seconds S] [--dt SECONDS] [--lanes] [--dynamic]` (`--dynamic` simulates the
//! strength-limited articulated model, docs/physics.md §11; `--dt` replaces the default step, to compare
//! the cost of a step across physics versions at equal step counts; `--lanes` evaluates
//! batches of 100 genomes two at a time in SIMD lanes, `Scenario::evaluate_batch`, instead of
//! one genome at a time with `Scenario::evaluate`). The genomes are `Scenario::random_genome(seed)` for seeds 0..N,
//! made before the clock starts; the whole set is evaluated again and again until at least
//! S seconds have passed. Prints one JSON line (read by `scripts/bench.mjs`) with the
//! wall-clock rate and, for a busy machine, the rate per CPU-second of this process.

use evomotion_core::scenario::{fnv1a_f64, Config, Scenario};

#[path = "../../bench/shared/cli.rs"]
mod cli;
use cli::{arg, timed, timed_passes, Timing};

/// Genomes per `evaluate_batch` call with `--lanes` (as `scripts/bench.mjs` batches the WASM core).
const BATCH: usize = 100;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let genomes: u64 = arg(&args, "--genomes", 200);
    let min_seconds: f64 = arg(&args, "--min-seconds", 3.0);
    let mut config = Config::default_problem();
    config.physics.dt = arg(&args, "--dt", config.physics.dt);
    let dynamic = args.iter().any(|a| a == "--dynamic");
    if dynamic {
        config.physics.model = evomotion_core::physics::PhysicsModel::Dynamic;
    }
    let scenario = Scenario::new(config).expect("the default problem is valid");
    let pool: Vec<Vec<f64>> = (0..genomes).map(|seed| scenario.random_genome(seed)).collect();

    // One untimed pass: warms caches and gives the per-genome fitness values.
    let fits: Vec<f64> = pool.iter().map(|g| scenario.evaluate(g).fitness).collect();
    let valid: Vec<f64> = fits.iter().copied().filter(|f| f.is_finite()).collect();
    let mean = valid.iter().sum::<f64>() / valid.len().max(1) as f64;
    let best = valid.iter().copied().fold(f64::NEG_INFINITY, f64::max);

    let lanes = args.iter().any(|a| a == "--lanes");
    let rows: Vec<&[f64]> = pool.iter().map(|g| g.as_slice()).collect();
    let batch_pass = || {
        let mut sum = 0.0;
        for chunk in rows.chunks(BATCH) {
            sum += std::hint::black_box(scenario.evaluate_batch(chunk)).iter().map(|e| e.fitness).sum::<f64>();
        }
        (rows.len() as u64, sum)
    };
    if lanes {
        let batched: Vec<f64> =
            rows.chunks(BATCH).flat_map(|c| scenario.evaluate_batch(c)).map(|e| e.fitness).collect();
        assert_eq!(fnv1a_f64(&batched), fnv1a_f64(&fits), "lanes and scalar evaluations differ");
    }
    let Timing { evals, passes, seconds, cpu } = if lanes {
        timed(min_seconds, batch_pass)
    } else {
        timed_passes(&pool, min_seconds, |g| std::hint::black_box(scenario.evaluate(g)).fitness)
    };
    let p = &scenario.config.physics;
    println!(
        "{{\"engine\":\"{}\",\"evaluations\":{evals},\"seconds\":{seconds:.4},\"evalsPerSec\":{:.2},\"cpuSeconds\":{cpu:.2},\"evalsPerCpuSec\":{:.2},\"genomes\":{genomes},\"passes\":{passes},\"stepsPerEval\":{},\"dt\":{},\"duration\":{},\"meanFitness\":{mean:.6},\"bestFitness\":{best:.6},\"invalid\":{},\"fitnessHash\":\"{:016x}\"}}",
        match (dynamic, lanes) {
            (true, true) => "native dynamic (lanes)",
            (true, false) => "native dynamic",
            (false, true) => "native (lanes)",
            (false, false) => "native",
        },
        evals as f64 / seconds,
        evals as f64 / cpu,
        p.steps(),
        p.dt,
        p.duration,
        fits.len() - valid.len(),
        fnv1a_f64(&fits),
    );
}
