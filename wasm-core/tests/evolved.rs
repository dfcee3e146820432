//! The physics on the motions the search produces (docs/physics.md §7): the committed best
//! controllers of `tests/golden/evolved.json` (Mr. Star-Man, jump and walk, five
//! algorithms, evolved on the default physics) re-simulated at dt/10 and with every contact
//! parameter scaled by ¼ and 4, with their push-off forces and take-off speeds.
//!
//! Regenerate the fixture after a change of results:
//! `cargo run --release --example convergence -- 4000 2.5 ../tests/golden/evolved.json`.

use evomotion_core::audit::{audit, Audit};
use evomotion_core::fitness::problems;
use evomotion_core::physics::PhysicsSettings;
use evomotion_core::scenario::Config;
use evomotion_core::PHYSICS_VERSION;
use serde_json::Value;

struct Case {
    label: String,
    problem: String,
    audit: Audit,
}

fn cases() -> Vec<Case> {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/golden/evolved.json");
    let fixture: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(fixture["physicsVersion"], PHYSICS_VERSION, "the fixture is of another physics version: regenerate it");
    fixture["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let problem = c["problem"].as_str().unwrap().to_string();
            let fitness = problems::all().into_iter().find(|p| p.0 == problem).unwrap().2;
            let config = Config {
                figure: evomotion_core::figure::presets::star_man(),
                physics: PhysicsSettings::default(),
                fitness,
            };
            let genome: Vec<f64> = serde_json::from_value(c["genome"].clone()).unwrap();
            let audit = audit(&config, &genome, 10).unwrap();
            let label = format!("{problem} {} seed {}", c["preset"].as_str().unwrap(), c["seed"]);
            // The stored genome replays its recorded fitness bit for bit.
            assert_eq!(audit.stats.fitness.to_bits(), c["fitness"].as_f64().unwrap().to_bits(), "{label}");
            Case { label, problem, audit }
        })
        .collect()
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

    // A finer step changes the fitness little (median under 1%).
    let fine: Vec<f64> = cases.iter().map(|c| c.audit.variant("dt/10").unwrap().change).collect();
    let m = median(fine.clone());
    println!("dt/10: median change {:.3}%, {:.0}% under 3%", 100.0 * m, 100.0 * share_under(&fine, 0.03));
    for (c, f) in cases.iter().zip(&fine).filter(|(_, &f)| f >= 0.03) {
        println!("  {}: {:.2}% at dt/10", c.label, 100.0 * f);
    }
    assert!(m < 0.01, "median change at dt/10 is {:.3}%", 100.0 * m);

    // The remaining contact parameters do not decide the motions: ×¼ and ×4 change the
    // fitness by under 2% in the median and under 5% for at least 90% of them.
    let spread: Vec<f64> = cases.iter().map(|c| c.audit.contact_spread()).collect();
    let m = median(spread.clone());
    let share = share_under(&spread, 0.05);
    println!("contact parameters ×¼, ×4: median spread {:.3}%, {:.0}% under 5%", 100.0 * m, 100.0 * share);
    for (c, s) in cases.iter().zip(&spread).filter(|(_, &s)| s >= 0.05) {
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
