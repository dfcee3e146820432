//! Many genomes of one scenario evaluated two at a time, side by side in the SIMD lanes of a
//! [`LaneWorld`] (docs/physics.md §9). Every evaluation is bit for bit the one that
//! [`Scenario::evaluate`] gives: the lanes share only the figure and the order of the work.
//! A lane whose evaluation ends (its last step, or invalid) takes the next genome at once,
//! so both lanes stay busy; the last evaluation of a batch finishes alone in a scalar world.

use crate::controller::Controller;
use crate::fitness::DESCRIPTOR_COUNT;
use crate::math::{F64x2, Real};
use crate::physics::world::SLOTS;
use crate::physics::{LaneWorld, PhysicsModel, World};
use crate::scenario::{Evaluation, Progress, Scenario, Simulation};

/// An evaluation in a lane: its index in the batch and its controller and records.
struct Lane {
    index: usize,
    progress: Progress,
}

impl Scenario {
    /// Evaluate every genome of `genomes` (as [`evaluate`](Self::evaluate) does, in lanes).
    pub fn evaluate_batch(&self, genomes: &[&[f64]]) -> Vec<Evaluation> {
        let mut out = vec![None; genomes.len()];
        self.evaluate_lanes::<false>(genomes, false, &mut |k, eval, _| out[k] = Some(eval));
        out.into_iter().map(|e| e.expect("every genome evaluated")).collect()
    }

    /// Evaluate every genome of `genomes` and measure its behaviour descriptors (as
    /// [`evaluate_described`](Self::evaluate_described) does, in lanes).
    pub fn evaluate_batch_described(&self, genomes: &[&[f64]]) -> Vec<(Evaluation, [f64; DESCRIPTOR_COUNT])> {
        let mut out = vec![None; genomes.len()];
        self.evaluate_lanes::<false>(genomes, true, &mut |k, eval, progress| {
            let d = progress.descriptors(&eval);
            out[k] = Some((eval, d));
        });
        out.into_iter().map(|e| e.expect("every genome evaluated")).collect()
    }

    /// Run the genomes through two lanes; `done(k, evaluation, progress)` hears each one
    /// as it ends, in any order. `TRAILS`: every evaluation keeps its
    /// [`Trail`](crate::scenario::Trail) (a separate instance, so that the loop without
    /// trails carries none of their code).
    pub(crate) fn evaluate_lanes<const TRAILS: bool>(
        &self,
        genomes: &[&[f64]],
        describe: bool,
        done: &mut dyn FnMut(usize, Evaluation, Progress),
    ) {
        if genomes.is_empty() {
            return; // a search's batch recalled whole: no lanes to set up
        }
        let physics = &self.config.physics;
        let (steps, per_tick) = (physics.steps(), physics.steps_per_tick());
        let world0 = self.initial_world();
        if physics.model == PhysicsModel::Dynamic {
            // The dynamic model's step has no lane form yet: one genome at a time.
            for (k, genome) in genomes.iter().enumerate() {
                let mut progress = Progress::new(self, genome, describe);
                if TRAILS {
                    progress.keep_trail(steps / per_tick.max(1) + 1);
                }
                if !progress.done(self) {
                    progress = self.finish_alone(world0.clone(), progress);
                }
                done(k, progress.finish(self), progress);
            }
            return;
        }
        let mut world = LaneWorld::new(world0);
        let mut targets = [F64x2::ZERO; SLOTS];
        let mut approach = F64x2::ZERO;
        let mut lanes: [Option<Lane>; 2] = [None, None];
        let mut next = 0;
        loop {
            // Fill the empty lanes; a refused genome is over at once.
            for (l, slot) in lanes.iter_mut().enumerate() {
                while slot.is_none() && next < genomes.len() {
                    let mut progress = Progress::new(self, genomes[next], describe);
                    if TRAILS {
                        progress.keep_trail(steps / per_tick.max(1) + 1);
                    }
                    if progress.done(self) {
                        done(next, progress.finish(self), progress);
                    } else {
                        world.load(l, &world0.state);
                        set_controls(&progress, l, &mut targets, &mut approach);
                        *slot = Some(Lane { index: next, progress });
                    }
                    next += 1;
                }
            }
            match (lanes[0].is_some(), lanes[1].is_some()) {
                (true, true) => {}
                (false, false) => return,
                (alone, _) => {
                    // Nothing left for the other lane: this one finishes in a world of its own.
                    let l = if alone { 0 } else { 1 };
                    let Lane { index, progress } = lanes[l].take().expect("the lane in use");
                    let progress = self.finish_alone(world.lane_world(l, world0), progress);
                    done(index, progress.finish(self), progress);
                    continue;
                }
            }
            // Both lanes step until one of them ends.
            let mut ended = [false; 2];
            while !(ended[0] || ended[1]) {
                world.servo(&targets, approach);
                let prev_x = world.state.com.x;
                let faults = world.step();
                for (l, slot) in lanes.iter_mut().enumerate() {
                    let progress = &mut slot.as_mut().expect("both lanes in use").progress;
                    progress.steps_done += 1;
                    if let Some(reason) = faults[l] {
                        progress.invalid = Some(reason);
                        ended[l] = true;
                        continue;
                    }
                    let no_touch = progress.no_touch(self);
                    let view = world.view(l);
                    progress.record(&view, prev_x.lane(l), no_touch);
                    if progress.tick(self, &view, per_tick) {
                        world.open_force_window(l);
                        set_controls(progress, l, &mut targets, &mut approach);
                        if TRAILS {
                            progress.note_tick();
                        }
                    }
                    ended[l] = progress.steps_done >= steps;
                }
            }
            for (l, slot) in lanes.iter_mut().enumerate() {
                if ended[l] {
                    let Lane { index, progress } = slot.take().expect("a lane that ended");
                    done(index, progress.finish(self), progress);
                }
            }
        }
    }
}

impl Scenario {
    /// Simulate `progress` to its end in `world`, a scalar world of its own, noting its
    /// ticks in its trail if it keeps one.
    fn finish_alone(&self, world: World, mut progress: Progress) -> Progress {
        let mut trail = progress.trail.take();
        let mut sim = Simulation::resume(world, progress);
        let note = |_: &World, controller: &Controller, sense: &[f64]| {
            if let Some(t) = trail.as_mut() {
                t.note(sense, controller.active);
            }
        };
        sim.advance(self, usize::MAX, note, |_| {});
        let mut progress = sim.into_progress();
        progress.trail = trail;
        progress
    }
}

/// Lane `l`'s servo targets and approach fraction from its active rule.
fn set_controls(progress: &Progress, l: usize, targets: &mut [F64x2; SLOTS], approach: &mut F64x2) {
    let controller = progress.controller.as_ref().expect("a decoded genome");
    for (t, &v) in targets.iter_mut().zip(controller.active_targets()) {
        t.set_lane(l, v);
    }
    approach.set_lane(l, controller.active_approach());
}
