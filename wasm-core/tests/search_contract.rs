//! The search contract, checked for every preset: exact budgets, monotone best-so-far
//! curves, bit-identical reruns, invalid evaluations handled, results independent of how
//! evaluations are farmed out (including dga with whole demes on workers), and every EC
//! algorithm ahead of random generate-and-test on a cheap synthetic problem.
//!
//! Uses only `evomotion_core::rng` and `evomotion_core::search`, with its own objectives.
//! `cargo test --release --test search_contract -- --nocapture` prints the mean final
//! fitness per preset.

use evomotion_core::fitness::{Descriptor, DESCRIPTOR_COUNT};
use evomotion_core::rng::Rng;
use evomotion_core::search::archive::{Grid, GridAxis};
use evomotion_core::search::dga::{route_migrants, Deme, Dga, DgaParams};
use evomotion_core::search::presets::ABLATIONS;
use evomotion_core::search::{checkpoints, preset, preset_names, run_preset, AlgorithmSpec, Batch, Driver, Operators};

/// A box-structured synthetic genome: `dim` genes in [0, 1], uniform start, mutation
/// perturbs 1 + Poisson(1) genes by N(0, 0.1) (clipped), two-point crossover.
struct Boxes {
    dim: usize,
}

impl Operators for Boxes {
    fn dim(&self) -> usize {
        self.dim
    }
    fn init(&self, rng: &mut Rng, g: &mut [f64]) {
        for x in g {
            *x = rng.uniform();
        }
    }
    fn mutate(&self, rng: &mut Rng, g: &mut [f64]) {
        for _ in 0..1 + rng.poisson(1.0) {
            let i = rng.below(g.len());
            g[i] = (g[i] + 0.1 * rng.normal()).clamp(0.0, 1.0);
        }
    }
    fn crossover(&self, rng: &mut Rng, a: &mut [f64], b: &mut [f64]) {
        let (mut i, mut j) = (rng.below(a.len() + 1), rng.below(a.len() + 1));
        if i > j {
            std::mem::swap(&mut i, &mut j);
        }
        a[i..j].swap_with_slice(&mut b[i..j]);
    }
    fn bounds(&self, _gene: usize) -> (f64, f64) {
        (0.0, 1.0)
    }
    fn repair(&self, g: &mut [f64]) {
        for x in g {
            *x = x.clamp(0.0, 1.0);
        }
    }
}

const DIM: usize = 30;
const OPS: Boxes = Boxes { dim: DIM };

/// Separable, trap-free: optimum 0 at x = 0.7 in every gene.
fn sphere(g: &[f64]) -> f64 {
    -g.iter().map(|x| (x - 0.7) * (x - 0.7)).sum::<f64>()
}

/// The sphere, but invalid (−∞) for about 30 % of random genomes and NaN for 5 %.
fn holed(g: &[f64]) -> f64 {
    if g[0] < 0.3 {
        f64::NEG_INFINITY
    } else if g[1] < 0.05 {
        f64::NAN
    } else {
        sphere(g)
    }
}

fn driver(name: &str, budget: usize, seed: u64) -> Driver {
    let spec = preset(name).unwrap_or_else(|| panic!("no preset {name}"));
    let search = spec.build_on(DIM, GRID).unwrap_or_else(|e| panic!("{name}: {e}"));
    if search.descriptor_count() > 0 {
        Driver::mapping(search, DIM, budget, seed, GRID)
    } else {
        Driver::new(search, DIM, budget, seed)
    }
}

/// The synthetic behaviour: the first genes are the descriptors.
fn describe(g: &[f64]) -> &[f64] {
    &g[..DESCRIPTOR_COUNT]
}

/// A grid over the first two synthetic descriptors (genes 0 and 1), 10 × 10.
const GRID: Grid = Grid {
    x: GridAxis { descriptor: Descriptor::ALL[0], min: 0.0, max: 1.0, bins: 10 },
    y: GridAxis { descriptor: Descriptor::ALL[1], min: 0.0, max: 1.0, bins: 10 },
};

/// Reports one batch's fitness, with the synthetic descriptors when the run needs them.
fn report(d: &mut Driver, batch: &Batch, fitness: &[f64]) -> Result<(), String> {
    if d.describes() {
        let descriptors: Vec<f64> = batch.rows().flat_map(|g| describe(g).to_vec()).collect();
        d.report_described(&OPS, fitness, &descriptors)
    } else {
        d.report(&OPS, fitness)
    }
}

