//! The app's copy of the catalogue, `web/src/generated/catalogue.ts`, is generated from the
//! core's own tables (`evomotion_core::catalogue`). This test fails when the committed file
//! differs from what the core would write; regenerate it with
//! `UPDATE_GENERATED=1 cargo test --release --test catalogue`.

use evomotion_core::catalogue::catalogue;
use std::path::PathBuf;

fn generated_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web/src/generated/catalogue.ts")
}

fn render() -> String {
    let json = serde_json::to_string_pretty(&catalogue()).expect("the catalogue serialises");
    format!(
        "// Generated from the core's tables (wasm-core/src/catalogue.rs); do not edit.\n\
         // Regenerate: cd wasm-core && UPDATE_GENERATED=1 cargo test --release --test catalogue\n\
         export const CATALOGUE = {json} as const;\n"
    )
}

#[test]
fn the_generated_catalogue_is_current() {
    let want = render();
    let path = generated_file();
    if std::env::var_os("UPDATE_GENERATED").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &want).unwrap();
    }
    let have = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        have == want,
        "{} is not what the core exports; regenerate it: cd wasm-core && UPDATE_GENERATED=1 cargo test --release --test catalogue",
        path.display()
    );
}

#[test]
fn every_term_kind_is_listed_once() {
    use evomotion_core::fitness::Term;
    let kinds: Vec<&str> = Term::defaults().iter().map(|t| t.name()).collect();
    let mut unique = kinds.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), kinds.len());
    // A new variant must be added to Term::defaults: this match has no wildcard arm.
    for t in Term::defaults() {
        match t {
            Term::MaxHeight
            | Term::Distance { .. }
            | Term::Clearance
            | Term::Airtime
            | Term::Leap
            | Term::Rotation { .. }
            | Term::MeanSpeed
            | Term::Effort
            | Term::NoTouch => {}
        }
    }
}
