//! The banked stimulus–response (BSR) controller of the study (MODEL.md §3).
//!
//! N = 10 rules; rule i has a box [S_lo, S_hi] in sense space and a response: target
//! joint angles θ⁰ and a time constant τ. Every control tick the rule whose box best
//! contains the sense vector becomes active; if no box contains it, the active rule
//! stays. Rule 1 (index 0) is active at t = 0.

pub mod genome;
pub mod sense;

pub use genome::{GenomeLayout, GenomeOps};

use crate::math::same_bits;

/// Number of rules in a controller [paper].
pub const RULES: usize = 10;

/// Half-widths below this count as this (a flat box is no division by zero).
pub const MIN_HALF_WIDTH: f64 = 1e-6;

/// One side pair of a rule's box, ready for scoring: S inside ⇔ |S_k − centre| · inv_half ≤ 1.
#[derive(Clone, Copy, Debug, Default)]
struct Side {
    centre: f64,
    inv_half: f64, // 1 / max(h, ε)
    sense: usize,  // k
}

impl Side {
    /// 1 − |S_k − c_k| / h_k: at least 0 exactly when S lies between this side pair.
    #[inline]
    fn score(&self, sense: &[f64]) -> f64 {
        1.0 - (sense[self.sense] - self.centre).abs() * self.inv_half
    }
}

/// A controller decoded from a genome, ready to run.
#[derive(Clone, Debug)]
pub struct Controller {
    senses: usize,
    // Per rule, its box sides from the narrowest to the widest (rules × senses): the early
    // exit in `select` then usually comes after one or two comparisons. The score is
    // a minimum, so the order never changes its value.
    sides: Vec<Side>,
    /// Target angle per rule and per rod (rules × rods; the reference rod's entry is 0).
    pub targets: Vec<f64>,
    /// Time constant per rule, s.
    pub tau: Vec<f64>,
    rods: usize,
    approach: Vec<f64>, // per rule: 1 − e^(−dt/τ)
    /// Index of the active rule.
    pub active: usize,
}

impl Controller {
    /// Decode `genome` (its length must match `layout`). Genes outside their ranges are
    /// clipped, so a hand-edited genome still runs; a non-finite gene is an error.
    pub fn new(layout: &GenomeLayout, genome: &[f64]) -> Result<Controller, crate::physics::Invalid> {
        if genome.len() != layout.len() || genome.iter().any(|g| !g.is_finite()) {
            return Err(crate::physics::Invalid::BadGenome);
        }
        let s = layout.senses;
        let mut c = Controller {
            senses: s,
            sides: vec![Side::default(); RULES * s],
            targets: vec![0.0; RULES * layout.rods],
            tau: vec![0.0; RULES],
            rods: layout.rods,
            approach: vec![0.0; RULES],
            active: 0,
        };
        for rule in 0..RULES {
            c.decode_rule(layout, genome, rule);
        }
        Ok(c)
    }

    /// Rule `rule`'s box, response and time constant from `genome` (the servo's approach
    /// fraction is [`prepare`](Self::prepare)'s).
    fn decode_rule(&mut self, layout: &GenomeLayout, genome: &[f64], rule: usize) {
        let s = self.senses;
        let row = &mut self.sides[rule * s..(rule + 1) * s];
        for (k, side) in row.iter_mut().enumerate() {
            let (lo, hi) = layout.box_bounds(genome, rule, k);
            *side = Side { centre: 0.5 * (lo + hi), inv_half: 1.0 / (0.5 * (hi - lo)).max(MIN_HALF_WIDTH), sense: k };
        }
        row.sort_by(|a, b| b.inv_half.total_cmp(&a.inv_half));
        for (j, &rod) in layout.joint_rods.iter().enumerate() {
            self.targets[rule * layout.rods + rod] = layout.target(genome, rule, j);
        }
        self.tau[rule] = layout.tau(genome, rule);
    }

