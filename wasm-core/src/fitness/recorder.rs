//! Quantities of the motion that fitness terms are computed from, gathered every step.

use crate::physics::{World, WorldView};

/// Running statistics of one simulated motion. The evaluation loop skips what no term of
/// its fitness reads (effort, no-touch time, airtime and leap), so those fields stay 0 there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recorder {
    /// Highest centre-of-mass height, m.
    pub max_height: f64,
    /// Initial centre-of-mass x, m.
    pub start_x: f64,
    /// Final centre-of-mass x, m.
    pub final_x: f64,
    /// Highest height of the lowest node, m.
    pub max_clearance: f64,
    /// Seconds with no node below the ground.
    pub airtime: f64,
    /// Horizontal centre-of-mass distance covered while airborne, m.
    pub leap: f64,
    /// Initial reference rod angle, rad.
    pub start_phi: f64,
    /// Final reference rod angle, rad (unwrapped).
    pub final_phi: f64,
    /// Σ |Δx| of the centre of mass, m.
    pub path_x: f64,
    /// ∫ Σ |θ̇| dt, rad.
    pub effort: f64,
    /// Seconds must-not-touch nodes spend on the ground (summed over nodes).
    pub no_touch_time: f64,
    /// Simulated seconds.
    pub duration: f64,
    /// Touch-downs: landings after at least [`MIN_FLIGHT`] in the air (counted only when
    /// airborne steps are gathered).
    pub touchdowns: u32,
    /// Seconds the figure has been in the air without a break, up to the last step.
    pub flight: f64,
}

/// Shortest flight whose landing counts as a touch-down, s: a contact that lets go for a
/// step or two (a foot rocking on its edge) is not a landing. Usually 0.02.
pub const MIN_FLIGHT: f64 = 0.02;

impl Recorder {
    /// Start recording at the world's initial state.
    pub fn new(world: &World) -> Recorder {
        let lowest = (0..world.node_count()).map(|i| world.node(i).y).fold(f64::INFINITY, f64::min);
        Recorder {
            max_height: world.state.com.y,
            start_x: world.state.com.x,
            final_x: world.state.com.x,
            max_clearance: lowest,
            start_phi: world.state.phi,
            final_phi: world.state.phi,
            ..Default::default()
        }
    }

    /// Record one step that moved the centre of mass from `prev_x` (m). `lowest` is the
    /// height of the lowest node (m), `airborne` true when no node touched the ground,
    /// `rate_sum` = Σ |θ̇| over the joints (rad/s). A caller whose fitness lacks the terms
    /// that need them may pass 0, false and an empty `no_touch`.
    #[inline(always)]
    pub fn record(
        &mut self,
        world: &impl WorldView,
        prev_x: f64,
        lowest: f64,
        airborne: bool,
        rate_sum: f64,
        no_touch: &[usize],
    ) {
        let dt = world.dt();
        let com = world.com();
        let dx = com.x - prev_x;
        if com.y > self.max_height {
            self.max_height = com.y;
        }
        if lowest > self.max_clearance {
            self.max_clearance = lowest;
        }
        if airborne {
            self.airtime += dt;
            self.leap += dx.abs();
            self.flight += dt;
        } else {
            if self.flight >= MIN_FLIGHT {
                self.touchdowns += 1;
            }
            self.flight = 0.0;
        }
        self.path_x += dx.abs();
        self.effort += rate_sum * dt;
        for &k in no_touch {
            if world.normal_impulse(k) > 0.0 {
                self.no_touch_time += dt;
            }
        }
        self.final_x = com.x;
        self.final_phi = world.phi();
        self.duration += dt;
    }
}
