//! Named algorithm configurations: the parameter sets of Table 2 of Fukunaga, Marks &
//! Ngo, plus PGA (their Fig. 2), CMA-ES, sep-CMA-ES and MAP-Elites, as serialisable
//! [`AlgorithmSpec`]s.
//!
//! A spec is the algorithm id plus only the parameters that algorithm uses; the others
//! are absent (`null`/omitted in JSON), like the "N/A" cells of Table 2. Secondary
//! parameters the table does not list (selection pressure, migration interval, PGA grid,
//! CMA-ES λ and σ₀) fall back to documented defaults when absent.
//!
//! ```
//! use evomotion_core::search::presets::{preset, AlgorithmSpec};
//! let spec = preset("DGA-1").unwrap();
//! let json = serde_json::to_string(&spec).unwrap();
//! assert_eq!(json, r#"{"algorithm":"dga","population":40,"mutationRate":0.1,"crossoverRate":0.6,"demes":5,"migrationRate":0.05,"migrationInterval":1,"selectionPressure":2.0}"#);
//! let back: AlgorithmSpec = serde_json::from_str(&json).unwrap();
//! assert_eq!(back, spec);
//! assert!(back.build(290).is_ok());
//! ```

use super::archive::Grid;
use super::cma_es::{CmaEs, CmaParams, DEFAULT_SIGMA0};
use super::dga::{Dga, DgaParams, DEFAULT_MIGRATION_INTERVAL};
use super::ep1::{Ep1, Ep1Params};
use super::ep2::{Ep2, Ep2Params};
use super::gga::{Gga, GgaParams};
use super::map_elites::{MapElites, MapElitesParams, DEFAULT_INITIAL_SAMPLES};
use super::pga::{Pga, PgaParams};
use super::rgt::Rgt;
use super::select::{RouletteWeights, DEFAULT_SELECTION_PRESSURE};
use super::sep_cma::{SepCma, SepCmaParams, DEFAULT_SEP_SIGMA0};
use super::shc::{Shc, ShcParams};
use super::sphc::{Sphc, SphcParams};
use super::ssga::{Ssga, SsgaParams};
use super::Search;
use crate::range::Range;
use serde::{Deserialize, Serialize};

/// PGA grid side when a spec does not say (the study's CM-2 layout is not given;
/// MODEL.md §5 uses 20 × 20) **\[default\]**.
pub const DEFAULT_PGA_SIDE: usize = 20;

/// Which algorithm a spec runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "lowercase")]
pub enum AlgorithmId {
    /// Random generate-and-test (baseline).
    Rgt,
    /// Generational GA (Fig. 3).
    Gga,
    /// Steady-state GA (Fig. 4).
    Ssga,
    /// Distributed GA (Fig. 5).
    Dga,
    /// Generational EP (Fig. 6).
    Ep1,
    /// Steady-state EP (Fig. 7).
    Ep2,
    /// Stochastic hill climbing (Fig. 8).
    Shc,
    /// Stochastic population hill climbing (Fig. 9).
    Sphc,
    /// Toroidal-grid parallel GA (Fig. 2).
    Pga,
    /// CMA-ES (modern baseline).
    Cmaes,
    /// sep-CMA-ES with IPOP restarts (the CMA-ES variant for many genes).
    Sepcmaes,
    /// MAP-Elites: the best controller for every cell of a behaviour grid.
    Mapelites,
}

impl AlgorithmId {
    /// Every algorithm, in the order of the study's figures.
    pub const ALL: [AlgorithmId; 12] = [
        AlgorithmId::Rgt,
        AlgorithmId::Gga,
        AlgorithmId::Ssga,
        AlgorithmId::Dga,
        AlgorithmId::Ep1,
        AlgorithmId::Ep2,
        AlgorithmId::Shc,
        AlgorithmId::Sphc,
        AlgorithmId::Pga,
        AlgorithmId::Cmaes,
        AlgorithmId::Sepcmaes,
        AlgorithmId::Mapelites,
    ];