    /// This controller (prepared for steps of `dt`) with the rules `rules` decoded from
    /// `genome` instead: bit for bit `Controller::new(layout, genome)` prepared for `dt`
    /// when `genome` differs from this controller's genome in those rules only.
    pub fn with_rules(
        &self,
        layout: &GenomeLayout,
        genome: &[f64],
        rules: &[usize],
        dt: f64,
    ) -> Result<Controller, crate::physics::Invalid> {
        if genome.len() != layout.len() {
            return Err(crate::physics::Invalid::BadGenome);
        }
        let mut c = self.clone();
        c.active = 0;
        for &rule in rules {
            if genome[rule * layout.rule_len..(rule + 1) * layout.rule_len].iter().any(|g| !g.is_finite()) {
                return Err(crate::physics::Invalid::BadGenome);
            }
            c.decode_rule(layout, genome, rule);
            c.approach[rule] = crate::physics::world::approach_fraction(dt, c.tau[rule]);
        }
        Ok(c)
    }

    /// Score of rule `i` for `sense` when it is at least `floor`, else None (usually
    /// known after the narrowest side). The value is the one [`select`](Self::select)
    /// compares.
    #[inline]
    pub fn score_from(&self, i: usize, sense: &[f64], floor: f64) -> Option<f64> {
        let mut s = f64::INFINITY;
        for side in &self.sides[i * self.senses..(i + 1) * self.senses] {
            let v = side.score(sense);
            if v < s {
                s = v;
                if s < floor {
                    return None;
                }
            }
        }
        Some(s)
    }

    /// Score of rule `i` for sense vector `sense`: min over k of 1 − |S_k − c_k| / h_k.
    /// The sense vector lies inside the rule's box exactly when the score is ≥ 0.
    pub fn score(&self, i: usize, sense: &[f64]) -> f64 {
        let sides = &self.sides[i * self.senses..(i + 1) * self.senses];
        sides.iter().map(|side| side.score(sense)).fold(f64::INFINITY, f64::min)
    }

    /// One control tick: the highest-scoring rule with score ≥ 0 becomes active (lowest
    /// index on ties); if no rule scores ≥ 0 the active rule stays. Returns it.
    #[inline(always)]
    pub fn select(&mut self, sense: &[f64]) -> usize {
        let sense = &sense[..self.senses];
        let mut best = 0.0; // a rule must score at least 0 (S inside its box)
        let mut best_rule = None;
        for i in 0..RULES {
            // Cut short once it is certain to end below `best` (most boxes miss S on their
            // narrowest side, which comes first).
            let Some(s) = self.score_from(i, sense, best) else { continue };
            // Strictly greater keeps the lowest index on ties; the first rule at exactly 0
            // still counts as inside.
            if s > best || (best_rule.is_none() && s >= 0.0) {
                best = s;
                best_rule = Some(i);
            }
        }
        if let Some(i) = best_rule {
            self.active = i;
        }
        self.active
    }

    /// Target angles of the active rule, one per rod.
    pub fn active_targets(&self) -> &[f64] {
        &self.targets[self.active * self.rods..(self.active + 1) * self.rods]
    }

    /// Time constant of the active rule, s.
    pub fn active_tau(&self) -> f64 {
        self.tau[self.active]
    }

    /// Precompute each rule's servo approach fraction for steps of `dt` seconds.
    pub fn prepare(&mut self, dt: f64) {
        self.approach = self.tau.iter().map(|&t| crate::physics::world::approach_fraction(dt, t)).collect();
    }

    /// Servo approach fraction of the active rule for one step (after [`prepare`](Self::prepare)).
    pub fn active_approach(&self) -> f64 {
        self.approach[self.active]
    }

