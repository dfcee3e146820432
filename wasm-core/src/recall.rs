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
//! the parent's motion, so most children are recalled for the cost of their controller's
//! ticks instead of simulated.
//!
//! The reference of a genome is the remembered genome that differs from it in the fewest
//! rules; any reference gives the same bits, so which one is found only decides the
//! speed. When fewer than [`RANKED`] rules differ, only those rules are scored at each
//! tick: the reference keeps, per tick, its controller's best rules there, and the best of
//! them that the genome shares stands in for every rule it shares.

use std::sync::{Arc, OnceLock};

use crate::controller::{Controller, GenomeLayout, RULES};
use crate::fitness::DESCRIPTOR_COUNT;
use crate::math::{hash_bits, same_bits};
use crate::scenario::{Evaluation, Progress, Scenario, Trail};

/// Remembered genomes; the least recently used goes first. 256 holds a population of the
/// study's sizes (10–100) and its latest children (with 64, GGA-2 recalled 89% of a run of
/// 40,000 instead of 96%; a lookup passes over every entry).
const CAPACITY: usize = 256;
/// Most bytes of motions kept, were every entry on a motion of its own (long motions keep
/// fewer entries, at least [`FEWEST`]); a motion of the default problem takes about 140 kB
/// with a ranking.
const TRAIL_BYTES: usize = 32 << 20;
/// Fewest entries kept, however long the motions.
const FEWEST: usize = 8;
/// Most bytes of trails a batch gathers while its motions are simulated (every lane keeps
/// its trail until the batch ends). A batch whose trails would take more, or a motion whose
/// trail alone is more than [`TRAIL_BYTES`] / [`FEWEST`], is simulated without trails and
/// remembered not at all: the same bits, only not recalled later. Without this bound a
/// long motion controlled every step (a million ticks: about 1 GB of trail for each lane)
/// ran the WebAssembly instance out of memory.
const BATCH_TRAIL_BYTES: usize = 256 << 20;
/// Best rules a reference keeps per tick ([`Ranked`]): a genome that differs from it in
/// fewer rules is followed by scoring only its own rules.
const RANKED: usize = 4;

/// A simulated motion: the controller that made it (prepared for the step), the rule it
/// made active at every tick and the senses met there ([`Trail`]), its evaluation and
/// descriptors (when measured).
#[derive(Debug)]
struct Motion {
    controller: Controller,
    trail: Trail,
    eval: Evaluation,
    descriptors: Option<[f64; DESCRIPTOR_COUNT]>,
}

/// At one tick of a motion, a controller's best rules: up to [`RANKED`] rules whose box
/// holds the senses (score ≥ 0), best first and the lowest index first among equal scores;
/// fewer than [`RANKED`] are all there were.
#[derive(Clone, Copy, Debug)]
struct Ranked {
    scores: [f64; RANKED],
    rules: [u8; RANKED],
    count: u8,
}

/// A remembered genome: its [`Key`], controller (prepared for the step) and the motion it
/// makes (its own, or the one it was recalled from).
#[derive(Clone, Debug)]
struct Entry {
    key: Key,
    /// The motion measured the behaviour descriptors.
    described: bool,
    used: u64,
    genome: Vec<f64>,
    controller: Controller,
    /// The controller's best rules at every tick of the motion, and the rule it makes
    /// active there; ranked the first time a genome is followed from this one.
    ranking: OnceLock<(Vec<Ranked>, Vec<u8>)>,
    motion: Arc<Motion>,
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

    /// True when the memory is in use ([`set_enabled`](Self::set_enabled)).
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Evaluations recalled and simulated so far.
    pub fn counts(&self) -> (u64, u64) {
        (self.recalled, self.simulated)
    }

    /// Genomes remembered now, each with its motion.
    pub fn remembered(&self) -> usize {
        self.entries.len()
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
        // Trails are kept (and motions remembered) only while they fit the byte bounds.
        let mut keep = false;
        if self.enabled {
            // Entries kept: as many whole motions of this scenario as the bytes allow.
            let physics = &scenario.config.physics;
            let per_tick = 8 * scenario.layout.senses + 1 + std::mem::size_of::<Ranked>();
            let trail_bytes = (physics.steps() / physics.steps_per_tick().max(1) + 1) * per_tick;
            keep =
                trail_bytes <= TRAIL_BYTES / FEWEST && trail_bytes.saturating_mul(genomes.len()) <= BATCH_TRAIL_BYTES;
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
        if keep {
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
                let descriptors = describe.then_some(d);
                let motion = Motion { controller: controller.clone(), trail, eval: eval.clone(), descriptors };
                let key = Key::of(&scenario.layout, genomes[row]);
                self.remember(genomes[row], key, controller, Arc::new(motion));
            }
            out[row] = Some((eval, d));
        }
        self.simulated += rows.len() as u64;
        out.into_iter().map(|e| e.expect("every genome evaluated")).collect()
    }

