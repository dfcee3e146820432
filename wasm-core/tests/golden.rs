//! Determinism goldens: fitness bits and trace hashes for fixed figures, problems and
//! genomes (`determinism.json`), and a short run of every algorithm preset on the default
//! problem (`search.json`), committed under `tests/golden/` at the repository top. The
//! vitest suite (`tests/wasm/golden.test.ts`) checks the same files against the WASM build.
//!
//! After an intended change of results: bump `PHYSICS_VERSION`, then regenerate with
//! `UPDATE_GOLDEN=1 cargo test --release --test golden`.

use evomotion_core::experiment::{Algorithm, Run, RunSpec};
use evomotion_core::figure::presets;
use evomotion_core::fitness::problems;
use evomotion_core::physics::{PhysicsModel, PhysicsSettings};
use evomotion_core::scenario::{fnv1a_f64, Config, Scenario};
use evomotion_core::search::preset_names;
use evomotion_core::PHYSICS_VERSION;
use serde_json::{json, Value};
use std::path::PathBuf;

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/golden")
}

/// The cases: every figure on the jump, and Mr. Star-Man on every problem, two seeds each.
fn cases() -> Vec<(&'static str, &'static str, u64)> {
    let mut out = vec![];
    for (fig, _) in presets::all() {
        for seed in [1, 2] {
            out.push((fig, "jump", seed));
        }
    }
    for (prob, _, _) in problems::all().into_iter().skip(1) {
        for seed in [1, 2] {
            out.push(("star-man", prob, seed));
        }
    }
    out
}

/// The determinism cases' rows under `physics`.
fn case_rows(physics: &PhysicsSettings) -> Vec<Value> {
    let mut rows = vec![];
    for (fig, prob, seed) in cases() {
        let fitness = problems::all().into_iter().find(|p| p.0 == prob).unwrap().2;
        let s =
            Scenario::new(Config { figure: presets::by_id(fig).unwrap(), physics: physics.clone(), fitness }).unwrap();
        let g = s.random_genome(seed);
        let e = s.evaluate(&g);
        let trace = s.trace_flat(&g);
        rows.push(json!({
            "figure": fig,
            "problem": prob,
            "seed": seed,
            "fitness": e.fitness,
            "fitnessBits": format!("{:016x}", e.fitness.to_bits()),
            "genomeHash": format!("{:016x}", fnv1a_f64(&g)),
            "traceHash": format!("{:016x}", fnv1a_f64(&trace)),
        }));
    }
    rows
}

fn compute() -> Value {
    json!({ "physicsVersion": PHYSICS_VERSION, "cases": case_rows(&PhysicsSettings::default()) })
}

#[test]
fn results_match_the_committed_goldens() {
    let path = golden_dir().join("determinism.json");
    let now = compute();
    if std::env::var("UPDATE_GOLDEN").is_ok() {
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
        // The single value the foundation's e2e test shows in the page.
        let star = &now["cases"][0];
        assert_eq!((star["figure"].as_str(), star["seed"].as_u64()), (Some("star-man"), Some(1)));
        let fit = json!({ "star_jump_random_seed1": star["fitness"] });
        std::fs::write(golden_dir().join("fitness.json"), serde_json::to_string_pretty(&fit).unwrap() + "\n").unwrap();
        return;
    }
    let committed: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("tests/golden/determinism.json")).unwrap();
    assert_eq!(
        committed["physicsVersion"], now["physicsVersion"],
        "PHYSICS_VERSION changed: regenerate the goldens (UPDATE_GOLDEN=1) in the same commit"
    );
    let (a, b) = (committed["cases"].as_array().unwrap(), now["cases"].as_array().unwrap());
    assert_eq!(a.len(), b.len());
    for (c, n) in a.iter().zip(b) {
        assert_eq!(c, n, "results changed without a PHYSICS_VERSION bump");
    }
    let fit: Value =
        serde_json::from_str(&std::fs::read_to_string(golden_dir().join("fitness.json")).unwrap()).unwrap();
    assert_eq!(fit["star_jump_random_seed1"], now["cases"][0]["fitness"]);
}

/// Budget and seed of the search goldens: enough generations for every algorithm to select,
/// recombine and (CMA-ES) decompose its covariance at least once.
pub const SEARCH_BUDGET: usize = 800;
const SEARCH_SEED: u64 = 3;

