//! The physics on the motions the search produces (docs/physics.md §7): the best controller
//! of every algorithm preset of the committed studies ([`STUDIES`]: Mr. Star-Man, 40,000
//! evaluations per run, 30 runs per preset on the jump, 10 on the walk, the clearance, the
//! somersault and the leap),
//! re-simulated at dt/10 and with every contact parameter scaled by ¼ and 4, with their
//! push-off forces and take-off speeds. A study made with another physics version (one
//! still to be re-run) is replaced by the controllers of `tests/golden/evolved.json`
//! (regenerate: `cargo run --release --example convergence -- 4000 2.5 ../tests/golden/evolved.json`).

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine;
use evomotion_core::audit::{audit, Audit};
use evomotion_core::fitness::problems;
use evomotion_core::physics::PhysicsSettings;
use evomotion_core::scenario::Config;
use evomotion_core::PHYSICS_VERSION;
use serde_json::Value;
use std::path::{Path, PathBuf};

struct Case {
    label: String,
    problem: String,
    audit: Audit,
}

/// The studies audited, by problem: directories under `results/`.
const STUDIES: [(&str, &str); 5] = [
    ("jump", "star-man-jump-30"),
    ("walk", "star-man-walk"),
    ("clearance", "star-man-clearance"),
    ("somersault", "star-man-somersault"),
    ("leap", "star-man-leap"),
];

fn top() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A controller to audit: label, configuration, genome and the fitness it was recorded with.
struct Controller {
    label: String,
    config: Config,
    genome: Vec<f64>,
    fitness: f64,
}

/// A genome as studies store it: base64url (no padding) of its little-endian f64 bits.
fn decode_genome(text: &str) -> Vec<f64> {
    let bytes = URL_SAFE_NO_PAD.decode(text).expect("a base64url genome");
    bytes.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect()
}

/// The best run of every preset of the study in `dir`, or `None` if the study was made with
/// another physics version.
fn study_bests(dir: &Path, problem: &str) -> Option<Vec<Controller>> {
    let study: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("study.json")).ok()?).ok()?;
    if study["physicsVersion"] != PHYSICS_VERSION {
        return None;
    }
    let config: Config = serde_json::from_value(study["config"].clone()).expect("the study's configuration");
    let finals = std::fs::read_to_string(dir.join("finals.csv")).expect("finals.csv");
    let mut lines = finals.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("finals.csv has no {name}"));
    let (preset, seed, best, genome) = (col("preset"), col("seed"), col("best"), col("genome"));
    let mut bests: std::collections::BTreeMap<String, (f64, String, String)> = Default::default();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let fitness: f64 = f[best].parse().unwrap();
        let entry = bests.entry(f[preset].to_string()).or_insert((f64::NEG_INFINITY, String::new(), String::new()));
        if fitness > entry.0 {
            *entry = (fitness, f[seed].to_string(), f[genome].to_string());
        }
    }
    Some(
        bests
            .into_iter()
            .map(|(p, (fitness, seed, g))| Controller {
                label: format!("{problem} {p} seed {seed}"),
                config: config.clone(),
                genome: decode_genome(&g),
                fitness,
            })
            .collect(),
    )
}

