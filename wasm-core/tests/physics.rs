//! Physics invariants that fail if the model is wrong (SPEC §2).

use evomotion_core::figure::presets;
use evomotion_core::math::Vec2;
use evomotion_core::physics::{PhysicsSettings, World};
use evomotion_core::scenario::{Config, Scenario};

fn world(settings: PhysicsSettings) -> World {
    let f = presets::star_man();
    let t = f.validate().unwrap();
    World::new(&f, &t, &settings)
}

/// Joint rates that swing every limb back and forth, rad/s.
fn wiggle(w: &World, t: f64) -> Vec<f64> {
    (0..w.rod_count()).map(|r| 6.0 * libm::sin(3.0 * t + r as f64)).collect()
}

/// Angular momentum about the centre of mass from finite differences of the node
/// positions at three instants: independent of the model's own inertia bookkeeping.
fn angular_momentum_fd(f: &evomotion_core::figure::Figure, before: &[Vec2], after: &[Vec2], now: &[Vec2], dt: f64) -> f64 {
    let mass: f64 = f.rods.iter().map(|r| r.mass).sum();
    let centre = |p: &[Vec2]| {
        let mut c = Vec2::ZERO;
        for r in &f.rods {
            c += (p[r.a] + p[r.b]) * (0.5 * r.mass / mass);
        }
        c
    };
    let (c0, c1, c) = (centre(before), centre(after), centre(now));
    let vc = (c1 - c0) * (0.5 / dt);
    let mut l = 0.0;
    for r in &f.rods {
        let mid = (now[r.a] + now[r.b]) * 0.5 - c;
        let v = ((after[r.a] + after[r.b]) * 0.5 - (before[r.a] + before[r.b]) * 0.5) * (0.5 / dt) - vc;
        let ang = |p: &[Vec2]| libm::atan2(p[r.b].y - p[r.a].y, p[r.b].x - p[r.a].x);
        let mut da = ang(after) - ang(before);
        if da > core::f64::consts::PI {
            da -= core::f64::consts::TAU;
        }
        if da < -core::f64::consts::PI {
            da += core::f64::consts::TAU;
        }
        l += r.mass * mid.cross(v) + r.mass * r.length * r.length / 12.0 * da / (2.0 * dt);
    }
    l
}

fn nodes(w: &World) -> Vec<Vec2> {
    let mut w = w.clone();
    w.refresh();
    (0..w.node_count()).map(|i| w.node(i)).collect()
}

#[test]
fn flight_conserves_momentum_while_the_joints_move() {
    let settings = PhysicsSettings::default();
    let dt = settings.dt;
    let mut w = world(settings);
    w.translate(Vec2::new(0.0, 50.0));
    w.set_motion(Vec2::new(1.5, 20.0), 3.0);
    let (vx, l0) = (w.vel.x, w.ang_mom);
    let f = presets::star_man();
    let mut history = vec![nodes(&w)];
    let mut phis = vec![w.phi];
    for step in 0..1000 {
        let rates = wiggle(&w, step as f64 * dt);
        w.set_rates(&rates);
        w.step().unwrap();
        assert_eq!(w.vel.x, vx, "horizontal momentum is conserved exactly");
        assert_eq!(w.ang_mom, l0, "angular momentum is conserved exactly");
        history.push(nodes(&w));
        phis.push(w.phi);
    }
    // The reference rod's spin varies as the shape changes (the joints really move) ...
    let spins: Vec<f64> = phis.windows(2).map(|p| (p[1] - p[0]) / dt).collect();
    let (lo, hi) = spins.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| (a.min(s), b.max(s)));
    assert!(hi - lo > 1.0, "spin range {lo}..{hi}");
    // ... and the true angular momentum of the moving rods stays at L₀.
    for k in (10..990).step_by(37) {
        // The positions step with the velocities of the step that led there: difference
        // across k−1 → k+1 is centred on k up to O(dt²).
        let l = angular_momentum_fd(&f, &history[k - 1], &history[k + 1], &history[k], dt);
        assert!((l - l0).abs() < 0.02 * l0.abs().max(1.0), "step {k}: L from motion {l}, state {l0}");
    }
}

#[test]
fn free_flight_follows_the_parabola() {
    let settings = PhysicsSettings::default();
    let (dt, g) = (settings.dt, settings.gravity);
    let mut w = world(settings);
    w.translate(Vec2::new(0.0, 200.0));
    let (v0, p0) = (Vec2::new(2.0, 12.0), w.com);
    w.set_motion(v0, 0.0);
    let steps = 1000;
    for step in 0..steps {
        w.set_rates(&wiggle(&w, step as f64 * dt));
        w.step().unwrap();
    }
    let t = steps as f64 * dt;
    let analytic = p0 + v0 * t + Vec2::new(0.0, -0.5 * g * t * t);
    // Semi-implicit Euler lags the parabola by g·dt·t/2 at most.
    assert!((w.com.x - analytic.x).abs() < 1e-9, "x {} vs {}", w.com.x, analytic.x);
    assert!((w.com.y - analytic.y).abs() < 0.5 * g * dt * t + 1e-9, "y {} vs {}", w.com.y, analytic.y);
    assert!((w.vel.y - (v0.y - g * t)).abs() < 1e-9);
}