/// Runs to the end, a whole batch at a time (`Driver::run` with descriptors when needed).
fn run(d: &mut Driver, evaluate: &mut dyn FnMut(&Batch) -> Vec<f64>) {
    while let Some(batch) = d.next_batch(&OPS) {
        let batch = batch.clone();
        let fitness = evaluate(&batch);
        report(d, &batch, &fitness).unwrap();
    }
}

/// Runs to the end, one genome at a time (`Driver::run_each`, or `run_described`).
fn run_each(d: &mut Driver, evaluate: &mut dyn FnMut(&[f64]) -> f64) {
    if d.describes() {
        d.run_described(&OPS, &mut |g, out| {
            out.copy_from_slice(describe(g));
            evaluate(g)
        });
    } else {
        d.run_each(&OPS, evaluate);
    }
}

fn bits(curve: &[f64]) -> Vec<u64> {
    curve.iter().map(|x| x.to_bits()).collect()
}

/// A mapped run's archive as bits (every elite's cell, fitness, evaluation, descriptors
/// and genes); empty for a run that maps nothing.
fn archive_bits(d: &Driver) -> Vec<u64> {
    let mut flat = Vec::new();
    if let Some(a) = d.archive() {
        a.write_flat(0, &mut flat);
    }
    bits(&flat)
}

#[test]
fn preset_list_is_complete() {
    let names = preset_names();
    let expected = [
        "RGT",
        "GGA-1",
        "GGA-2",
        "SSGA-1",
        "SSGA-2",
        "DGA-1",
        "DGA-2",
        "DGA-3",
        "DGA-4",
        "EP1-1",
        "EP1-2",
        "EP2-1",
        "EP2-2",
        "SHC",
        "SPHC-1",
        "SPHC-2",
        "SPHC-3",
        "SPHC-4",
        "SPHC-5",
        "PGA",
        "CMA-ES",
        "sep-CMA-ES",
        "MAP-Elites",
    ];
    assert_eq!(names, expected);
    for name in names {
        let spec = preset(name).unwrap();
        let json = serde_json::to_string(&spec).unwrap();
        assert_eq!(serde_json::from_str::<AlgorithmSpec>(&json).unwrap(), spec, "{name}");
        assert!(spec.build(DIM).is_ok(), "{name}");
    }
}

#[test]
fn budget_is_exact_for_every_preset() {
    for name in preset_names() {
        for budget in [0, 1, 7, 999, 1001] {
            let mut d = driver(name, budget, 1);
            let mut rows = 0;
            let mut batches = 0;
            run(&mut d, &mut |b: &Batch| {
                assert_eq!(b.dim, DIM);
                assert!(!b.is_empty(), "{name}: empty batch");
                rows += b.len();
                batches += 1;
                b.rows().map(sphere).collect()
            });
            assert_eq!(rows, budget, "{name}: evaluated {rows} rows for budget {budget}");
            assert_eq!(d.evaluations(), budget, "{name}");
            assert_eq!(d.curve().len(), budget, "{name}");
            assert!(d.is_done() && d.next_batch(&OPS).is_none(), "{name}: asks past the budget");
            assert!(budget == 0 || batches > 0);
            let mut calls = 0;
            let mut objective = |g: &[f64]| {
                calls += 1;
                sphere(g)
            };
            match run_preset(&preset(name).unwrap(), &OPS, &mut objective, budget, 1) {
                Ok(r) => assert_eq!((calls, r.curve.len()), (budget, budget), "{name}: run_preset"),
                // An objective without behaviour cannot drive a quality-diversity search.
                Err(e) => assert!(d.describes() && e.contains("behaviour descriptors"), "{name}: {e}"),
            }
        }
    }
}