    /// The parameters this algorithm accepts (camelCase names, as in JSON).
    pub fn parameters(self) -> &'static [&'static str] {
        match self {
            AlgorithmId::Rgt => &[],
            AlgorithmId::Gga => &["population", "mutationRate", "crossoverRate"],
            AlgorithmId::Ssga => &["population", "mutationRate", "crossoverRate", "selectionPressure"],
            AlgorithmId::Dga => &[
                "population",
                "mutationRate",
                "crossoverRate",
                "demes",
                "migrationRate",
                "migrationInterval",
                "selectionPressure",
            ],
            AlgorithmId::Ep1 => &["population", "mutationRate"],
            AlgorithmId::Ep2 => &["population", "mutationRate", "selectionPressure"],
            AlgorithmId::Shc => &["population", "mutationRate"],
            AlgorithmId::Sphc => &["population", "mutationRate", "reseedInterval"],
            AlgorithmId::Pga => &["mutationRate", "crossoverRate", "gridWidth", "gridHeight"],
            AlgorithmId::Cmaes | AlgorithmId::Sepcmaes => &["population", "sigma0"],
            AlgorithmId::Mapelites => &["population", "mutationRate", "crossoverRate", "initialSamples"],
        }
    }

    /// How a run of this algorithm spreads over workers: `"lineages"` when its rows are
    /// independent lineages over many rounds (each worker climbs its share between
    /// couplings, [`Search::independent_rounds`](super::Search::independent_rounds)),
    /// `"sliced"` when every batch is a generation of independent evaluations worth cutting
    /// up, `"demes"` for islands (each worker holds some), `"whole"` for steady-state
    /// searches whose batches are one or two evaluations (a run per worker). Results never
    /// depend on it.
    pub fn parallelism(self) -> &'static str {
        match self {
            AlgorithmId::Dga => "demes",
            AlgorithmId::Rgt | AlgorithmId::Sphc => "lineages",
            AlgorithmId::Gga
            | AlgorithmId::Ep1
            | AlgorithmId::Pga
            | AlgorithmId::Cmaes
            | AlgorithmId::Sepcmaes
            | AlgorithmId::Mapelites => "sliced",
            AlgorithmId::Ssga | AlgorithmId::Ep2 | AlgorithmId::Shc => "whole",
        }
    }

    /// The id as written in configurations ("rgt", "gga", …, "cmaes").
    pub fn as_str(self) -> &'static str {
        match self {
            AlgorithmId::Rgt => "rgt",
            AlgorithmId::Gga => "gga",
            AlgorithmId::Ssga => "ssga",
            AlgorithmId::Dga => "dga",
            AlgorithmId::Ep1 => "ep1",
            AlgorithmId::Ep2 => "ep2",
            AlgorithmId::Shc => "shc",
            AlgorithmId::Sphc => "sphc",
            AlgorithmId::Pga => "pga",
            AlgorithmId::Cmaes => "cmaes",
            AlgorithmId::Sepcmaes => "sepcmaes",
            AlgorithmId::Mapelites => "mapelites",
        }
    }
}

