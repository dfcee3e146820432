//! The TypeScript types of the JSON that crosses [`crate::api`], generated from the Rust
//! types with ts-rs: the configuration (figure, physics, fitness), the run specification and
//! every structured result. The test below writes them to `web/src/generated/core-types.ts`
//! with `UPDATE_GENERATED=1` and fails otherwise when the committed file differs, like the
//! catalogue's. ts-rs is a dev-dependency and every `TS` derive is `cfg(test)`, so the
//! WebAssembly build carries none of it.
//!
//! Fields that JSON may omit (`#[serde(default)]`) are optional in TypeScript: the types say
//! what the core accepts; what it writes always has them.

use crate::api::{AlgorithmPreset, FigureCheck, FigurePreset, Presets, ProblemPreset};
use crate::audit::{Audit, MotionStats, Variant};
use crate::controller::GenomeLayout;
use crate::experiment::{Algorithm, RunSpec};
use crate::figure::{Figure, FigureError, Rod};
use crate::fitness::{Descriptor, Fitness, Term, WeightedTerm};
use crate::physics::{PhysicsModel, PhysicsSettings};
use crate::scenario::Config;
use crate::search::archive::{Grid, GridAxis};
use crate::search::select::RouletteWeights;
use crate::search::{AlgorithmId, AlgorithmSpec};
use std::path::PathBuf;
use ts_rs::TS;

const REGENERATE: &str = "cd wasm-core && UPDATE_GENERATED=1 cargo test --release --lib typescript";

/// One exported declaration: its name and its text (with its doc comment).
struct Declaration {
    name: String,
    text: String,
    uses: Vec<String>,
}

fn declaration<T: TS + 'static>(cfg: &ts_rs::Config) -> Declaration {
    let text = format!("{}export {}\n", T::docs().unwrap_or_default(), T::decl(cfg));
    Declaration { name: T::ident(cfg), text, uses: T::dependencies(cfg).into_iter().map(|d| d.ts_name).collect() }
}

fn declarations() -> Vec<Declaration> {
    // u64 (a run's seed) crosses as a JSON number, exact up to 2⁵³ (the app's cap).
    let cfg = ts_rs::Config::new().with_large_int("number");
    vec![
        // The configuration.
        declaration::<Config>(&cfg),
        declaration::<Figure>(&cfg),
        declaration::<Rod>(&cfg),
        declaration::<PhysicsSettings>(&cfg),
        declaration::<PhysicsModel>(&cfg),
        declaration::<Fitness>(&cfg),
        declaration::<WeightedTerm>(&cfg),
        declaration::<Term>(&cfg),
        // A run.
        declaration::<RunSpec>(&cfg),
        declaration::<Algorithm>(&cfg),
        declaration::<AlgorithmSpec>(&cfg),
        declaration::<AlgorithmId>(&cfg),
        declaration::<RouletteWeights>(&cfg),
        declaration::<Grid>(&cfg),
        declaration::<GridAxis>(&cfg),
        declaration::<Descriptor>(&cfg),
        // Results.
        declaration::<Presets>(&cfg),
        declaration::<FigurePreset>(&cfg),
        declaration::<ProblemPreset>(&cfg),
        declaration::<AlgorithmPreset>(&cfg),
        declaration::<FigureCheck>(&cfg),
        declaration::<FigureError>(&cfg),
        declaration::<GenomeLayout>(&cfg),
        declaration::<Audit>(&cfg),
        declaration::<MotionStats>(&cfg),
        declaration::<Variant>(&cfg),
    ]
}

fn render() -> String {
    let mut out = format!(
        "// Generated from the core's Rust types (wasm-core/src/typescript.rs) by ts-rs; do not edit.\n\
         // Regenerate: {REGENERATE}\n"
    );
    for d in declarations() {
        out.push('\n');
        out.push_str(&d.text);
    }
    out
}

#[test]
fn every_type_a_declaration_uses_is_declared() {
    let all = declarations();
    let names: Vec<&str> = all.iter().map(|d| d.name.as_str()).collect();
    for d in &all {
        for used in &d.uses {
            assert!(names.contains(&used.as_str()), "{} uses {used}, which is not declared", d.name);
        }
    }
}

#[test]
fn the_generated_types_are_current() {
    let want = render();
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web/src/generated/core-types.ts");
    if std::env::var_os("UPDATE_GENERATED").is_some() {
        std::fs::write(&path, &want).unwrap();
    }
    let have = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(have == want, "{} is not what the core's types give; regenerate it: {REGENERATE}", path.display());
}