#[test]
fn curve_is_the_running_maximum_of_the_evaluations() {
    for name in preset_names() {
        let mut d = driver(name, 1500, 2);
        let mut seen = Vec::new();
        run_each(&mut d, &mut |g| {
            let f = sphere(g);
            seen.push(f);
            f
        });
        let curve = d.curve();
        assert_eq!(curve.len(), 1500);
        let mut best = f64::NEG_INFINITY;
        for (i, &f) in seen.iter().enumerate() {
            best = best.max(f);
            assert_eq!(curve[i].to_bits(), best.to_bits(), "{name}: curve[{i}]");
        }
        assert!(curve.windows(2).all(|w| w[0] <= w[1]), "{name}: best-so-far decreased");
        assert_eq!(d.best_fitness(), *curve.last().unwrap());
        let g = d.best_genome().expect("a valid genome").to_vec();
        assert_eq!(sphere(&g).to_bits(), d.best_fitness().to_bits(), "{name}: best genome does not score best");
        assert!(d.best_fitness() > curve[0], "{name}: no progress at all in 1500 evaluations");
        // The best is the first evaluation that reached the final best.
        let first = seen.iter().position(|&f| f == d.best_fitness()).unwrap() + 1;
        assert_eq!(d.best_at(), first, "{name}: best_at");
    }
}

#[test]
fn same_seed_same_curve_other_seed_other_curve() {
    for name in preset_names() {
        let run = |seed| {
            let mut d = driver(name, 1200, seed);
            run_each(&mut d, &mut sphere);
            let archive = archive_bits(&d);
            (d.into_result(), archive)
        };
        let ((a, archive_a), (b, archive_b), (c, _)) = (run(7), run(7), run(8));
        assert_eq!(archive_a, archive_b, "{name}: same seed, different archive");
        assert_eq!(bits(&a.curve), bits(&b.curve), "{name}: same seed, different curve");
        assert_eq!(bits(&a.best_genome), bits(&b.best_genome), "{name}");
        assert_ne!(bits(&a.curve), bits(&c.curve), "{name}: seeds 7 and 8 give the same curve");
    }
}

#[test]
fn results_do_not_depend_on_how_batches_are_split() {
    for name in preset_names() {
        let budget = 1333;
        let mut reference = driver(name, budget, 5);
        run_each(&mut reference, &mut sphere);
        // A "coordinator": every batch is cut into random chunks, the chunks are evaluated
        // last one first, and the values are collected by row index.
        let mut d = driver(name, budget, 5);
        let mut split = Rng::new(12345);
        while let Some(batch) = d.next_batch(&OPS) {
            let batch = batch.clone();
            assert_eq!(d.next_batch(&OPS), Some(&batch), "{name}: asking twice changed the batch");
            let mut chunks = Vec::new();
            let mut at = 0;
            while at < batch.len() {
                let len = (1 + split.below(5)).min(batch.len() - at);
                chunks.push(at..at + len);
                at += len;
            }
            let mut fitness = vec![f64::NAN; batch.len()];
            for chunk in chunks.into_iter().rev() {
                for i in chunk {
                    fitness[i] = sphere(batch.row(i));
                }
            }
            report(&mut d, &batch, &fitness).unwrap();
        }
        assert_eq!(bits(d.curve()), bits(reference.curve()), "{name}");
        assert_eq!(d.best_genome(), reference.best_genome(), "{name}");
        assert_eq!(archive_bits(&d), archive_bits(&reference), "{name}");
    }
}

/// A run whose lineage-independent rounds are climbed by `shards` shards (each its own
/// driver, as on its own worker), in looks-ahead of random lengths, replayed with every
/// shard's fitness; and, once the search has no independent rounds ahead, driven batch by
/// batch.
fn climbed(name: &str, objective: fn(&[f64]) -> f64, budget: usize, seed: u64, shards: usize) -> Vec<Driver> {
    let mut replicas: Vec<Driver> = (0..shards).map(|_| driver(name, budget, seed)).collect();
    let mut lengths = Rng::new(777 + shards as u64);
    while !replicas[0].is_done() {
        let ahead = replicas[0].independent_rounds();
        if ahead == 0 {
            for d in &mut replicas {
                let batch = d.next_batch(&OPS).unwrap().clone();
                d.report(&OPS, &batch.rows().map(objective).collect::<Vec<_>>()).unwrap();
            }
            continue;
        }
        let max_rounds = 1 + lengths.below(ahead.min(40));
        let climbs: Vec<_> = replicas
            .iter_mut()
            .enumerate()
            .map(|(s, d)| d.climb(&OPS, s, shards, max_rounds, &mut |g| objective(g)).unwrap())
            .collect();
        assert!(climbs.iter().all(|c| c.rounds == climbs[0].rounds), "{name}: the shards climbed different rounds");
        let parts: Vec<&[f64]> = climbs.iter().map(|c| c.fitness.as_slice()).collect();
        for d in &mut replicas {
            d.replay_climbed(&OPS, climbs[0].rounds, &parts).unwrap_or_else(|e| {
                panic!(
                    "{name} on {shards} shards at {} evaluations, {} rounds of max {max_rounds}: {e}",
                    d.evaluations(),
                    climbs[0].rounds
                )
            });
        }
    }
    replicas
}