#[test]
fn a_dropped_passive_figure_comes_to_rest_and_never_gains_energy() {
    for dt in [0.0005, 0.002, 0.005] {
        let settings = PhysicsSettings { dt, ..Default::default() };
        let mut w = world(settings);
        w.translate(Vec2::new(0.0, 0.5));
        w.set_motion(Vec2::new(0.3, 0.0), 0.4);
        w.hold();
        w.refresh();
        let mut energy = w.energy();
        let mut deepest: f64 = 0.0;
        for step in 0..(4.0 / dt) as usize {
            w.step().unwrap();
            w.refresh();
            let e = w.energy();
            // Never above any earlier energy (a rounding-sized margin only).
            assert!(e <= energy + 1e-9 * energy.abs(), "dt {dt} step {step}: energy rose {energy} → {e}");
            energy = energy.min(e);
            for i in 0..w.node_count() {
                deepest = deepest.min(w.node(i).y);
            }
        }
        assert!(w.vel.length() < 1e-3 && w.omega.abs() < 1e-3, "dt {dt}: still moving {:?} {}", w.vel, w.omega);
        // At rest the feet carry the weight: depth m g / (k · feet) ≈ 1.2 mm.
        let rest_depth = -(0..w.node_count()).map(|i| w.node(i).y).fold(f64::INFINITY, f64::min);
        assert!(rest_depth > 0.0 && rest_depth < 0.003, "dt {dt}: rest depth {rest_depth}");
        assert!(deepest > -0.05, "dt {dt}: landing penetration {deepest}");
        let weight: f64 = w.normal().iter().sum();
        assert!((weight - w.mass * 9.81).abs() < 0.01 * w.mass * 9.81, "feet carry {weight} N");
    }
}

#[test]
fn friction_decelerates_a_sliding_figure_at_mu_g() {
    // Mr. Star-Man slides upright at low μ; at μ = 1 friction would tip him over (μ > half
    // stance / height), so the worm, lying flat, slides there.
    for (figure, mu) in [(presets::star_man(), 0.3), (presets::worm(), 0.3), (presets::worm(), 1.0)] {
        let settings = PhysicsSettings { friction: mu, ..Default::default() };
        let dt = settings.dt;
        let topo = figure.validate().unwrap();
        let mut w = World::new(&figure, &topo, &settings);
        w.hold();
        // Settle on the ground first.
        for _ in 0..500 {
            w.step().unwrap();
        }
        w.set_motion(Vec2::new(1.5, w.vel.y), w.ang_mom);
        for _ in 0..10 {
            w.step().unwrap();
        }
        let (v1, t1) = (w.vel.x, w.time);
        while w.vel.x > 0.3 {
            w.step().unwrap();
        }
        let decel = (v1 - w.vel.x) / (w.time - t1);
        assert!(
            (decel - mu * 9.81).abs() < 0.05 * mu * 9.81,
            "{} μ {mu}: deceleration {decel} m/s², expected {}",
            figure.name,
            mu * 9.81
        );
        assert!(w.time - t1 > 10.0 * dt);
    }
}

#[test]
fn joint_speed_cap_and_limits_hold() {
    let settings = PhysicsSettings::default();
    let (dt, cap) = (settings.dt, settings.omega_max);
    let mut w = world(settings);
    let limits = w.limits().to_vec();
    // Targets far outside the limits and a tiny τ ask for huge speeds.
    for step in 0..3000 {
        let sign = if (step / 300) % 2 == 0 { 1.0 } else { -1.0 };
        let targets: Vec<f64> = (0..w.rod_count()).map(|_| sign * 100.0).collect();
        w.servo(&targets, 1.0);
        for (r, &rate) in w.rates().iter().enumerate() {
            assert!(rate.abs() <= cap * (1.0 + 1e-12), "rod {r} rate {rate}");
        }
        let _ = w.step();
        for (r, &th) in w.theta().iter().enumerate().skip(1) {
            assert!(th >= limits[r].0 && th <= limits[r].1, "rod {r} angle {th} outside {:?}", limits[r]);
        }
    }
    // And the joints really reach both limits.
    assert!(w.theta().iter().skip(1).enumerate().all(|(i, &th)| th == limits[i + 1].0 || th == limits[i + 1].1));
    let _ = dt;
}

#[test]
fn sense_vector_is_normalised_and_rule_one_starts() {
    let s = Scenario::new(Config::default_problem()).unwrap();
    let g = s.random_genome(5);
    let (eval, frames) = s.trace(&g);
    assert!(eval.invalid.is_none());
    assert_eq!(frames[0].rule, 0, "rule 1 is active at t = 0");
    assert_eq!(frames.len(), 501, "t = 0 plus one frame per 10 ms tick over 5 s");
    for f in &frames {
        assert_eq!(f.sense.len(), 12);
        assert!(f.sense.iter().all(|&x| (0.0..=1.0).contains(&x)), "{:?}", f.sense);
    }
    // Standing at rest: both feet carry about half the weight → sense ≈ 0.25 each.
    let feet = &frames[50].sense[4 + 4..4 + 6];
    assert!(feet.iter().all(|&x| x > 0.1 && x < 0.6), "{feet:?}");
}