/// A search golden's run of `preset` on `config`, done: [`SEARCH_BUDGET`] evaluations from
/// [`SEARCH_SEED`].
fn golden_run(config: Config, preset: &str) -> Run {
    let spec = RunSpec {
        config,
        algorithm: Algorithm::Preset { preset: preset.into() },
        budget: SEARCH_BUDGET,
        seed: SEARCH_SEED,
        grid: None,
    };
    let mut run = Run::new(&spec).unwrap();
    run.step(SEARCH_BUDGET);
    run
}

fn search_goldens() -> Value {
    let rows: Vec<Value> = preset_names()
        .iter()
        .map(|name| {
            let run = golden_run(Config::default_problem(), name);
            let d = run.driver();
            json!({
                "preset": name,
                "bestFitnessBits": format!("{:016x}", d.best_fitness().to_bits()),
                "bestGenomeHash": format!("{:016x}", fnv1a_f64(d.best_genome().unwrap_or(&[]))),
                "curveHash": format!("{:016x}", fnv1a_f64(d.curve())),
            })
        })
        .collect();
    json!({
        "physicsVersion": PHYSICS_VERSION,
        "budget": SEARCH_BUDGET,
        "seed": SEARCH_SEED,
        "runs": rows,
        "atlasGrid": serde_json::from_str::<Value>(ATLAS_GRID).unwrap(),
        "atlas": atlas_goldens(),
    })
}

/// The behaviour grid of the atlas goldens: airtime × distance, 10 × 8 cells over what
/// random and early controllers do (short hops, small shuffles).
pub const ATLAS_GRID: &str = r#"{"x":{"descriptor":"airtime","min":0,"max":0.5,"bins":10},"y":{"descriptor":"distance","min":-0.3,"max":0.3,"bins":8}}"#;

/// The runs of the atlas goldens: MAP-Elites past its random start, and SPHC-1 mapped on
/// the same grid. Their archives (`Archive::write_flat`) are hashed too.
pub fn atlas_specs() -> Vec<(&'static str, Algorithm)> {
    let map_elites =
        r#"{"algorithm":"mapelites","population":20,"mutationRate":1,"crossoverRate":0.3,"initialSamples":200}"#;
    vec![
        ("MAP-Elites, 200 initial samples", serde_json::from_str(map_elites).unwrap()),
        ("SPHC-1, mapped", Algorithm::Preset { preset: "SPHC-1".into() }),
    ]
}

fn atlas_goldens() -> Vec<Value> {
    atlas_specs()
        .into_iter()
        .map(|(name, algorithm)| {
            let spec = RunSpec {
                config: Config::default_problem(),
                algorithm,
                budget: SEARCH_BUDGET,
                seed: SEARCH_SEED,
                grid: Some(serde_json::from_str(ATLAS_GRID).unwrap()),
            };
            let mut run = Run::new(&spec).unwrap();
            run.step(SEARCH_BUDGET);
            let d = run.driver();
            if name.starts_with("SPHC-1") {
                // Mapping what a search finds does not change what it finds.
                let mut plain = Run::new(&RunSpec { grid: None, ..spec.clone() }).unwrap();
                plain.step(SEARCH_BUDGET);
                assert_eq!(plain.driver().curve(), d.curve());
            }
            let archive = d.archive().expect("a mapped run");
            let mut flat = Vec::new();
            archive.write_flat(0, &mut flat);
            json!({
                "name": name,
                "algorithm": spec.algorithm,
                "bestFitnessBits": format!("{:016x}", d.best_fitness().to_bits()),
                "curveHash": format!("{:016x}", fnv1a_f64(d.curve())),
                "cells": archive.filled().len(),
                "qdScoreBits": format!("{:016x}", archive.qd_score().to_bits()),
                "archiveHash": format!("{:016x}", fnv1a_f64(&flat)),
            })
        })
        .collect()
}

#[test]
fn searches_match_the_committed_goldens() {
    let path = golden_dir().join("search.json");
    let now = search_goldens();
    if std::env::var("UPDATE_GOLDEN").is_ok() {
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
        return;
    }
    let committed: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("tests/golden/search.json")).unwrap();
    for (c, n) in committed["runs"].as_array().unwrap().iter().zip(now["runs"].as_array().unwrap()) {
        assert_eq!(
            c, n,
            "a search's results changed: if intended, bump PHYSICS_VERSION and regenerate (UPDATE_GOLDEN=1)"
        );
    }
    assert_eq!(committed, now);
}

