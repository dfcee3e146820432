//! Evaluations recalled from a motion already simulated instead of simulated again
//! (docs/physics.md §10).
//!
//! A genome reaches the physics only through its controller's choices: the target angles
//! and the approach fraction in effect at each step, chosen at the control ticks from the
//! senses. Feed a new genome's controller the senses that an evaluated genome (its
//! reference) met at every tick: if at every tick it chooses a response with the same
//! bits as the reference's, then step by step the servo gets the same commands from the
//! same state, so the motion, its records and its evaluation are the reference's, bit for
//! bit (by induction over the ticks; the physics is deterministic). A search's children
//! are near copies of their parents, and most mutations change a rule that never acts on
//! the parent's path, so most children are recalled for the cost of their controller's
//! ticks instead of simulated.
//!
//! The reference of a genome is the remembered one that differs from it in the fewest
//! genes; any reference gives the same bits, so which one is found only decides the speed.

use std::sync::Arc;

use crate::controller::Controller;
use crate::fitness::DESCRIPTOR_COUNT;
use crate::math::same_bits;
use crate::scenario::{Evaluation, Progress, Scenario, Trail};

/// Remembered evaluations; the least recently used goes first. 64 holds a population of
/// the study's sizes (10–100) and their latest children.
const CAPACITY: usize = 64;
/// Most bytes of trails kept (long motions keep fewer entries, at least [`FEWEST`]); the
/// default problem's trails take about 100 kB each.
const TRAIL_BYTES: usize = 16 << 20;
/// Fewest entries kept, however long the motions.
const FEWEST: usize = 8;

/// An evaluated motion's path: its controller (prepared for the step) and its [`Trail`].
#[derive(Debug)]
struct Path {
    controller: Controller,
    trail: Trail,
}

/// A remembered genome: its path (shared by every genome recalled from it), evaluation and
/// descriptors (when measured).
#[derive(Clone, Debug)]
struct Entry {
    genome: Vec<f64>,
    path: Arc<Path>,
    eval: Evaluation,
    descriptors: Option<[f64; DESCRIPTOR_COUNT]>,
    used: u64,
}

/// The remembered evaluations of one scenario (a search run's, or a worker's).
#[derive(Clone, Debug)]
pub struct Recall {
    entries: Vec<Entry>,
    clock: u64,
    enabled: bool,
    capacity: usize,
    recalled: u64,
    simulated: u64,
}

impl Default for Recall {
    fn default() -> Self {
        Recall::new()
    }
}

impl Recall {
    /// An empty memory, in use.
    pub fn new() -> Recall {
        Recall { entries: Vec::new(), clock: 0, enabled: true, capacity: CAPACITY, recalled: 0, simulated: 0 }
    }

    /// Use the memory (`true`, the default) or simulate every genome (to compare).
    pub fn set_enabled(&mut self, enabled: bool) {
        self.enabled = enabled;
        if !enabled {
            self.entries.clear();
        }
    }

    /// Evaluations recalled and simulated so far.
    pub fn counts(&self) -> (u64, u64) {
        (self.recalled, self.simulated)
    }