#[test]
fn climbing_independent_rounds_on_shards_equals_the_driver_bit_for_bit() {
    let mut climbable = Vec::new();
    for name in preset_names() {
        if driver(name, 10, 0).independent_rounds() == 0 {
            continue;
        }
        climbable.push(name.to_string());
        for objective in [sphere as fn(&[f64]) -> f64, holed] {
            let budget = 2345;
            let mut reference = driver(name, budget, 9);
            reference.run_each(&OPS, &mut |g| objective(g));
            for shards in [1, 2, 3, 7] {
                for d in climbed(name, objective, budget, 9, shards) {
                    assert_eq!(bits(d.curve()), bits(reference.curve()), "{name} on {shards} shards");
                    assert_eq!(d.best_genome(), reference.best_genome(), "{name} on {shards} shards");
                    assert_eq!(d.best_at(), reference.best_at(), "{name} on {shards} shards");
                    assert_eq!(d.invalid(), reference.invalid(), "{name} on {shards} shards");
                }
            }
        }
    }
    // The hill climbers between reseeds and random generate-and-test; nothing else.
    assert_eq!(climbable, ["RGT", "SPHC-1", "SPHC-2", "SPHC-3", "SPHC-4", "SPHC-5"]);
}

#[test]
fn a_climb_hands_the_lanes_pairs_of_rows() {
    // SPHC-1 on 2 shards has five rows a round: each round's odd row goes with a row of the
    // next round, asked ahead, and that row is the real one (its lineage's fitness was known).
    for objective in [sphere as fn(&[f64]) -> f64, holed] {
        let mut d = driver("SPHC-1", 4000, 5);
        let (mut calls, mut odd, mut rows) = (0, 0, 0);
        let climb = d
            .climb_rows(&OPS, 1, 2, 60, true, &mut |r| {
                calls += 1;
                rows += r.len();
                odd += r.len() % 2;
                r.iter().map(|g| objective(g)).collect()
            })
            .unwrap();
        assert_eq!((climb.rounds, climb.fitness.len()), (60, 60 * 5));
        assert!(odd <= 1, "{odd} of {calls} calls had an odd number of rows");
        assert_eq!(rows, climb.fitness.len(), "every row asked ahead was the real one");
    }
}

#[test]
fn a_replay_that_does_not_fit_its_climb_is_refused() {
    let mut d = driver("SPHC-1", 500, 1);
    let climb = d.climb(&OPS, 0, 2, 5, &mut |g| sphere(g)).unwrap();
    // Shard 1's values missing, or too many: refused, and nothing was reported.
    assert!(d.replay_climbed(&OPS, climb.rounds, &[&climb.fitness, &[]]).is_err());
    let mut d = driver("SPHC-1", 500, 1);
    let climb = d.climb(&OPS, 0, 1, 5, &mut |g| sphere(g)).unwrap();
    let mut more = climb.fitness.clone();
    more.push(0.0);
    assert!(d.replay_climbed(&OPS, climb.rounds, &[&more]).is_err());
    // Operators whose draws depend on the genome's values break the lineages: the replay
    // says so instead of going on with other rows than those evaluated.
    struct Greedy;
    impl Operators for Greedy {
        fn dim(&self) -> usize {
            OPS.dim()
        }
        fn init(&self, rng: &mut Rng, g: &mut [f64]) {
            OPS.init(rng, g)
        }
        fn mutate(&self, rng: &mut Rng, g: &mut [f64]) {
            OPS.mutate(rng, g);
            if g[0] > 0.5 {
                OPS.mutate(rng, g);
            }
        }
        fn crossover(&self, rng: &mut Rng, a: &mut [f64], b: &mut [f64]) {
            OPS.crossover(rng, a, b)
        }
        fn bounds(&self, gene: usize) -> (f64, f64) {
            OPS.bounds(gene)
        }
        fn repair(&self, g: &mut [f64]) {
            OPS.repair(g)
        }
    }
    let mut shards: Vec<Driver> = (0..2).map(|_| driver("SPHC-1", 500, 1)).collect();
    let climbs: Vec<_> =
        shards.iter_mut().enumerate().map(|(s, d)| d.climb(&Greedy, s, 2, 30, &mut |g| sphere(g)).unwrap()).collect();
    let parts: Vec<&[f64]> = climbs.iter().map(|c| c.fitness.as_slice()).collect();
    let refused = shards.iter_mut().filter_map(|d| d.replay_climbed(&Greedy, climbs[0].rounds, &parts).err()).count();
    assert!(refused > 0, "a replay over broken lineages went through");
    // An algorithm that couples its rows every round cannot be climbed.
    assert!(driver("GGA-1", 500, 1).climb(&OPS, 0, 1, 5, &mut |g| sphere(g)).is_err());
}