    /// True when rule `rule` asks for exactly what `other`'s rule `other_rule` asks for:
    /// the same bits in every target angle and in the approach fraction (both prepared
    /// for the same step), so the servo cannot tell them apart.
    pub fn same_response(&self, rule: usize, other: &Controller, other_rule: usize) -> bool {
        self.approach[rule].to_bits() == other.approach[other_rule].to_bits()
            && same_bits(
                &self.targets[rule * self.rods..(rule + 1) * self.rods],
                &other.targets[other_rule * other.rods..(other_rule + 1) * other.rods],
            )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::presets;

    /// A Mr. Star-Man controller whose every box is "don't care" except those we set.
    fn controller_with_boxes(boxes: &[(usize, usize, f64, f64)]) -> (GenomeLayout, Controller) {
        let fig = presets::star_man();
        let topo = fig.validate().unwrap();
        let layout = GenomeLayout::new(&fig, &topo);
        let mut g = vec![0.0; layout.len()];
        for rule in 0..RULES {
            for k in 0..layout.senses {
                // Every box empty by default: [0.9, 1.0] on every sense is never hit by 0.2.
                g[layout.lo(rule, k)] = 0.9;
                g[layout.hi(rule, k)] = 1.0;
            }
            g[layout.tau_offset(rule)] = 0.5;
        }
        for &(rule, k, lo, hi) in boxes {
            g[layout.lo(rule, k)] = lo;
            g[layout.hi(rule, k)] = hi;
        }
        let c = Controller::new(&layout, &g).unwrap();
        (layout, c)
    }

    fn open_rule(boxes: &mut Vec<(usize, usize, f64, f64)>, rule: usize, senses: usize, lo: f64, hi: f64) {
        for k in 0..senses {
            boxes.push((rule, k, lo, hi));
        }
    }

    #[test]
    fn no_box_matches_previous_rule_stays() {
        let (layout, mut c) = controller_with_boxes(&[]);
        assert_eq!(c.active, 0, "rule 1 is active at t = 0");
        let sense = vec![0.2; layout.senses];
        assert_eq!(c.select(&sense), 0);
        c.active = 7;
        assert_eq!(c.select(&sense), 7, "no box contains S: the active rule stays");
    }

    #[test]
    fn highest_score_wins_and_ties_go_to_lowest_index() {
        let s = 12;
        let mut boxes = vec![];
        open_rule(&mut boxes, 3, s, 0.0, 0.4); // centre 0.2, h 0.2: score 1 at S = 0.2
        open_rule(&mut boxes, 5, s, 0.0, 1.0); // centre 0.5, h 0.5: score 0.4 at S = 0.2
        let (_, mut c) = controller_with_boxes(&boxes);
        let sense = vec![0.2; s];
        assert!((c.score(3, &sense) - 1.0).abs() < 1e-12);
        assert!((c.score(5, &sense) - 0.4).abs() < 1e-12);
        assert_eq!(c.select(&sense), 3);
        // Identical boxes on rules 6 and 4: a tie goes to rule 4 (lower index).
        let mut boxes = vec![];
        open_rule(&mut boxes, 6, s, 0.1, 0.3);
        open_rule(&mut boxes, 4, s, 0.1, 0.3);
        let (_, mut c) = controller_with_boxes(&boxes);
        c.active = 9;
        assert_eq!(c.select(&sense), 4);
    }

    #[test]
    fn score_is_the_worst_dimension_and_zero_on_the_boundary() {
        let s = 12;
        let mut boxes = vec![];
        open_rule(&mut boxes, 2, s, 0.0, 1.0);
        boxes.push((2, 7, 0.2, 0.6)); // sense 7 at the box edge 0.2: score 0
        let (_, mut c) = controller_with_boxes(&boxes);
        let mut sense = vec![0.5; s];
        sense[7] = 0.2;
        assert!(c.score(2, &sense).abs() < 1e-12);
        assert_eq!(c.select(&sense), 2, "on the boundary counts as inside");
        sense[7] = 0.19;
        c.active = 0;
        assert_eq!(c.select(&sense), 0, "just outside: no switch");
    }

    #[test]
    fn flat_box_is_no_division_by_zero() {
        let s = 12;
        let mut boxes = vec![];
        open_rule(&mut boxes, 1, s, 0.3, 0.3);
        let (_, c) = controller_with_boxes(&boxes);
        let sense = vec![0.3; s];
        assert_eq!(c.score(1, &sense), 1.0);
        assert!(c.score(1, &vec![0.31; s]).is_finite());
    }
}
