//! Small helpers shared by the benchmark binaries (`wasm-core/examples/bench_native.rs`
//! and `bench/rapier-star`), included into each with `#[path]` so both parse their flags,
//! time their evaluations and read CPU time the same way. Not part of the product crate.

/// The value after flag `name` in `args`, parsed, or `default`.
pub fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// CPU time this process has used, s, from /proc/self/stat (Linux; `USER_HZ` = 100), so that
/// a run on a busy machine can still be judged by evaluations per CPU-second.
pub fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// What a timed run of [`timed_passes`] did.
pub struct Timing {
    /// Evaluations made.
    pub evals: u64,
    /// Whole passes over the genome pool.
    pub passes: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// CPU seconds of this process (NaN where /proc is missing).
    pub cpu: f64,
}

/// Evaluate every genome of `pool` with `evaluate` (which returns the fitness), pass after
/// pass, until at least `min_seconds` have passed; fitness values go into a black box so the
/// work cannot be optimised away.
pub fn timed_passes(pool: &[Vec<f64>], min_seconds: f64, mut evaluate: impl FnMut(&[f64]) -> f64) -> Timing {
    timed(min_seconds, || {
        pool.iter().map(|g| evaluate(std::hint::black_box(g))).fold((0, 0.0), |(n, s), f| (n + 1, s + f))
    })
}

/// Run `pass` (which returns how many evaluations it made and their summed fitness) again
/// and again until at least `min_seconds` have passed.
pub fn timed(min_seconds: f64, mut pass: impl FnMut() -> (u64, f64)) -> Timing {
    let (mut evals, mut passes, mut sink) = (0u64, 0u64, 0.0);
    let cpu0 = cpu_seconds();
    let t0 = std::time::Instant::now();
    loop {
        let (n, s) = pass();
        evals += n;
        sink += s;
        passes += 1;
        if t0.elapsed().as_secs_f64() >= min_seconds {
            break;
        }
    }
    let seconds = t0.elapsed().as_secs_f64();
    let cpu = match (cpu0, cpu_seconds()) {
        (Some(a), Some(b)) if b > a => b - a,
        _ => f64::NAN,
    };
    std::hint::black_box(sink);
    Timing { evals, passes, seconds, cpu }
}