#[test]
fn invalid_evaluations_are_counted_and_never_best() {
    for name in preset_names() {
        let mut d = driver(name, 2000, 3);
        let mut invalid = 0;
        let mut first_valid = None;
        let mut n = 0;
        run_each(&mut d, &mut |g| {
            let f = holed(g);
            if !f.is_finite() {
                invalid += 1;
            } else if first_valid.is_none() {
                first_valid = Some(n);
            }
            n += 1;
            f
        });
        assert!(invalid > 0, "{name}: the objective produced no invalid evaluation");
        assert_eq!(d.invalid(), invalid, "{name}: invalid count");
        let first = first_valid.expect("some valid evaluation");
        let curve = d.curve();
        assert!(curve[..first].iter().all(|&f| f == f64::NEG_INFINITY));
        assert!(curve[first..].iter().all(|f| f.is_finite()), "{name}: an invalid value became the best");
        let best = d.best_genome().unwrap();
        assert!(holed(best).is_finite() && holed(best) == d.best_fitness(), "{name}");
    }
}

#[test]
fn degenerate_objectives_do_not_break_any_algorithm() {
    type Objective = fn(&[f64]) -> f64;
    let objectives: [(&str, Objective); 3] =
        [("always invalid", |_| f64::NEG_INFINITY), ("always NaN", |_| f64::NAN), ("flat", |_| 1.0)];
    for name in preset_names() {
        for (label, f) in objectives {
            let mut d = driver(name, 900, 4);
            run_each(&mut d, &mut |g| f(g));
            assert_eq!(d.evaluations(), 900, "{name}, {label}");
            if label == "flat" {
                assert_eq!((d.invalid(), d.best_fitness()), (0, 1.0), "{name}, {label}");
            } else {
                assert_eq!(d.invalid(), 900, "{name}, {label}");
                assert_eq!(d.best_fitness(), f64::NEG_INFINITY, "{name}, {label}");
                assert!(d.best_genome().is_none(), "{name}, {label}");
            }
        }
    }
}

#[test]
fn every_ec_algorithm_beats_random_generate_and_test() {
    const SEEDS: u64 = 5;
    const BUDGET: usize = 4000;
    let mean_final = |name: &str| {
        (0..SEEDS)
            .map(|seed| {
                let mut d = driver(name, BUDGET, seed);
                run_each(&mut d, &mut sphere);
                d.best_fitness()
            })
            .sum::<f64>()
            / SEEDS as f64
    };
    let rgt = mean_final("RGT");
    println!("mean final fitness, −Σ(x − 0.7)² over {DIM} genes, {BUDGET} evaluations, {SEEDS} seeds:");
    println!("  {:<7} {:>9.4}", "RGT", rgt);
    let mut losers = Vec::new();
    for name in preset_names().iter().filter(|&&n| n != "RGT") {
        let m = mean_final(name);
        println!("  {name:<7} {m:>9.4}");
        if m <= rgt || m.is_nan() {
            losers.push(format!("{name} ({m:.4})"));
        }
    }
    assert!(losers.is_empty(), "not ahead of RGT ({rgt:.4}): {losers:?}");
}