/// The fixture's controllers of `problem` (evolved for a few thousand evaluations).
fn fixture(problem: &str) -> Vec<Controller> {
    let path = top().join("tests/golden/evolved.json");
    let fixture: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(fixture["physicsVersion"], PHYSICS_VERSION, "the fixture is of another physics version: regenerate it");
    let fitness = problems::all().into_iter().find(|p| p.0 == problem).unwrap().2;
    let config =
        Config { figure: evomotion_core::figure::presets::star_man(), physics: PhysicsSettings::default(), fitness };
    fixture["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["problem"] == problem)
        .map(|c| {
            let label = format!("{problem} {} seed {} (fixture)", c["preset"].as_str().unwrap(), c["seed"]);
            let genome: Vec<f64> = serde_json::from_value(c["genome"].clone()).unwrap();
            Controller { label, config: config.clone(), genome, fitness: c["fitness"].as_f64().unwrap() }
        })
        .collect()
}

fn cases() -> Vec<Case> {
    let mut cases = vec![];
    for (problem, dir) in STUDIES {
        let controllers = study_bests(&top().join("results").join(dir), problem).unwrap_or_else(|| {
            println!("results/{dir} is of another physics version: the fixture's {problem} controllers instead");
            fixture(problem)
        });
        for c in controllers {
            let audit = audit(&c.config, &c.genome, 10).unwrap();
            // The stored genome replays its recorded fitness bit for bit.
            assert_eq!(audit.stats.fitness.to_bits(), c.fitness.to_bits(), "{}", c.label);
            cases.push(Case { label: c.label, problem: problem.to_string(), audit });
        }
    }
    cases
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn share_under(v: &[f64], limit: f64) -> f64 {
    v.iter().filter(|&&x| x < limit).count() as f64 / v.len() as f64
}

#[test]
fn evolved_motions_are_physically_honest() {
    let cases = cases();
    assert!(cases.len() >= 20, "{} controllers", cases.len());
    let presets: std::collections::BTreeSet<&str> = cases.iter().map(|c| c.label.split(' ').nth(1).unwrap()).collect();
    assert!(
        presets.len() >= 5 && cases.iter().any(|c| c.problem == "jump") && cases.iter().any(|c| c.problem == "walk")
    );

    // A finer step changes a jump's height little (median under 1%). The walks are not held
    // to it: a best gait's distance changes by several per cent under any small change of the
    // physics, one-sidedly (BENCHMARKS.md, "Why the walks do not converge"); they are listed,
    // as are the leaps, bounding gaits of as many landings (REPORT.md, "The audit of the
    // leaps"), the clearances, whose many-flight runs share some of that, and the somersaults,
    // whose best runs lean on the edge of the upright tolerance.
    for (problem, _) in STUDIES {
        let of_problem: Vec<&Case> = cases.iter().filter(|c| c.problem == problem).collect();
        let fine: Vec<f64> = of_problem.iter().map(|c| c.audit.variant("dt/10").unwrap().change).collect();
        let m = median(fine.clone());
        println!(
            "{problem}, dt/10: median change {:.3}%, {:.0}% under 3%",
            100.0 * m,
            100.0 * share_under(&fine, 0.03)
        );
        for (c, f) in of_problem.iter().zip(&fine).filter(|(_, &f)| f >= 0.03) {
            println!("  {}: {:.2}% at dt/10", c.label, 100.0 * f);
        }
        if problem == "jump" {
            assert!(m < 0.01, "median change of the jumps at dt/10 is {:.3}%", 100.0 * m);
        }
    }

    // The remaining contact parameters do not decide the motions: ×¼ and ×4 change the
    // fitness by under 2% in the median and under 5% for at least 90% of them. The best
    // somersaults are not held to it: they lean exactly onto the edge of the upright
    // tolerance, where the fitness drops from 1/8 turn to 0 with any change (REPORT.md, "The
    // audit of the somersaults"); they are listed.
    let held = |c: &&Case| c.problem != "somersault";
    let spread: Vec<f64> = cases.iter().filter(held).map(|c| c.audit.contact_spread()).collect();
    let m = median(spread.clone());
    let share = share_under(&spread, 0.05);
    println!(
        "contact parameters ×¼, ×4, somersaults apart: median spread {:.3}%, {:.0}% under 5%",
        100.0 * m,
        100.0 * share
    );
    for (c, s) in cases.iter().map(|c| (c, c.audit.contact_spread())).filter(|&(_, s)| s >= 0.05) {
        let worst = c
            .audit
            .variants
            .iter()
            .filter(|v| v.name.starts_with("contact"))
            .max_by(|a, b| a.change.total_cmp(&b.change))
            .unwrap();
        println!("  {}: {:.2}% with {}", c.label, 100.0 * s, worst.name);
    }
    assert!(m < 0.02 && share >= 0.9, "contact spread median {:.3}%, {:.0}% under 5%", 100.0 * m, 100.0 * share);

    let unsettled: usize = cases.iter().map(|c| c.audit.stats.unsettled_steps).sum();
    println!("steps that needed the Gauss–Seidel stage: {unsettled} in {} motions", cases.len());
    for c in &cases {
        let s = &c.audit.stats;
        // Pushing off loads the ground with at most 20 body weights over any 20 ms.
        assert!(s.push_force <= 20.0, "{}: push-off {:.1} body weights", c.label, s.push_force);
        // Every take-off is within what the figure's joints can give it.
        assert!(s.takeoff_ratio <= 1.0, "{}: took off at {:.3} × the kinematic bound", c.label, s.takeoff_ratio);
    }
    // The jumps really leave the ground: the bound is tested on motions that fly.
    assert!(cases.iter().any(|c| c.problem == "jump" && c.audit.stats.takeoff_speed > 3.0));
}