    /// The evaluation of `genome` from the motion of its nearest remembered genome, if its
    /// controller makes the same choices along it; the genome is then remembered on it.
    fn recall(
        &mut self,
        scenario: &Scenario,
        genome: &[f64],
        describe: bool,
    ) -> Option<(Evaluation, [f64; DESCRIPTOR_COUNT])> {
        let layout = &scenario.layout;
        let key = Key::of(layout, genome);
        let nearest = self.nearest(layout, genome, &key, describe)?;
        self.clock += 1;
        let entry = &mut self.entries[nearest];
        entry.used = self.clock;
        let entry = &self.entries[nearest];
        let changed = changed_rules(layout, genome, &key, entry);
        let motion = entry.motion.clone();
        let found = (motion.eval.clone(), motion.descriptors.unwrap_or([f64::NAN; DESCRIPTOR_COUNT]));
        if changed.is_empty() {
            self.recalled += 1;
            return Some(found);
        }
        let controller = if changed.len() < RANKED {
            follows_changed(scenario, genome, entry, &changed)
        } else {
            follows(scenario, genome, &motion)
        }?;
        self.recalled += 1;
        self.remember(genome, key, controller, motion);
        Some(found)
    }

    /// The remembered genome that differs from `genome` (its [`Key`] `key`) in the fewest
    /// rules, the most recently used among those, passing over motions without descriptors
    /// when they are asked for. Rule 1 acts from t = 0, so only a motion whose controller
    /// has `genome`'s response genes for it can be followed (one whose genes clip to the
    /// same response is passed over; every genome on a motion has its rule 1 response).
    fn nearest(&self, layout: &GenomeLayout, genome: &[f64], key: &Key, describe: bool) -> Option<usize> {
        // (index, ranked (0) or not, differing rules, last use): among the closest, one
        // whose ranking is made saves making another.
        let mut best: Option<(usize, u8, usize, u64)> = None;
        for (i, e) in self.entries.iter().enumerate() {
            if e.key.start_hash != key.start_hash || (describe && !e.described) {
                continue;
            }
            let differ = key.rule_hashes.iter().zip(&e.key.rule_hashes).filter(|(a, b)| a != b).count();
            let rank = if e.ranking.get().is_some() { 0 } else { 1 };
            let better = |&(_, r, d, used): &(usize, u8, usize, u64)| {
                (differ, rank) < (d, r) || ((differ, rank) == (d, r) && e.used > used)
            };
            if best.as_ref().is_none_or(better) {
                best = Some((i, rank, differ, e.used));
            }
        }
        let (i, ..) = best?;
        let start = start_genes(layout);
        let e = &self.entries[i];
        (e.genome.len() == genome.len() && same_bits(&e.genome[start.clone()], &genome[start])).then_some(i)
    }

    /// Remember `genome` (its [`Key`] `key`, its `controller`) as making `motion`; the
    /// least recently used entry goes when the memory is full, and an entry of the same
    /// genome is replaced.
    fn remember(&mut self, genome: &[f64], key: Key, controller: Controller, motion: Arc<Motion>) {
        self.clock += 1;
        let same = |e: &Entry| e.key.hash == key.hash && same_bits(&e.genome, genome);
        if let Some(i) = self.entries.iter().position(same) {
            let e = &mut self.entries[i];
            // A motion with descriptors stays (the same motion, measured further).
            if motion.descriptors.is_some() || !e.described {
                e.described = motion.descriptors.is_some();
                e.motion = motion;
                e.ranking = OnceLock::new();
            }
            e.used = self.clock;
            return;
        }
        let entry = Entry {
            key,
            described: motion.descriptors.is_some(),
            used: self.clock,
            genome: genome.to_vec(),
            controller,
            ranking: OnceLock::new(),
            motion,
        };
        if self.entries.len() < self.capacity {
            self.entries.push(entry);
        } else if let Some(i) = (0..self.entries.len()).min_by_key(|&i| self.entries[i].used) {
            self.entries[i] = entry;
        }
    }
}