/// The coordinator of `dga`'s doc: whole demes on `workers` workers, each running its demes
/// for an epoch without contact, migrants exchanged at epoch boundaries. Returns the curve.
fn dga_on_workers(params: &DgaParams, budget: usize, seed: u64, workers: usize) -> (Vec<f64>, usize) {
    let d = params.demes;
    // Deme k lives on worker k % workers; workers hold their demes in their own order.
    let mut pool: Vec<Vec<Deme>> = (0..workers).map(|_| Vec::new()).collect();
    for k in 0..d {
        pool[k % workers].push(Deme::new(k, params, seed));
    }
    let mut log: Vec<(usize, f64)> = Vec::new();
    let mut active = vec![true; d];
    // One step of a deme: evaluate the rows inside the budget; a cut batch ends the deme.
    let step = |deme: &mut Deme, active: &mut [bool], log: &mut Vec<(usize, f64)>| {
        let k = deme.index();
        if !active[k] {
            return;
        }
        let batch = deme.ask(&OPS);
        let base = deme.evaluations();
        let mut fitness = Vec::new();
        for (j, row) in batch.rows().enumerate() {
            let at = params.evaluation_index(k, base + j);
            if at >= budget {
                active[k] = false;
                return;
            }
            let f = sphere(row);
            log.push((at, f));
            fitness.push(f);
        }
        deme.tell(&batch, &fitness);
    };
    // Initial populations; workers run in reverse order to show that order is irrelevant.
    for w in (0..workers).rev() {
        for deme in &mut pool[w] {
            step(deme, &mut active, &mut log);
        }
    }
    let mut migrants_moved = 0;
    while active.iter().any(|&a| a) {
        for w in (0..workers).rev() {
            for deme in &mut pool[w] {
                for _ in 0..params.migration_interval {
                    step(deme, &mut active, &mut log);
                }
            }
        }
        // Epoch boundary: gather outboxes in deme order, route, deliver.
        let mut outgoing = Vec::new();
        for k in 0..d {
            outgoing.extend(pool[k % workers].iter_mut().find(|m| m.index() == k).unwrap().take_migrants());
        }
        migrants_moved += outgoing.len();
        for (k, inbound) in route_migrants(outgoing, d).into_iter().enumerate() {
            pool[k % workers].iter_mut().find(|m| m.index() == k).unwrap().receive(inbound);
        }
    }
    log.sort_by_key(|&(at, _)| at);
    assert!(log.iter().enumerate().all(|(i, &(at, _))| i == at), "evaluation indices are not 0..budget");
    let mut best = f64::NEG_INFINITY;
    (
        log.iter()
            .map(|&(_, f)| {
                best = best.max(f);
                best
            })
            .collect(),
        migrants_moved,
    )
}

#[test]
fn dga_with_demes_on_workers_matches_the_driver_bit_for_bit() {
    for (migration_rate, interval) in [(0.05, 1), (0.3, 1), (0.3, 3)] {
        let params = DgaParams {
            demes: 5,
            population: 40,
            mutation_rate: 0.1,
            crossover_rate: 0.6,
            selection_pressure: 2.0,
            migration_rate,
            migration_interval: interval,
        };
        let budget = 1237; // 200 initial + 103 rounds of 10 + 7: the last round is cut
        let mut d = Driver::new(Box::new(Dga::new(params.clone())), DIM, budget, 9);
        run_each(&mut d, &mut sphere);
        for workers in [1, 2, 4] {
            let (curve, moved) = dga_on_workers(&params, budget, 9, workers);
            assert!(moved > 0, "no migration happened: the test would prove nothing");
            assert_eq!(bits(&curve), bits(d.curve()), "rate {migration_rate}, interval {interval}, {workers} workers");
        }
    }
    // The epoch length matters (so the test above is not vacuous about migration).
    let curve_for = |interval| {
        let p = DgaParams {
            demes: 5,
            population: 40,
            mutation_rate: 0.1,
            crossover_rate: 0.6,
            selection_pressure: 2.0,
            migration_rate: 0.3,
            migration_interval: interval,
        };
        dga_on_workers(&p, 1237, 9, 2).0
    };
    assert_ne!(bits(&curve_for(1)), bits(&curve_for(3)));
}