    /// Evaluate every genome of `genomes` (the bits of [`Scenario::evaluate_batch`]), with
    /// its behaviour descriptors when `describe`; recalled where a remembered motion
    /// allows, the rest simulated in lanes and remembered.
    pub fn evaluate_batch(
        &mut self,
        scenario: &Scenario,
        genomes: &[&[f64]],
        describe: bool,
    ) -> Vec<(Evaluation, [f64; DESCRIPTOR_COUNT])> {
        let mut out: Vec<Option<(Evaluation, [f64; DESCRIPTOR_COUNT])>> = vec![None; genomes.len()];
        let mut missed = Vec::new();
        if self.enabled {
            // Entries kept: as many whole trails of this scenario as the bytes allow.
            let physics = &scenario.config.physics;
            let trail_bytes =
                (physics.steps() / physics.steps_per_tick().max(1) + 1) * (8 * scenario.layout.senses + 1);
            self.capacity = (TRAIL_BYTES / trail_bytes.max(1)).clamp(FEWEST, CAPACITY);
            self.entries.truncate(self.capacity);
            for (k, genome) in genomes.iter().enumerate() {
                match self.recall(scenario, genome, describe) {
                    Some(found) => out[k] = Some(found),
                    None => missed.push(k),
                }
            }
        } else {
            missed.extend(0..genomes.len());
        }
        let rows: Vec<&[f64]> = missed.iter().map(|&k| genomes[k]).collect();
        let mut simulated = Vec::with_capacity(rows.len());
        let mut collect = |k, eval, progress: Progress| {
            let d = if describe { progress.descriptors(&eval) } else { [f64::NAN; DESCRIPTOR_COUNT] };
            simulated.push((k, eval, d, progress));
        };
        // Trails only when they are remembered: the loop that keeps none is the leaner one.
        if self.enabled {
            scenario.evaluate_lanes::<true>(&rows, describe, &mut collect);
        } else {
            scenario.evaluate_lanes::<false>(&rows, describe, &mut collect);
        }
        // Remembered in the batch's order, so that what is kept never depends on the order
        // in which the lanes finish.
        simulated.sort_by_key(|s| s.0);
        for (k, eval, d, progress) in simulated {
            let row = missed[k];
            if let (Some(controller), Some(trail)) = (progress.controller, progress.trail) {
                let path = Arc::new(Path { controller, trail });
                self.remember(genomes[row], path, &eval, describe.then_some(d));
            }
            out[row] = Some((eval, d));
        }
        self.simulated += rows.len() as u64;
        out.into_iter().map(|e| e.expect("every genome evaluated")).collect()
    }

    /// The evaluation of `genome` from its nearest remembered motion, if its controller
    /// makes the same choices along it.
    fn recall(
        &mut self,
        scenario: &Scenario,
        genome: &[f64],
        describe: bool,
    ) -> Option<(Evaluation, [f64; DESCRIPTOR_COUNT])> {
        // Rule 1 acts from t = 0, so a remembered genome with other genes for its response
        // cannot be followed (one whose genes clip to the same response is passed over).
        let layout = &scenario.layout;
        let first = layout.target_offset(0, 0)..layout.tau_offset(0) + 1;
        let nearest = self.nearest(genome, first)?;
        let entry = &self.entries[nearest];
        if describe && entry.descriptors.is_none() {
            return None;
        }
        let same = same_bits(&entry.genome, genome) || follows(scenario, genome, &entry.path);
        self.clock += 1;
        self.entries[nearest].used = self.clock;
        if !same {
            return None;
        }
        let found = &self.entries[nearest];
        let (path, eval, descriptors) = (found.path.clone(), found.eval.clone(), found.descriptors);
        self.recalled += 1;
        self.remember(genome, path, &eval, descriptors);
        Some((eval, descriptors.unwrap_or([f64::NAN; DESCRIPTOR_COUNT])))
    }

    /// The remembered genome that differs from `genome` in the fewest genes (the first
    /// such) among those with its length and the same bits in the genes of `first`.
    fn nearest(&self, genome: &[f64], first: core::ops::Range<usize>) -> Option<usize> {
        let mut best: Option<(usize, usize)> = None;
        for (i, e) in self.entries.iter().enumerate() {
            if e.genome.len() != genome.len() || !same_bits(&e.genome[first.clone()], &genome[first.clone()]) {
                continue;
            }
            let limit = best.map_or(usize::MAX, |b| b.1);
            let mut differ = 0;
            for (a, b) in e.genome.iter().zip(genome) {
                differ += (a.to_bits() != b.to_bits()) as usize;
                if differ >= limit {
                    break;
                }
            }
            if differ < limit {
                best = Some((i, differ));
            }
        }
        best.map(|b| b.0)
    }

    /// Remember `genome` as moving along `path` to `eval`; the least recently used entry
    /// goes when the memory is full, and an entry of the same genome is replaced.
    fn remember(
        &mut self,
        genome: &[f64],
        path: Arc<Path>,
        eval: &Evaluation,
        descriptors: Option<[f64; DESCRIPTOR_COUNT]>,
    ) {
        self.clock += 1;
        let entry = Entry { genome: genome.to_vec(), path, eval: eval.clone(), descriptors, used: self.clock };
        if let Some(i) = self.entries.iter().position(|e| same_bits(&e.genome, genome)) {
            let kept = self.entries[i].descriptors;
            self.entries[i] = Entry { descriptors: entry.descriptors.or(kept), ..entry };
        } else if self.entries.len() < self.capacity {
            self.entries.push(entry);
        } else if let Some(i) = (0..self.entries.len()).min_by_key(|&i| self.entries[i].used) {
            self.entries[i] = entry;
        }
    }
}