/// An algorithm and its parameters. Absent fields are "not applicable" (or, for the
/// secondary parameters, "use the default"); a field the algorithm does not use is an
/// error in [`AlgorithmSpec::build`], so a misplaced parameter never goes unnoticed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS), ts(optional_fields))]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct AlgorithmSpec {
    /// The algorithm.
    pub algorithm: AlgorithmId,
    /// Population size: per generation (gga, ep1), kept (ssga, ep2, sphc), per deme
    /// (dga), 1 (shc), λ (cmaes, optional: default 4 + ⌊3 ln n⌋).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub population: Option<usize>,
    /// Probability that the mutation operator is applied to a genome.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mutation_rate: Option<f64>,
    /// Probability that the crossover operator is applied to a pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crossover_rate: Option<f64>,
    /// Number of demes (dga).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub demes: Option<usize>,
    /// Probability that a deme sends two migrants after a step (dga).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub migration_rate: Option<f64>,
    /// Rounds per migration epoch (dga; default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub migration_interval: Option<usize>,
    /// Generations between reseedings (sphc).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reseed_interval: Option<usize>,
    /// Linear rank selection pressure in [1, 2] (ssga, dga, ep2; default 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub selection_pressure: Option<f64>,
    /// Torus columns (pga; default 20).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid_width: Option<usize>,
    /// Torus rows (pga; default 20).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid_height: Option<usize>,
    /// Initial step size in normalised coordinates (cmaes; default 0.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma0: Option<f64>,
    /// Random genomes evaluated before selection starts (mapelites; default 1000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_samples: Option<usize>,

    // Ablations of the study's defaults (MODEL.md §5.8); absent = the default.
    /// Keep a child as good as the current genome (≥, not the study's >) (shc, sphc).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accept_equal: Option<bool>,
    /// What the roulette wheel weighs parents by (gga, ep1; default shifted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roulette: Option<RouletteWeights>,
    /// Evaluate unchanged copies of a parent again (gga, ssga; default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reevaluate_clones: Option<bool>,
    /// Probability that a box dimension drawn from the initial distribution (an initial
    /// genome, a mutation's re-draw) is "don't care" (every algorithm; default 0.75, MODEL.md §3.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dont_care: Option<f64>,
}

/// The ablation options: name (as in JSON), the algorithms that take it, its values (the
/// default first), and what it changes. The catalogue lists them; the CLI's `--ablation`
/// sets them.
pub const ABLATIONS: [Ablation; 4] = [
    Ablation {
        name: "acceptEqual",
        algorithms: &[AlgorithmId::Shc, AlgorithmId::Sphc],
        values: &["false", "true"],
        what: "hill climbers keep a child as good as the current genome (≥ instead of >)",
    },
    Ablation {
        name: "roulette",
        algorithms: &[AlgorithmId::Gga, AlgorithmId::Ep1],
        values: &["shifted", "raw"],
        what: "roulette weights are the fitness itself, not shifted by the population minimum",
    },
    Ablation {
        name: "reevaluateClones",
        algorithms: &[AlgorithmId::Gga, AlgorithmId::Ssga],
        values: &["true", "false"],
        what: "children that are unchanged copies of a parent keep its fitness instead of being evaluated again",
    },
    Ablation {
        name: "dontCare",
        algorithms: &AlgorithmId::ALL,
        values: &["0.75", "0.5", "0.25"],
        what: "the probability that a box dimension drawn from the initial distribution (an initial genome, a mutation's re-draw) is don't care",
    },
];

/// One ablation option (see [`ABLATIONS`]).
#[derive(Clone, Copy, Debug, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Ablation {
    /// Name in JSON.
    pub name: &'static str,
    /// Algorithms that take it.
    pub algorithms: &'static [AlgorithmId],
    /// Its values as text, the default first.
    pub values: &'static [&'static str],
    /// What a non-default value changes.
    pub what: &'static str,
}

/// Largest population, deme count × population, or grid an algorithm may ask for: beyond
/// it one generation alone would take minutes of evaluation.
pub const MAX_POPULATION: usize = 10_000;

/// Every algorithm parameter's accepted range; [`AlgorithmSpec::build`] checks these and
/// the app's schema is generated from them (`catalogue`). An algorithm may narrow a range
/// further: SHC keeps a population of 1, CMA-ES needs λ ≥ 2.
pub const PARAMETER_RANGES: [Range; 12] = [
    Range::count("population", 1.0, MAX_POPULATION as f64, ""),
    Range::real("mutationRate", 0.0, 1.0, ""),
    Range::real("crossoverRate", 0.0, 1.0, ""),
    Range::count("demes", 1.0, 256.0, ""),
    Range::real("migrationRate", 0.0, 1.0, ""),
    Range::count("migrationInterval", 1.0, 1e6, ""),
    Range::count("reseedInterval", 1.0, 1e7, ""),
    Range::real("selectionPressure", 1.0, 2.0, ""),
    Range::count("gridWidth", 3.0, 1000.0, ""),
    Range::count("gridHeight", 3.0, 1000.0, ""),
    // σ₀ is a step in normalised coordinates: positive; 10 is ten times the whole box.
    Range::real("sigma0", 1e-9, 10.0, ""),
    Range::count("initialSamples", 1.0, 1e8, ""),
];

