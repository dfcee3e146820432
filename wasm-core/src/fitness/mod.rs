//! Fitness: a weighted sum of terms over the simulated motion (MODEL.md §4), higher is
//! better, and the five problem presets.

pub mod descriptors;
pub mod problems;
pub mod recorder;

pub use descriptors::{Descriptor, DESCRIPTOR_COUNT};
pub use recorder::Recorder;

use serde::{Deserialize, Serialize};

/// One term of the catalogue with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase", rename_all_fields = "camelCase", tag = "term", deny_unknown_fields)]
pub enum Term {
    /// Highest centre-of-mass height reached, m (the study's jump example).
    MaxHeight,
    /// Final horizontal displacement of the centre of mass along `direction` (±1), m.
    Distance {
        /// +1 rewards moving right, −1 left.
        #[serde(default = "one")]
        #[cfg_attr(test, ts(as = "Option<_>", optional))]
        direction: f64,
    },
    /// Highest height of the lowest node over the motion, m.
    Clearance,
    /// Time with no node on the ground, s.
    Airtime,
    /// Horizontal distance the centre of mass covers while airborne, m.
    Leap,
    /// Net rotation of the reference rod in turns along `direction` (+1 counter-clockwise).
    Rotation {
        /// +1 counts counter-clockwise turns, −1 clockwise.
        #[serde(default = "one")]
        #[cfg_attr(test, ts(as = "Option<_>", optional))]
        direction: f64,
        /// Count the rotation only if the reference rod ends within `upright_tolerance`
        /// of its initial orientation.
        #[serde(default)]
        #[cfg_attr(test, ts(as = "Option<_>", optional))]
        upright_only: bool,
        /// Tolerance for "upright", rad. Usually π/4.
        #[serde(default = "quarter_pi")]
        #[cfg_attr(test, ts(as = "Option<_>", optional))]
        upright_tolerance: f64,
    },
    /// Mean horizontal speed of the centre of mass, m/s.
    MeanSpeed,
    /// Effort, ∫ Σ |θ̇| dt over all joints, rad.
    Effort,
    /// Seconds that must-not-touch nodes spend on the ground (summed over those nodes).
    NoTouch,
}

fn one() -> f64 {
    1.0
}
fn quarter_pi() -> f64 {
    core::f64::consts::FRAC_PI_4
}

impl Term {
    /// One term of every kind, with its default parameters (the catalogue lists these).
    pub fn defaults() -> [Term; 9] {
        [
            Term::MaxHeight,
            Term::Distance { direction: one() },
            Term::Clearance,
            Term::Airtime,
            Term::Leap,
            Term::Rotation { direction: one(), upright_only: false, upright_tolerance: quarter_pi() },
            Term::MeanSpeed,
            Term::Effort,
            Term::NoTouch,
        ]
    }

    /// Stable name of the term kind.
    pub fn name(&self) -> &'static str {
        match self {
            Term::MaxHeight => "maxHeight",
            Term::Distance { .. } => "distance",
            Term::Clearance => "clearance",
            Term::Airtime => "airtime",
            Term::Leap => "leap",
            Term::Rotation { .. } => "rotation",
            Term::MeanSpeed => "meanSpeed",
            Term::Effort => "effort",
            Term::NoTouch => "noTouch",
        }
    }

    /// Value of this term for a recorded motion.
    pub fn value(&self, rec: &Recorder) -> f64 {
        match *self {
            Term::MaxHeight => rec.max_height,
            Term::Distance { direction } => direction * (rec.final_x - rec.start_x),
            Term::Clearance => rec.max_clearance,
            Term::Airtime => rec.airtime,
            Term::Leap => rec.leap,
            Term::Rotation { direction, upright_only, upright_tolerance } => {
                let turns = direction * (rec.final_phi - rec.start_phi) / core::f64::consts::TAU;
                let off = crate::math::wrap_angle(rec.final_phi - rec.start_phi).abs();
                if upright_only && off > upright_tolerance {
                    0.0
                } else {
                    turns
                }
            }
            Term::MeanSpeed => rec.path_x / rec.duration.max(f64::MIN_POSITIVE),
            Term::Effort => rec.effort,
            Term::NoTouch => rec.no_touch_time,
        }
    }
}

/// A term with its weight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub struct WeightedTerm {
    /// Weight; negative weights make penalties.
    pub weight: f64,
    /// The term.
    #[serde(flatten)]
    pub term: Term,
}

/// A fitness function: Σ weight × term.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct Fitness {
    /// The terms.
    pub terms: Vec<WeightedTerm>,
}

/// Most terms a fitness may have.
pub const MAX_TERMS: usize = 32;