#[test]
fn run_preset_results_and_checkpoints() {
    let spec = preset("SPHC-1").unwrap();
    let r = run_preset(&spec, &OPS, &mut sphere, 950, 0).unwrap();
    assert_eq!(r.curve.len(), 950);
    assert_eq!(r.best_fitness, r.curve[949]);
    assert_eq!(sphere(&r.best_genome), r.best_fitness);
    assert_eq!(r.invalid, 0);
    let cp = checkpoints(&r.curve, 100);
    let counts: Vec<usize> = cp.iter().map(|c| c.evaluations).collect();
    assert_eq!(counts, vec![100, 200, 300, 400, 500, 600, 700, 800, 900, 950]);
    assert!(cp.iter().all(|c| c.best == r.curve[c.evaluations - 1]));
    assert_eq!(r.checkpoints(100), cp);
    let mut bad = spec.clone();
    bad.mutation_rate = Some(2.0);
    let err = run_preset(&bad, &OPS, &mut sphere, 10, 0).unwrap_err();
    assert!(err.contains("mutationRate"), "{err}");
}

/// Genes in [−5, 5] for the standard test functions: uniform start (CMA-ES uses only
/// `init`, `bounds` and `repair`).
struct Reals {
    dim: usize,
}

impl Operators for Reals {
    fn dim(&self) -> usize {
        self.dim
    }
    fn init(&self, rng: &mut Rng, g: &mut [f64]) {
        for x in g {
            *x = rng.range(-5.0, 5.0);
        }
    }
    fn mutate(&self, _rng: &mut Rng, _g: &mut [f64]) {}
    fn crossover(&self, _rng: &mut Rng, _a: &mut [f64], _b: &mut [f64]) {}
    fn bounds(&self, _gene: usize) -> (f64, f64) {
        (-5.0, 5.0)
    }
    fn repair(&self, _g: &mut [f64]) {}
}

/// Median evaluations sep-CMA-ES needs to bring `f` below 1e-8, over 11 seeds.
fn sep_cma_evaluations(f: fn(&[f64]) -> f64, dim: usize) -> usize {
    let ops = Reals { dim };
    let mut needed: Vec<usize> = (0..11)
        .map(|seed| {
            // σ₀ = 0.1 of the box = 1.0 in the function's units, as in the reference runs.
            let spec = AlgorithmSpec { sigma0: Some(0.1), ..preset("sep-CMA-ES").unwrap() };
            let mut d = Driver::new(spec.build(dim).unwrap(), dim, 60_000, seed);
            d.run_each(&ops, &mut |g| -f(g));
            d.curve().iter().position(|&b| b >= -1e-8).map(|i| i + 1).unwrap_or(usize::MAX)
        })
        .collect();
    needed.sort();
    needed[5]
}

#[test]
fn sep_cma_es_needs_the_evaluations_of_the_reference_implementation() {
    // Reference: pycma 4.6.0, `cma.CMAEvolutionStrategy(x0, 1.0, {'CMA_diagonal': True,
    // 'CMA_active': False, 'ftarget': 1e-8})` with x0 uniform in [−5, 5]ⁿ, median of 11
    // seeds: sphere 1,320 (n = 10) and 3,710 (n = 30); the separable ellipsoid
    // Σ 10^(6(i−1)/(n−1)) xᵢ² 2,910 and 10,010.
    fn sphere(x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum()
    }
    fn ellipsoid(x: &[f64]) -> f64 {
        let n = x.len() as f64;
        x.iter().enumerate().map(|(i, v)| libm::pow(10.0, 6.0 * i as f64 / (n - 1.0)) * v * v).sum()
    }
    // The step-size control is the same (CSA), so on the sphere the two agree within 15%.
    // pycma's learning rates of the diagonal are its own, tuned variant; ours are the
    // paper's ((n + 2)/3 times the full-matrix rates) and learn the ellipsoid a little
    // faster: within 0.7–1.15 of pycma's evaluations.
    let mut ellipsoid_cost = vec![];
    for (name, f, dim, reference, band) in [
        ("sphere", sphere as fn(&[f64]) -> f64, 10, 1320.0, (0.85, 1.15)),
        ("sphere", sphere, 30, 3710.0, (0.85, 1.15)),
        ("ellipsoid", ellipsoid, 10, 2910.0, (0.7, 1.15)),
        ("ellipsoid", ellipsoid, 30, 10010.0, (0.7, 1.15)),
    ] {
        let ours = sep_cma_evaluations(f, dim) as f64;
        println!("{name} n = {dim}: {ours} evaluations (pycma {reference})");
        let ratio = ours / reference;
        assert!(ratio > band.0 && ratio < band.1, "{name} n = {dim}: {ours} evaluations against pycma's {reference}");
        if name == "ellipsoid" {
            ellipsoid_cost.push(ours);
        }
    }
    // Ros & Hansen's point: on a separable ill-conditioned function the cost grows linearly
    // with n (a full-matrix CMA-ES needs about n² there): 3× the genes, at most 4× the cost.
    assert!(ellipsoid_cost[1] / ellipsoid_cost[0] < 4.0, "ellipsoid: {ellipsoid_cost:?}");
}