#[test]
fn evaluation_is_repeatable_and_order_independent() {
    let s = Scenario::new(Config::default_problem()).unwrap();
    let genomes: Vec<Vec<f64>> = (0..20).map(|k| s.random_genome(k)).collect();
    let forward: Vec<u64> = genomes.iter().map(|g| s.evaluate(g).fitness.to_bits()).collect();
    let backward: Vec<u64> = genomes.iter().rev().map(|g| s.evaluate(g).fitness.to_bits()).collect();
    assert_eq!(forward, backward.into_iter().rev().collect::<Vec<_>>());
    // The trace replays exactly the evaluated motion.
    for g in &genomes[..3] {
        assert_eq!(s.trace(g).0, s.evaluate(g));
    }
}

#[test]
fn a_trace_computed_in_pieces_equals_the_trace_at_once() {
    for (figure, problem) in [("star-man", "jump"), ("lamp", "walk"), ("biped", "somersault")] {
        let fitness = problems::all().into_iter().find(|p| p.0 == problem).unwrap().2;
        let figure = presets::all().into_iter().find(|f| f.0 == figure).unwrap().1;
        let scenario = Scenario::new(Config { figure, physics: PhysicsSettings::default(), fitness }).unwrap();
        for seed in 0..4 {
            let genome = scenario.random_genome(seed);
            let mut frames = Vec::new();
            let mut sim = scenario.start(&genome, |w, c, s| frames.push(evomotion_core::scenario::Frame::of(w, c, s)));
            // Pieces that do not line up with control ticks.
            while !sim.advance(
                &scenario,
                37,
                |w, c, s| frames.push(evomotion_core::scenario::Frame::of(w, c, s)),
                |_| {},
            ) {}
            let pieces = scenario.encode_trace(&sim.finish(&scenario), &frames);
            let whole = scenario.trace_flat(&genome);
            assert_eq!(fnv1a_f64(&pieces), fnv1a_f64(&whole), "{problem} seed {seed}");
            assert_eq!(pieces.len(), whole.len());
        }
    }
}

/// The strength-limited model's goldens (`dynamic.json`): the determinism cases with
/// `"model": "dynamic"`, and a short SPHC-1 run with recall on the default problem. That
/// model is not the default yet, so its results may change without a PHYSICS_VERSION bump
/// (regenerate with `UPDATE_GOLDEN=1`); they must agree with the WASM build's
/// (`tests/wasm/golden.test.ts`).
fn dynamic_goldens() -> Value {
    let physics = PhysicsSettings { model: PhysicsModel::Dynamic, ..Default::default() };
    let rows = case_rows(&physics);
    let mut config = Config::default_problem();
    config.physics = physics;
    let run = golden_run(config, "SPHC-1");
    let d = run.driver();
    json!({
        "cases": rows,
        "search": {
            "preset": "SPHC-1",
            "budget": SEARCH_BUDGET,
            "seed": SEARCH_SEED,
            "bestFitnessBits": format!("{:016x}", d.best_fitness().to_bits()),
            "curveHash": format!("{:016x}", fnv1a_f64(d.curve())),
        },
    })
}

/// With `UPDATE_GOLDEN` set, write `now` to the golden file `name` (and give None); else
/// the committed file.
fn written_or_committed(name: &str, now: &Value) -> Option<Value> {
    let path = golden_dir().join(name);
    if std::env::var("UPDATE_GOLDEN").is_ok() {
        std::fs::write(&path, serde_json::to_string_pretty(now).unwrap() + "\n").unwrap();
        return None;
    }
    Some(
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap_or_else(|_| panic!("tests/golden/{name}")))
            .unwrap(),
    )
}

#[test]
fn dynamic_results_match_the_committed_goldens() {
    let now = dynamic_goldens();
    if let Some(committed) = written_or_committed("dynamic.json", &now) {
        assert_eq!(
            committed, now,
            "the strength-limited model's results changed: regenerate tests/golden/dynamic.json"
        );
    }
}
