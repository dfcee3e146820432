use evomotion_core::scenario::{Config, Scenario};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dt: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(0.002);
    let explicit = args.get(2).map(|s| s == "explicit").unwrap_or(false);
    let mut c = Config::default_problem();
    c.physics.dt = dt;
    if explicit { c.physics.contact = evomotion_core::physics::ContactSolver::Explicit; }
    let s = Scenario::new(c).unwrap();
    let t = std::time::Instant::now();
    let n: u64 = std::env::var("N").ok().and_then(|s| s.parse().ok()).unwrap_or(500);
    let mut sum = 0.0; let mut inv = 0; let mut best = f64::NEG_INFINITY;
    let mut fits = vec![];
    for seed in 0..n {
        let g = s.random_genome(seed);
        let e = s.evaluate(&g);
        if let Some(r) = e.invalid { inv += 1; if inv <= 3 { println!("seed {seed} invalid {:?}", r); } } else { sum += e.fitness; best = best.max(e.fitness); }
        fits.push(e.fitness);
    }
    let el = t.elapsed().as_secs_f64();
    println!("dt {dt} explicit {explicit}: mean {:.5} best {:.4} invalid {inv} evals/s {:.0}", sum / (n - inv) as f64, best, n as f64 / el);
    println!("first: {:?}", &fits[..8]);
    let w = s.initial_world();
    println!("initial com {:?} nodes {:?}", w.com, (0..w.node_count()).map(|i| w.node(i)).collect::<Vec<_>>());
}