fn parameter_range(name: &str) -> &'static Range {
    PARAMETER_RANGES.iter().find(|r| r.name == name).expect("every parameter has a range")
}

impl AlgorithmSpec {
    /// A spec for `algorithm` with no parameters set.
    pub fn new(algorithm: AlgorithmId) -> Self {
        AlgorithmSpec {
            algorithm,
            population: None,
            mutation_rate: None,
            crossover_rate: None,
            demes: None,
            migration_rate: None,
            migration_interval: None,
            reseed_interval: None,
            selection_pressure: None,
            grid_width: None,
            grid_height: None,
            sigma0: None,
            initial_samples: None,
            accept_equal: None,
            roulette: None,
            reevaluate_clones: None,
            dont_care: None,
        }
    }

    /// The parameters that are set, by camelCase name.
    fn present(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        let mut add = |set: bool, name| {
            if set {
                out.push(name)
            }
        };
        add(self.population.is_some(), "population");
        add(self.mutation_rate.is_some(), "mutationRate");
        add(self.crossover_rate.is_some(), "crossoverRate");
        add(self.demes.is_some(), "demes");
        add(self.migration_rate.is_some(), "migrationRate");
        add(self.migration_interval.is_some(), "migrationInterval");
        add(self.reseed_interval.is_some(), "reseedInterval");
        add(self.selection_pressure.is_some(), "selectionPressure");
        add(self.grid_width.is_some(), "gridWidth");
        add(self.grid_height.is_some(), "gridHeight");
        add(self.sigma0.is_some(), "sigma0");
        add(self.initial_samples.is_some(), "initialSamples");
        add(self.accept_equal.is_some(), "acceptEqual");
        add(self.roulette.is_some(), "roulette");
        add(self.reevaluate_clones.is_some(), "reevaluateClones");
        add(self.dont_care.is_some(), "dontCare");
        out
    }

    /// Check the parameters without building (same messages as [`AlgorithmSpec::build`]).
    pub fn validate(&self, dim: usize) -> Result<(), String> {
        self.build(dim).map(|_| ())
    }

    /// The search this spec describes, for genomes of `dim` genes. Errors name the
    /// algorithm and the offending parameter, e.g. `"ssga: population must be at least 1
    /// (got 0)"` or `"ep1: crossoverRate is not a parameter of ep1 (it takes population,
    /// mutationRate)"`.
    pub fn build(&self, dim: usize) -> Result<Box<dyn Search>, String> {
        self.build_on(dim, Grid::default())
    }

