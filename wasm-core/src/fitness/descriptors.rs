//! Behaviour descriptors: what a motion *did*, measured by the evaluation itself
//! (MODEL.md §4.4). Quality-diversity search keeps the best controller for each cell of a
//! grid over two of them; any run can map its evaluations on such a grid.

use super::Recorder;
use serde::{Deserialize, Serialize};

/// Number of descriptors every described evaluation reports, in [`Descriptor::ALL`] order.
pub const DESCRIPTOR_COUNT: usize = 5;

/// One behaviour descriptor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub enum Descriptor {
    /// Seconds with no node on the ground.
    Airtime,
    /// Final horizontal displacement of the centre of mass, m (+ is to the right).
    Distance,
    /// Highest centre-of-mass height, m.
    PeakHeight,
    /// Touch-downs: landings after at least 20 ms in the air ([`MIN_FLIGHT`](super::recorder::MIN_FLIGHT)).
    Contacts,
    /// Net rotation of the reference rod, turns (+ is counter-clockwise).
    Rotation,
}

impl Descriptor {
    /// Every descriptor, in the order of a described evaluation's values.
    pub const ALL: [Descriptor; DESCRIPTOR_COUNT] =
        [Descriptor::Airtime, Descriptor::Distance, Descriptor::PeakHeight, Descriptor::Contacts, Descriptor::Rotation];

    /// Position in [`Descriptor::ALL`] and in a described evaluation's values.
    pub fn index(self) -> usize {
        Descriptor::ALL.iter().position(|&d| d == self).expect("listed")
    }

    /// Stable name (as in JSON).
    pub fn name(self) -> &'static str {
        match self {
            Descriptor::Airtime => "airtime",
            Descriptor::Distance => "distance",
            Descriptor::PeakHeight => "peakHeight",
            Descriptor::Contacts => "contacts",
            Descriptor::Rotation => "rotation",
        }
    }

    /// Unit of its values ("" for a count).
    pub fn unit(self) -> &'static str {
        match self {
            Descriptor::Airtime => "s",
            Descriptor::Distance | Descriptor::PeakHeight => "m",
            Descriptor::Contacts => "",
            Descriptor::Rotation => "turns",
        }
    }

    /// A grid range that covers what Mr. Star-Man does in a 5 s motion: (min, max).
    pub fn default_range(self) -> (f64, f64) {
        match self {
            Descriptor::Airtime => (0.0, 5.0),
            Descriptor::Distance => (-5.0, 5.0),
            Descriptor::PeakHeight => (0.5, 3.0),
            Descriptor::Contacts => (0.0, 20.0),
            Descriptor::Rotation => (-2.0, 2.0),
        }
    }

    /// Its value for a recorded motion.
    pub fn value(self, rec: &Recorder) -> f64 {
        match self {
            Descriptor::Airtime => rec.airtime,
            Descriptor::Distance => rec.final_x - rec.start_x,
            Descriptor::PeakHeight => rec.max_height,
            Descriptor::Contacts => rec.touchdowns as f64,
            Descriptor::Rotation => (rec.final_phi - rec.start_phi) / core::f64::consts::TAU,
        }
    }
}

/// Every descriptor's value for a recorded motion, in [`Descriptor::ALL`] order.
pub fn describe(rec: &Recorder) -> [f64; DESCRIPTOR_COUNT] {
    Descriptor::ALL.map(|d| d.value(rec))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_through_json() {
        for d in Descriptor::ALL {
            let json = serde_json::to_string(&d).unwrap();
            assert_eq!(json, format!("\"{}\"", d.name()));
            assert_eq!(serde_json::from_str::<Descriptor>(&json).unwrap(), d);
            assert_eq!(Descriptor::ALL[d.index()], d);
            let (lo, hi) = d.default_range();
            assert!(lo < hi);
        }
        assert!(serde_json::from_str::<Descriptor>("\"height\"").is_err());
    }
}