/// What a genome is looked up by: a hash of each rule's genes (their bits; rules with
/// other hashes differ, rules with the same hash are compared gene by gene before they
/// count as the same), of rule 1's response genes and of the whole genome.
#[derive(Clone, Copy, Debug)]
struct Key {
    rule_hashes: [u32; RULES],
    start_hash: u32,
    hash: u64,
}

impl Key {
    fn of(layout: &GenomeLayout, genome: &[f64]) -> Key {
        let mut rule_hashes = [0u32; RULES];
        let mut hash = 0;
        for (h, genes) in rule_hashes.iter_mut().zip(genome.chunks(layout.rule_len.max(1))) {
            let full = hash_bits(0, genes);
            *h = (full >> 32) as u32;
            hash = hash_bits(hash, &[f64::from_bits(full)]);
        }
        let start = hash_bits(0, genome.get(start_genes(layout)).unwrap_or(&[]));
        Key { rule_hashes, start_hash: (start >> 32) as u32, hash }
    }
}

/// Rule 1's response genes: its target angles and time constant.
fn start_genes(layout: &GenomeLayout) -> std::ops::Range<usize> {
    layout.target_offset(0, 0)..layout.tau_offset(0) + 1
}

/// The rules in which `genome` (its [`Key`] `key`) differs from `entry`'s genome.
fn changed_rules(layout: &GenomeLayout, genome: &[f64], key: &Key, entry: &Entry) -> Vec<usize> {
    let genes = |r: usize| r * layout.rule_len..(r + 1) * layout.rule_len;
    (0..RULES)
        .filter(|&r| {
            key.rule_hashes[r] != entry.key.rule_hashes[r] || !same_bits(&genome[genes(r)], &entry.genome[genes(r)])
        })
        .collect()
}

/// `genome`'s controller if, fed `motion`'s senses, it chooses a response with the bits
/// of `motion`'s at t = 0 and at every tick of it.
fn follows(scenario: &Scenario, genome: &[f64], motion: &Motion) -> Option<Controller> {
    let mut controller = Controller::new(&scenario.layout, genome).ok()?;
    controller.prepare(scenario.config.physics.dt);
    let reference = &motion.controller;
    if !controller.same_response(0, reference, 0) {
        return None;
    }
    let n = scenario.layout.senses;
    for (k, &rule) in motion.trail.rules.iter().enumerate() {
        let mine = controller.select(&motion.trail.senses[k * n..(k + 1) * n]);
        if !controller.same_response(mine, reference, rule as usize) {
            return None;
        }
    }
    controller.active = 0;
    Some(controller)
}

/// [`follows`] for a genome that differs from `entry`'s genome in the rules `changed` only
/// (fewer than [`RANKED`]): at each tick the best rule the two share is the best of the
/// entry's ranking outside `changed`, and only the changed rules are scored against it.
fn follows_changed(scenario: &Scenario, genome: &[f64], entry: &Entry, changed: &[usize]) -> Option<Controller> {
    let (layout, dt) = (&scenario.layout, scenario.config.physics.dt);
    let motion = &entry.motion;
    let reference = &motion.controller;
    let controller = entry.controller.with_rules(layout, genome, changed, dt).ok()?;
    if !controller.same_response(0, reference, 0) {
        return None;
    }
    let n = layout.senses;
    let (ranking, actives) = entry.ranking.get_or_init(|| rank(&entry.controller, &motion.trail, n));
    let mut active = 0;
    let ticks = motion.trail.rules.iter().zip(ranking).zip(actives);
    for (k, ((&rule, ranked), &theirs)) in ticks.enumerate() {
        let sense = &motion.trail.senses[k * n..(k + 1) * n];
        // (score, rule) of the best rule so far; a rule must score at least 0.
        let mut best = (0..ranked.count as usize)
            .map(|m| (ranked.scores[m], ranked.rules[m] as usize))
            .find(|(_, r)| !changed.contains(r));
        for &j in changed {
            if let Some(s) = controller.score_from(j, sense, best.map_or(0.0, |b| b.0)) {
                // s is at least the best score: on a tie the lower index wins.
                if best.is_none_or(|(b, i)| s > b || j < i) {
                    best = Some((s, j));
                }
            }
        }
        if let Some((_, w)) = best {
            active = w;
        }
        // A shared rule chosen where the entry's controller chose it has its response,
        // which is the motion's.
        if (active != theirs as usize || changed.contains(&active))
            && !controller.same_response(active, reference, rule as usize)
        {
            return None;
        }
    }
    Some(controller)
}