    /// [`build`](Self::build) with the behaviour grid a quality-diversity search fills
    /// (validated by the caller; the other algorithms ignore it).
    pub fn build_on(&self, dim: usize, grid: Grid) -> Result<Box<dyn Search>, String> {
        let id = self.algorithm.as_str();
        let err = |msg: String| format!("{id}: {msg}");
        if dim == 0 {
            return Err(err("the genome has no genes".into()));
        }
        let ok = self.algorithm.parameters();
        let ablations: Vec<&str> =
            ABLATIONS.iter().filter(|a| a.algorithms.contains(&self.algorithm)).map(|a| a.name).collect();
        for name in self.present() {
            if !ok.contains(&name) && !ablations.contains(&name) {
                let takes = if ok.is_empty() { "no parameters".to_string() } else { ok.join(", ") };
                return Err(err(format!("{name} is not a parameter of {id} (it takes {takes})")));
            }
        }
        if let Some(p) = self.dont_care {
            if !(0.0..=1.0).contains(&p) {
                return Err(err(format!("dontCare must be a probability in [0, 1] (got {p})")));
            }
        }
        let count = |name: &str, v: Option<usize>, min: usize| -> Result<usize, String> {
            let v = v.ok_or_else(|| err(format!("{name} is required")))?;
            let r = parameter_range(name);
            let min = min.max(r.min as usize);
            if v < min {
                return Err(err(format!("{name} must be at least {min} (got {v})")));
            }
            if v as f64 > r.max {
                return Err(err(format!("{name} must be at most {} (got {v})", r.max)));
            }
            Ok(v)
        };
        let count_or =
            |name: &str, v: Option<usize>, default: usize, min: usize| count(name, Some(v.unwrap_or(default)), min);
        let rate = |name: &str, v: Option<f64>| -> Result<f64, String> {
            let v = v.ok_or_else(|| err(format!("{name} is required")))?;
            let r = parameter_range(name);
            if !r.contains(v) {
                return Err(err(format!("{name} must be a probability in [{}, {}] (got {v})", r.min, r.max)));
            }
            Ok(v)
        };
        let pressure = || -> Result<f64, String> {
            let s = self.selection_pressure.unwrap_or(DEFAULT_SELECTION_PRESSURE);
            let r = parameter_range("selectionPressure");
            if !r.contains(s) {
                return Err(err(format!("selectionPressure must be in [{}, {}] (got {s})", r.min, r.max)));
            }
            Ok(s)
        };
        let total = |what: &str, n: usize| -> Result<(), String> {
            if n > MAX_POPULATION {
                return Err(err(format!("{what} is {n}; at most {MAX_POPULATION} genomes are allowed")));
            }
            Ok(())
        };
        if let (Some(d), Some(p)) = (self.demes, self.population) {
            total("demes × population", d.saturating_mul(p))?;
        }
        total(
            "gridWidth × gridHeight",
            self.grid_width.unwrap_or(DEFAULT_PGA_SIDE).saturating_mul(self.grid_height.unwrap_or(DEFAULT_PGA_SIDE)),
        )?;
        let search: Box<dyn Search> = match self.algorithm {
            AlgorithmId::Rgt => Box::new(Rgt::new()),
            AlgorithmId::Gga => Box::new(Gga::new(GgaParams {
                population: count("population", self.population, 1)?,
                mutation_rate: rate("mutationRate", self.mutation_rate)?,
                crossover_rate: rate("crossoverRate", self.crossover_rate)?,
                roulette: self.roulette.unwrap_or_default(),
                reevaluate_clones: self.reevaluate_clones.unwrap_or(true),
            })),
            AlgorithmId::Ssga => Box::new(Ssga::new(SsgaParams {
                population: count("population", self.population, 1)?,
                mutation_rate: rate("mutationRate", self.mutation_rate)?,
                crossover_rate: rate("crossoverRate", self.crossover_rate)?,
                selection_pressure: pressure()?,
                reevaluate_clones: self.reevaluate_clones.unwrap_or(true),
            })),
            AlgorithmId::Dga => Box::new(Dga::new(DgaParams {
                demes: count("demes", self.demes, 1)?,
                population: count("population", self.population, 1)?,
                mutation_rate: rate("mutationRate", self.mutation_rate)?,
                crossover_rate: rate("crossoverRate", self.crossover_rate)?,
                selection_pressure: pressure()?,
                migration_rate: rate("migrationRate", self.migration_rate)?,
                migration_interval: count_or(
                    "migrationInterval",
                    self.migration_interval,
                    DEFAULT_MIGRATION_INTERVAL,
                    1,
                )?,
            })),
            AlgorithmId::Ep1 => Box::new(Ep1::new(Ep1Params {
                population: count("population", self.population, 1)?,
                mutation_rate: rate("mutationRate", self.mutation_rate)?,
                roulette: self.roulette.unwrap_or_default(),
            })),
            AlgorithmId::Ep2 => Box::new(Ep2::new(Ep2Params {
                population: count("population", self.population, 1)?,
                mutation_rate: rate("mutationRate", self.mutation_rate)?,
                selection_pressure: pressure()?,
            })),
            AlgorithmId::Shc => {
                let p = count_or("population", self.population, 1, 1)?;
                if p != 1 {
                    return Err(err(format!("population must be 1: hill climbing keeps a single genome (got {p})")));
                }
                Box::new(Shc::new(ShcParams {
                    mutation_rate: rate("mutationRate", self.mutation_rate)?,
                    accept_equal: self.accept_equal.unwrap_or(false),
                }))
            }
            AlgorithmId::Sphc => Box::new(Sphc::new(SphcParams {
                population: count("population", self.population, 1)?,
                mutation_rate: rate("mutationRate", self.mutation_rate)?,
                reseed_interval: count("reseedInterval", self.reseed_interval, 1)?,
                accept_equal: self.accept_equal.unwrap_or(false),
            })),
            AlgorithmId::Pga => Box::new(Pga::new(PgaParams {
                width: count_or("gridWidth", self.grid_width, DEFAULT_PGA_SIDE, 3)?,
                height: count_or("gridHeight", self.grid_height, DEFAULT_PGA_SIDE, 3)?,
                crossover_rate: rate("crossoverRate", self.crossover_rate)?,
                mutation_rate: rate("mutationRate", self.mutation_rate)?,
            })),
            AlgorithmId::Cmaes => {
                let lambda = match self.population {
                    None => None,
                    Some(l) => Some(count("population", Some(l), 2)?),
                };
                let sigma0 = self.sigma0.unwrap_or(DEFAULT_SIGMA0);
                let r = parameter_range("sigma0");
                if !r.contains(sigma0) {
                    // The least value (1e-9) is "positive" for any practical purpose.
                    return Err(err(format!("sigma0 must be a positive number up to {} (got {sigma0})", r.max)));
                }
                Box::new(CmaEs::new(dim, CmaParams { lambda, sigma0 }))
            }
            AlgorithmId::Sepcmaes => {
                let lambda = match self.population {
                    None => None,
                    Some(l) => Some(count("population", Some(l), 2)?),
                };
                let sigma0 = self.sigma0.unwrap_or(DEFAULT_SEP_SIGMA0);
                let r = parameter_range("sigma0");
                if !r.contains(sigma0) {
                    return Err(err(format!("sigma0 must be a positive number up to {} (got {sigma0})", r.max)));
                }
                Box::new(SepCma::new(dim, SepCmaParams { lambda, sigma0 }))
            }
            AlgorithmId::Mapelites => Box::new(MapElites::new(MapElitesParams {
                population: count("population", self.population, 1)?,
                initial_samples: count_or("initialSamples", self.initial_samples, DEFAULT_INITIAL_SAMPLES, 1)?,
                mutation_rate: rate("mutationRate", self.mutation_rate)?,
                crossover_rate: rate("crossoverRate", self.crossover_rate)?,
                grid,
            })),
        };
        Ok(search)
    }
}