impl Fitness {
    /// Check weights and parameters.
    pub fn validate(&self) -> Result<(), String> {
        if self.terms.is_empty() {
            return Err("the fitness has no terms; add at least one".into());
        }
        if self.terms.len() > MAX_TERMS {
            return Err(format!("the fitness has {} terms; at most {MAX_TERMS} are allowed", self.terms.len()));
        }
        for (i, t) in self.terms.iter().enumerate() {
            if !t.weight.is_finite() || t.weight.abs() > 1e6 {
                return Err(format!(
                    "fitness term {} ({}) has weight {}; it must be a finite number within ±10⁶",
                    i + 1,
                    t.term.name(),
                    t.weight
                ));
            }
            match t.term {
                Term::Distance { direction } | Term::Rotation { direction, .. }
                    if !direction.is_finite() || direction.abs() > 1e6 =>
                {
                    return Err(format!(
                        "fitness term {} ({}) has direction {direction}; use 1 or −1",
                        i + 1,
                        t.term.name()
                    ));
                }
                Term::Rotation { upright_tolerance, .. }
                    if !(0.0..=core::f64::consts::PI).contains(&upright_tolerance) =>
                {
                    return Err(format!(
                        "fitness term {} (rotation) has upright tolerance {upright_tolerance}; it must lie in [0, π]",
                        i + 1
                    ));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Per-term values and the weighted sum.
    pub fn score(&self, rec: &Recorder, values: &mut Vec<f64>) -> f64 {
        values.clear();
        let mut total = 0.0;
        for t in &self.terms {
            let v = t.term.value(rec);
            values.push(v);
            total += t.weight * v;
        }
        total
    }

    /// The fitness in words, e.g. "1 × max height of the centre of mass (m)".
    pub fn describe(&self) -> String {
        let mut out = String::new();
        for (i, t) in self.terms.iter().enumerate() {
            let what = match &t.term {
                Term::MaxHeight => "highest centre-of-mass height (m)".to_string(),
                Term::Distance { direction } => {
                    format!("distance travelled {} (m)", if *direction >= 0.0 { "to the right" } else { "to the left" })
                }
                Term::Clearance => "highest clearance of the lowest node (m)".to_string(),
                Term::Airtime => "time in the air (s)".to_string(),
                Term::Leap => "distance covered while airborne (m)".to_string(),
                Term::Rotation { direction, upright_only, .. } => format!(
                    "{} turns of the reference rod{}",
                    if *direction >= 0.0 { "counter-clockwise" } else { "clockwise" },
                    if *upright_only { ", if it ends upright" } else { "" }
                ),
                Term::MeanSpeed => "mean horizontal speed (m/s)".to_string(),
                Term::Effort => "joint effort ∫Σ|θ̇|dt (rad)".to_string(),
                Term::NoTouch => "seconds a must-not-touch node spends on the ground".to_string(),
            };
            // Signs are words between the terms: "a − 0.5 × b", never "a + -0.5 × b".
            let sign = match (i, t.weight < 0.0) {
                (0, false) => "",
                (0, true) => "−",
                (_, false) => " + ",
                (_, true) => " − ",
            };
            out.push_str(&format!("{sign}{} × {what}", t.weight.abs()));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn description_writes_signs_between_terms() {
        let f = |terms: Vec<(f64, Term)>| Fitness {
            terms: terms.into_iter().map(|(weight, term)| WeightedTerm { weight, term }).collect(),
        };
        let walk = f(vec![(1.0, Term::Distance { direction: 1.0 }), (-0.5, Term::NoTouch)]);
        assert_eq!(
            walk.describe(),
            "1 × distance travelled to the right (m) − 0.5 × seconds a must-not-touch node spends on the ground"
        );
        assert_eq!(f(vec![(-2.0, Term::Effort)]).describe(), "−2 × joint effort ∫Σ|θ̇|dt (rad)");
    }

    #[test]
    fn term_json_is_camel_case_and_strict() {
        let f: Fitness = serde_json::from_str(
            r#"{"terms":[{"weight":1,"term":"rotation","direction":-1,"uprightOnly":true,"uprightTolerance":0.5}]}"#,
        )
        .unwrap();
        assert_eq!(f.terms[0].term, Term::Rotation { direction: -1.0, upright_only: true, upright_tolerance: 0.5 });
        assert!(serde_json::from_str::<Fitness>(r#"{"terms":[{"weight":1,"term":"rotation","upright_only":true}]}"#)
            .is_err());
        assert!(serde_json::from_str::<Fitness>(r#"{"terms":[{"weight":1,"term":"jump"}]}"#).is_err());
    }
}
