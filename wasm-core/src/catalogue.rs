//! What the core accepts and offers, as one JSON document: limits, the ranges of every
//! physics and algorithm parameter, the algorithms with their parameters, the presets,
//! the fitness term kinds with their default parameters, the behaviour descriptors and the
//! default behaviour grid, the figure and problem presets.
//!
//! The front end and the CLI do not copy any of it: `web/src/generated/catalogue.ts` is
//! generated from [`catalogue`] (`UPDATE_GENERATED=1 cargo test --test catalogue`), the
//! test fails when the committed file differs, and a vitest test checks the WASM build
//! returns the same document ([`crate::api::catalogue_json`]).

use crate::experiment::MAX_BUDGET;
use crate::figure::{MAX_RODS, ROD_LENGTH, ROD_MASS};
use crate::fitness::DESCRIPTOR_COUNT;
use crate::fitness::{Descriptor, Term, MAX_TERMS};
use crate::physics::settings::{PhysicsSettings, MAX_STEPS, PHYSICS_RANGES};
use crate::scenario::MAX_TICKS;
use crate::search::archive::{Grid, ELITE_HEADER, MAX_BINS};
use crate::search::presets::{
    default_comparison, preset, preset_names, study_preset_names, AlgorithmId, ABLATIONS, MAX_POPULATION,
    PARAMETER_RANGES,
};
use serde_json::{json, Value};

/// The catalogue document.
pub fn catalogue() -> Value {
    let algorithms: Vec<Value> = AlgorithmId::ALL
        .iter()
        .map(|id| json!({ "id": id.as_str(), "parameters": id.parameters(), "parallelism": id.parallelism() }))
        .collect();
    let presets: Vec<Value> = preset_names()
        .iter()
        .map(|name| json!({ "name": name, "algorithm": preset(name).map(|s| s.algorithm.as_str()) }))
        .collect();
    let descriptors: Vec<Value> = Descriptor::ALL
        .iter()
        .map(|d| {
            let (min, max) = d.default_range();
            json!({ "id": d.name(), "unit": d.unit(), "min": min, "max": max })
        })
        .collect();
    let terms: Vec<Value> =
        Term::defaults().iter().map(|t| serde_json::to_value(t).expect("a term serialises")).collect();
    json!({
        "physicsVersion": crate::PHYSICS_VERSION,
        "limits": {
            "maxRods": MAX_RODS,
            "rodLength": { "min": ROD_LENGTH.0, "max": ROD_LENGTH.1, "unit": "m" },
            "rodMass": { "min": ROD_MASS.0, "max": ROD_MASS.1, "unit": "kg" },
            "maxTerms": MAX_TERMS,
            "maxBudget": MAX_BUDGET,
            "maxPopulation": MAX_POPULATION,
        },
        "physics": { "defaults": PhysicsSettings::default(), "ranges": PHYSICS_RANGES, "maxSteps": MAX_STEPS, "maxTicks": MAX_TICKS },
        "algorithms": algorithms,
        "algorithmParameters": PARAMETER_RANGES,
        "ablations": ABLATIONS,
        "presets": presets,
        "studyPresets": study_preset_names(),
        "defaultComparison": default_comparison(),
        "terms": terms,
        "descriptors": descriptors,
        "grid": {
            "default": Grid::default(),
            "maxBins": MAX_BINS,
            "descriptorCount": DESCRIPTOR_COUNT,
            "eliteHeader": ELITE_HEADER,
        },
        "figures": crate::figure::presets::all().into_iter().map(|(id, _)| id).collect::<Vec<_>>(),
        "problems": crate::fitness::problems::all().into_iter().map(|(id, _, _)| id).collect::<Vec<_>>(),
    })
}