/// Every preset name, in the order of Table 2, then PGA, CMA-ES, sep-CMA-ES (with IPOP) and
/// MAP-Elites.
pub fn preset_names() -> &'static [&'static str] {
    &[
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
    ]
}

/// The study's own presets: the RGT baseline and the 18 of Table 2 (not PGA or CMA-ES).
pub fn study_preset_names() -> &'static [&'static str] {
    &preset_names()[..19]
}

/// What a comparison runs when not told otherwise: the study's presets and CMA-ES.
pub fn default_comparison() -> Vec<&'static str> {
    let mut names = study_preset_names().to_vec();
    names.push("CMA-ES");
    names
}

/// The preset called `name` (ASCII case-insensitive), or `None`.
pub fn preset(name: &str) -> Option<AlgorithmSpec> {
    use AlgorithmId::*;
    let name = name.to_ascii_uppercase();
    let ga = |id, population| AlgorithmSpec {
        population: Some(population),
        mutation_rate: Some(0.1),
        crossover_rate: Some(0.6),
        selection_pressure: if id == Gga { None } else { Some(DEFAULT_SELECTION_PRESSURE) },
        ..AlgorithmSpec::new(id)
    };
    let dga = |population, migration_rate| AlgorithmSpec {
        demes: Some(5),
        migration_rate: Some(migration_rate),
        migration_interval: Some(DEFAULT_MIGRATION_INTERVAL),
        ..ga(Dga, population)
    };
    let ep = |id, population| AlgorithmSpec {
        population: Some(population),
        mutation_rate: Some(1.0),
        selection_pressure: if id == Ep2 { Some(DEFAULT_SELECTION_PRESSURE) } else { None },
        ..AlgorithmSpec::new(id)
    };
    let sphc = |reseed| AlgorithmSpec { reseed_interval: Some(reseed), ..ep(Sphc, 10) };
    Some(match name.as_str() {
        "RGT" => AlgorithmSpec::new(Rgt),
        "GGA-1" => ga(Gga, 100),
        "GGA-2" => ga(Gga, 200),
        "SSGA-1" => ga(Ssga, 100),
        "SSGA-2" => ga(Ssga, 200),
        "DGA-1" => dga(40, 0.05),
        "DGA-2" => dga(40, 0.005),
        "DGA-3" => dga(100, 0.05),
        "DGA-4" => dga(100, 0.005),
        "EP1-1" => ep(Ep1, 20),
        "EP1-2" => ep(Ep1, 50),
        "EP2-1" => ep(Ep2, 20),
        "EP2-2" => ep(Ep2, 50),
        "SHC" => ep(Shc, 1),
        "SPHC-1" => sphc(100),
        "SPHC-2" => sphc(200),
        // SPHC-3 and SPHC-4 are identical in the study's Table 2 (reseed interval 400
        // both); both are kept so the preset list matches the table row for row.
        "SPHC-3" => sphc(400),
        "SPHC-4" => sphc(400),
        "SPHC-5" => sphc(800),
        // Fig. 2 crosses and mutates every genome every generation.
        "PGA" => AlgorithmSpec {
            mutation_rate: Some(1.0),
            crossover_rate: Some(1.0),
            grid_width: Some(DEFAULT_PGA_SIDE),
            grid_height: Some(DEFAULT_PGA_SIDE),
            ..AlgorithmSpec::new(Pga)
        },
        "CMA-ES" => AlgorithmSpec { sigma0: Some(DEFAULT_SIGMA0), ..AlgorithmSpec::new(Cmaes) },
        "SEP-CMA-ES" => AlgorithmSpec { sigma0: Some(DEFAULT_SEP_SIGMA0), ..AlgorithmSpec::new(Sepcmaes) },
        // Mutation only, as in Mouret & Clune's experiments; batches of 100 cut over workers.
        "MAP-ELITES" => AlgorithmSpec {
            population: Some(100),
            mutation_rate: Some(1.0),
            crossover_rate: Some(0.0),
            initial_samples: Some(DEFAULT_INITIAL_SAMPLES),
            ..AlgorithmSpec::new(Mapelites)
        },
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_builds_and_round_trips() {
        for name in preset_names() {
            let spec = preset(name).unwrap_or_else(|| panic!("{name}"));
            assert!(spec.build(290).is_ok(), "{name}: {:?}", spec.build(290).err());
            let json = serde_json::to_string(&spec).unwrap();
            let back: AlgorithmSpec = serde_json::from_str(&json).unwrap();
            assert_eq!(back, spec, "{name}");
        }
        assert_eq!(preset_names().len(), 23);
        assert_eq!(preset("sphc-3"), preset("SPHC-4"));
        assert!(preset("GGA-3").is_none());
    }

    #[test]
    fn table_two_values() {
        let p = preset("DGA-4").unwrap();
        assert_eq!((p.demes, p.population, p.migration_rate), (Some(5), Some(100), Some(0.005)));
        assert_eq!((p.mutation_rate, p.crossover_rate), (Some(0.1), Some(0.6)));
        let p = preset("EP1-2").unwrap();
        assert_eq!(
            (p.algorithm, p.population, p.mutation_rate, p.crossover_rate),
            (AlgorithmId::Ep1, Some(50), Some(1.0), None)
        );
        let p = preset("SPHC-5").unwrap();
        assert_eq!((p.population, p.reseed_interval), (Some(10), Some(800)));
        assert_eq!(preset("SHC").unwrap().population, Some(1));
        assert_eq!(preset("SSGA-2").unwrap().population, Some(200));
    }

    #[test]
    fn bad_parameters_are_rejected_with_clear_messages() {
        let with = |name: &str, f: &dyn Fn(&mut AlgorithmSpec)| {
            let mut s = preset(name).unwrap();
            f(&mut s);
            s.build(30).err().unwrap_or_default()
        };
        assert_eq!(with("SSGA-1", &|s| s.population = Some(0)), "ssga: population must be at least 1 (got 0)");
        assert_eq!(
            with("GGA-1", &|s| s.mutation_rate = Some(1.5)),
            "gga: mutationRate must be a probability in [0, 1] (got 1.5)"
        );
        assert_eq!(
            with("GGA-1", &|s| s.crossover_rate = Some(f64::NAN)),
            "gga: crossoverRate must be a probability in [0, 1] (got NaN)"
        );
        assert_eq!(
            with("DGA-1", &|s| s.migration_rate = Some(-0.1)),
            "dga: migrationRate must be a probability in [0, 1] (got -0.1)"
        );
        assert_eq!(
            with("DGA-1", &|s| s.migration_interval = Some(0)),
            "dga: migrationInterval must be at least 1 (got 0)"
        );
        assert_eq!(with("DGA-1", &|s| s.demes = None), "dga: demes is required");
        assert_eq!(
            with("EP1-1", &|s| s.crossover_rate = Some(0.5)),
            "ep1: crossoverRate is not a parameter of ep1 (it takes population, mutationRate)"
        );
        assert_eq!(
            with("RGT", &|s| s.population = Some(5)),
            "rgt: population is not a parameter of rgt (it takes no parameters)"
        );
        assert_eq!(
            with("SHC", &|s| s.population = Some(3)),
            "shc: population must be 1: hill climbing keeps a single genome (got 3)"
        );
        assert_eq!(with("SPHC-1", &|s| s.reseed_interval = Some(0)), "sphc: reseedInterval must be at least 1 (got 0)");
        assert_eq!(
            with("EP2-1", &|s| s.selection_pressure = Some(2.5)),
            "ep2: selectionPressure must be in [1, 2] (got 2.5)"
        );
        assert_eq!(with("PGA", &|s| s.grid_width = Some(2)), "pga: gridWidth must be at least 3 (got 2)");
        assert_eq!(
            with("CMA-ES", &|s| s.sigma0 = Some(0.0)),
            "cmaes: sigma0 must be a positive number up to 10 (got 0)"
        );
        assert_eq!(
            with("SSGA-1", &|s| s.population = Some(10_001)),
            "ssga: population must be at most 10000 (got 10001)"
        );
        assert_eq!(
            with("DGA-1", &|s| {
                s.demes = Some(100);
                s.population = Some(200)
            }),
            "dga: demes × population is 20000; at most 10000 genomes are allowed"
        );
        assert_eq!(with("CMA-ES", &|s| s.population = Some(1)), "cmaes: population must be at least 2 (got 1)");
        assert_eq!(preset("RGT").unwrap().build(0).err().unwrap(), "rgt: the genome has no genes");
        // Unknown JSON fields are refused too.
        let e = serde_json::from_str::<AlgorithmSpec>(r#"{"algorithm":"gga","populaton":5}"#).unwrap_err();
        assert!(e.to_string().contains("unknown field `populaton`"), "{e}");
        let e = serde_json::from_str::<AlgorithmSpec>(r#"{"algorithm":"ga"}"#).unwrap_err();
        assert!(e.to_string().contains("unknown variant `ga`"), "{e}");
    }
}