/// True when `genome`'s controller, fed `path`'s senses, chooses a response with the bits
/// of `path`'s at t = 0 and at every tick of it.
fn follows(scenario: &Scenario, genome: &[f64], path: &Path) -> bool {
    let Ok(mut controller) = Controller::new(&scenario.layout, genome) else { return false };
    controller.prepare(scenario.config.physics.dt);
    let reference = &path.controller;
    if !controller.same_response(0, reference, 0) {
        return false;
    }
    let n = scenario.layout.senses;
    for (k, &rule) in path.trail.rules.iter().enumerate() {
        let mine = controller.select(&path.trail.senses[k * n..(k + 1) * n]);
        if !controller.same_response(mine, reference, rule as usize) {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use crate::scenario::Config;
    use crate::search::Operators;

    fn bits(e: &Evaluation, d: &[f64]) -> Vec<u64> {
        let mut v = vec![e.fitness.to_bits(), e.invalid.map_or(0, |r| r.code() as u64 + 1)];
        v.extend(e.terms.iter().chain(d).map(|x| x.to_bits()));
        v
    }

    /// Climbers that keep a child when it is better, as a search does: every evaluation
    /// recalled or simulated has the bits of the scalar evaluation, and most children are
    /// recalled.
    #[test]
    fn recalled_evaluations_are_the_simulated_ones_bit_for_bit() {
        let scenario = Scenario::new(Config::default_problem()).unwrap();
        let ops = scenario.ops().clone();
        let mut rng = Rng::new(17);
        for describe in [false, true] {
            let mut recall = Recall::new();
            let mut parents: Vec<Vec<f64>> = (0..6).map(|s| scenario.random_genome(s)).collect();
            let mut best = vec![f64::NEG_INFINITY; parents.len()];
            for round in 0..30 {
                let children: Vec<Vec<f64>> = parents
                    .iter()
                    .map(|p| {
                        let mut c = p.clone();
                        if round > 0 {
                            ops.mutate(&mut rng, &mut c);
                        }
                        c
                    })
                    .collect();
                let rows: Vec<&[f64]> = children.iter().map(|c| c.as_slice()).collect();
                let got = recall.evaluate_batch(&scenario, &rows, describe);
                for (k, (eval, d)) in got.iter().enumerate() {
                    let (want, want_d) = scenario.evaluate_described(&children[k]);
                    let want_d = if describe { want_d } else { [f64::NAN; DESCRIPTOR_COUNT] };
                    assert_eq!(bits(eval, d), bits(&want, &want_d), "round {round}, child {k}");
                    if eval.fitness > best[k] {
                        best[k] = eval.fitness;
                        parents[k] = children[k].clone();
                    }
                }
            }
            let (recalled, simulated) = recall.counts();
            assert_eq!(recalled + simulated, 180);
            assert!(recalled > 90 && simulated > 6, "recalled {recalled}, simulated {simulated}");
        }
    }

    /// A change to a rule that never becomes active is recalled; a change to the rule
    /// active from t = 0 is simulated.
    #[test]
    fn only_a_change_the_motion_cannot_see_is_recalled() {
        let scenario = Scenario::new(Config::default_problem()).unwrap();
        let layout = &scenario.layout;
        let parent = scenario.random_genome(3);
        let mut recall = Recall::new();
        recall.evaluate_batch(&scenario, &[&parent], false);
        let path = recall.entries[0].path.clone();
        let idle =
            (1..crate::controller::RULES).find(|&r| !path.trail.rules.contains(&(r as u8))).expect("an idle rule");
        // The first joint's target angle of a rule, moved to the other end of its range.
        let moved = |rule: usize| {
            let mut g = parent.clone();
            let i = layout.target_offset(rule, 0);
            let (lo, hi) = layout.range(i);
            g[i] = if g[i] - lo > hi - g[i] { lo } else { hi };
            g
        };
        let (unseen, seen) = (moved(idle), moved(0));
        recall.evaluate_batch(&scenario, &[&unseen], false);
        assert_eq!(recall.counts(), (1, 1));
        recall.evaluate_batch(&scenario, &[&seen], false);
        assert_eq!(recall.counts(), (1, 2));
    }
}