/// The best rules of `controller` at every tick of `trail` ([`Ranked`]), and the rule it
/// makes active at each.
fn rank(controller: &Controller, trail: &Trail, senses: usize) -> (Vec<Ranked>, Vec<u8>) {
    let mut active = 0;
    (0..trail.rules.len())
        .map(|k| {
            let sense = &trail.senses[k * senses..(k + 1) * senses];
            let mut r = Ranked { scores: [0.0; RANKED], rules: [0; RANKED], count: 0 };
            for i in 0..RULES {
                let full = r.count as usize == RANKED;
                let floor = if full { r.scores[RANKED - 1] } else { 0.0 };
                let Some(s) = controller.score_from(i, sense, floor) else { continue };
                if full && s == floor {
                    continue; // a tie with the last listed: the lower index stays
                }
                let count = r.count as usize;
                let at = (0..count).find(|&m| r.scores[m] < s).unwrap_or(count);
                for m in (at..count.min(RANKED - 1)).rev() {
                    r.scores[m + 1] = r.scores[m];
                    r.rules[m + 1] = r.rules[m];
                }
                (r.scores[at], r.rules[at]) = (s, i as u8);
                r.count = (count + 1).min(RANKED) as u8;
            }
            if r.count > 0 {
                active = r.rules[0];
            }
            (r, active)
        })
        .unzip()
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
        let entry = recall.entries[0].clone();
        let idle = (1..crate::controller::RULES)
            .find(|&r| !entry.motion.trail.rules.contains(&(r as u8)))
            .expect("an idle rule");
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

    /// Following only the changed rules decides as following the whole controller does,
    /// on mutants of evolved-like parents and on rules made to tie with the active one.
    #[test]
    fn following_the_changed_rules_decides_as_following_every_rule() {
        let scenario = Scenario::new(Config::default_problem()).unwrap();
        let (layout, ops) = (&scenario.layout, scenario.ops().clone());
        let mut rng = Rng::new(5);
        let (mut agree, mut followed, mut parted) = (0, 0, 0);
        for seed in 0..6 {
            let parent = scenario.random_genome(seed);
            let mut recall = Recall::new();
            recall.evaluate_batch(&scenario, &[&parent], false);
            let entry = recall.entries[0].clone();
            let active: Vec<usize> = (0..RULES).filter(|&r| entry.motion.trail.rules.contains(&(r as u8))).collect();
            let mut mutants = Vec::new();
            for m in 0..120 {
                let mut g = parent.clone();
                for _ in 0..1 + m % 3 {
                    ops.mutate(&mut rng, &mut g);
                }
                mutants.push(g);
            }
            // Another rule with the box of a rule that acts (equal scores: the index
            // decides), or with a box that holds every sense (it competes everywhere).
            for &a in &active {
                // A rule that acts, its box moved a little on one sense.
                for k in 0..layout.senses {
                    let mut g = parent.clone();
                    g[layout.lo(a, k)] = (g[layout.lo(a, k)] + 0.05).min(g[layout.hi(a, k)]);
                    mutants.push(g);
                }
                for r in 0..RULES {
                    if r == a {
                        continue;
                    }
                    let mut g = parent.clone();
                    for k in 0..layout.senses {
                        g[layout.lo(r, k)] = parent[layout.lo(a, k)];
                        g[layout.hi(r, k)] = parent[layout.hi(a, k)];
                    }
                    mutants.push(g.clone());
                    // ... and the response of the rule it copies, so the choice can part
                    // from the path's without the response parting.
                    for i in layout.target_offset(r, 0)..=layout.tau_offset(r) {
                        g[i] = parent[i - r * layout.rule_len + a * layout.rule_len];
                    }
                    mutants.push(g);
                    let mut wide = parent.clone();
                    for k in 0..layout.senses {
                        (wide[layout.lo(r, k)], wide[layout.hi(r, k)]) = (0.0, 1.0);
                    }
                    mutants.push(wide);
                }
            }
            for g in &mutants {
                let changed = changed_rules(layout, g, &Key::of(layout, g), &entry);
                if changed.len() >= RANKED {
                    continue;
                }
                let whole = follows(&scenario, g, &entry.motion).is_some();
                let part = follows_changed(&scenario, g, &entry, &changed).is_some();
                assert_eq!(part, whole, "seed {seed}, rules {changed:?}");
                agree += 1;
                if whole {
                    followed += 1;
                } else {
                    parted += 1;
                }
            }
        }
        assert!(
            agree > 800 && followed > 500 && parted > 100,
            "{agree} compared: {followed} followed, {parted} parted"
        );
    }
}