/// Every preset an ablation applies to, with the ablation's non-default values
/// (MODEL.md §5.8).
fn ablated_specs() -> Vec<(String, AlgorithmSpec)> {
    let mut out = Vec::new();
    for name in preset_names() {
        let base = preset(name).unwrap();
        for a in ABLATIONS.iter().filter(|a| a.algorithms.contains(&base.algorithm)) {
            for value in &a.values[1..] {
                let mut json = serde_json::to_value(&base).unwrap();
                let v: serde_json::Value =
                    serde_json::from_str(value).unwrap_or(serde_json::Value::String(value.to_string()));
                json[a.name] = v;
                let spec: AlgorithmSpec =
                    serde_json::from_value(json).unwrap_or_else(|e| panic!("{name} {}={value}: {e}", a.name));
                out.push((format!("{name} {}={value}", a.name), spec));
            }
        }
    }
    out
}

#[test]
fn ablated_variants_keep_the_contract() {
    let specs = ablated_specs();
    assert!(specs.len() > 30, "{} ablated variants", specs.len());
    for (label, spec) in &specs {
        let make = |budget: usize, seed: u64| {
            let search = spec.build_on(DIM, GRID).unwrap_or_else(|e| panic!("{label}: {e}"));
            if search.descriptor_count() > 0 {
                Driver::mapping(search, DIM, budget, seed, GRID)
            } else {
                Driver::new(search, DIM, budget, seed)
            }
        };
        // Exact budget, a running-maximum curve, bit-identical reruns.
        let mut a = make(1001, 4);
        let mut seen = Vec::new();
        run_each(&mut a, &mut |g| {
            seen.push(sphere(g));
            sphere(g)
        });
        assert_eq!((seen.len(), a.curve().len()), (1001, 1001), "{label}");
        let mut best = f64::NEG_INFINITY;
        for (i, &f) in seen.iter().enumerate() {
            best = best.max(f);
            assert_eq!(a.curve()[i].to_bits(), best.to_bits(), "{label}: curve[{i}]");
        }
        let mut b = make(1001, 4);
        run_each(&mut b, &mut sphere);
        assert_eq!(bits(a.curve()), bits(b.curve()), "{label}: same seed, different curve");
        // Batches cut in pieces evaluated in any order: the same run.
        let mut c = make(1001, 4);
        let mut split = Rng::new(77);
        while let Some(batch) = c.next_batch(&OPS) {
            let batch = batch.clone();
            let mut fitness = vec![f64::NAN; batch.len()];
            let mut order: Vec<usize> = (0..batch.len()).collect();
            for i in (1..order.len()).rev() {
                order.swap(i, split.below(i + 1));
            }
            for i in order {
                fitness[i] = sphere(batch.row(i));
            }
            report(&mut c, &batch, &fitness).unwrap();
        }
        assert_eq!(bits(c.curve()), bits(a.curve()), "{label}: split");
    }
    // The defaults written out are the presets themselves.
    let mut spec = preset("SPHC-1").unwrap();
    spec.accept_equal = Some(false);
    let (mut x, mut y) = (Driver::new(spec.build(DIM).unwrap(), DIM, 700, 1), driver("SPHC-1", 700, 1));
    run_each(&mut x, &mut sphere);
    run_each(&mut y, &mut sphere);
    assert_eq!(bits(x.curve()), bits(y.curve()));
}
