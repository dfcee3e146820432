//! Small helpers shared by the benchmark binaries (`wasm-core/examples/bench_native.rs`
//! and `bench/rapier-star`), included into each with `#[path]` so both parse their flags
//! and read CPU time the same way. Not part of the product crate.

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
