//! Physics invariants that fail if the model is wrong (MODEL.md §2).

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
fn angular_momentum_fd(
    f: &evomotion_core::figure::Figure,
    before: &[Vec2],
    after: &[Vec2],
    now: &[Vec2],
    dt: f64,
) -> f64 {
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
    let (vx, l0) = (w.state.vel.x, w.state.ang_mom);
    let f = presets::star_man();
    let mut history = vec![nodes(&w)];
    let mut phis = vec![w.state.phi];
    for step in 0..1000 {
        let rates = wiggle(&w, step as f64 * dt);
        w.set_rates(&rates);
        w.step().unwrap();
        assert_eq!(w.state.vel.x, vx, "horizontal momentum is conserved exactly");
        assert_eq!(w.state.ang_mom, l0, "angular momentum is conserved exactly");
        history.push(nodes(&w));
        phis.push(w.state.phi);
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
    let (v0, p0) = (Vec2::new(2.0, 12.0), w.state.com);
    w.set_motion(v0, 0.0);
    let steps = 1000;
    for step in 0..steps {
        w.set_rates(&wiggle(&w, step as f64 * dt));
        w.step().unwrap();
    }
    let t = steps as f64 * dt;
    let analytic = p0 + v0 * t + Vec2::new(0.0, -0.5 * g * t * t);
    // Semi-implicit Euler lags the parabola by g·dt·t/2 at most.
    assert!((w.state.com.x - analytic.x).abs() < 1e-9, "x {} vs {}", w.state.com.x, analytic.x);
    assert!((w.state.com.y - analytic.y).abs() < 0.5 * g * dt * t + 1e-9, "y {} vs {}", w.state.com.y, analytic.y);
    assert!((w.state.vel.y - (v0.y - g * t)).abs() < 1e-9);
}

fn lowest(w: &World) -> f64 {
    (0..w.node_count()).map(|i| w.node(i).y).fold(f64::INFINITY, f64::min)
}

#[test]
fn a_passive_drop_does_not_bounce_and_never_gains_energy() {
    // Every preset, dropped from 1 m with some drift and spin, at several steps.
    for dt in [0.005, 0.0025, 0.001] {
        for (id, figure) in presets::all() {
            let settings = PhysicsSettings { dt, ..Default::default() };
            let topo = figure.validate().unwrap();
            let mut w = World::new(&figure, &topo, &settings);
            w.translate(Vec2::new(0.0, 1.0));
            w.set_motion(Vec2::new(0.3, 0.0), 0.2);
            w.hold();
            w.refresh();
            let mut energy = w.energy();
            let (mut landed, mut rebound, mut deepest) = (false, 0.0f64, 0.0f64);
            for step in 0..(4.0 / dt) as usize {
                w.step().unwrap();
                w.refresh();
                let e = w.energy();
                // Never above any earlier energy, but for what lifting the figure by a
                // micrometre costs: the split-impulse correction of the curvature of a step.
                let margin = 1e-6 * w.body.mass * 9.81 + 1e-12 * energy.abs();
                assert!(e <= energy + margin, "{id} dt {dt} step {step}: energy rose {energy} → {e}");
                energy = energy.min(e);
                landed |= w.touching();
                let low = lowest(&w);
                if landed {
                    rebound = rebound.max(low);
                }
                deepest = deepest.min(low);
            }
            assert!(landed, "{id} dt {dt}: never landed");
            assert!(rebound < 1e-3, "{id} dt {dt}: rebounded {rebound} m after touching down");
            assert!(deepest > -1e-4, "{id} dt {dt}: sank {deepest} m into the ground");
            assert!(
                w.state.vel.length() < 1e-6 && w.scratch.omega.abs() < 1e-6,
                "{id} dt {dt}: still moving {:?} {}",
                w.state.vel,
                w.scratch.omega
            );
            assert!(
                (w.ground_force() - w.body.mass * 9.81).abs() < 1e-4 * w.body.mass * 9.81,
                "{id}: the ground carries {} N",
                w.ground_force()
            );
        }
    }
}

#[test]
fn a_resting_figure_neither_sinks_nor_creeps() {
    for (id, figure) in presets::all() {
        let settings = PhysicsSettings::default();
        let topo = figure.validate().unwrap();
        let mut w = World::new(&figure, &topo, &settings);
        w.hold();
        let x0 = w.state.com.x;
        for _ in 0..(20.0 / settings.dt) as usize {
            w.step().unwrap();
        }
        w.refresh();
        assert!(lowest(&w) > -1e-6, "{id}: sank to {}", lowest(&w));
        assert!((w.state.com.x - x0).abs() < 1e-6, "{id}: crept {} m in 20 s", w.state.com.x - x0);
        assert!(w.state.vel.length() < 1e-6, "{id}: moving at {:?}", w.state.vel);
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
        w.set_motion(Vec2::new(1.5, w.state.vel.y), w.state.ang_mom);
        for _ in 0..10 {
            w.step().unwrap();
        }
        let (v1, t1) = (w.state.vel.x, w.state.time);
        while w.state.vel.x > 0.3 {
            w.step().unwrap();
        }
        let decel = (v1 - w.state.vel.x) / (w.state.time - t1);
        assert!(
            (decel - mu * 9.81).abs() < 0.05 * mu * 9.81,
            "{} μ {mu}: deceleration {decel} m/s², expected {}",
            figure.name,
            mu * 9.81
        );
        assert!(w.state.time - t1 > 10.0 * dt);
    }
}

#[test]
fn joint_speed_cap_and_limits_hold() {
    let settings = PhysicsSettings::default();
    let (dt, cap, alpha) = (settings.dt, settings.omega_max, settings.alpha_max);
    let mut w = world(settings);
    let limits = w.limits().to_vec();
    // Targets far outside the limits and a tiny τ ask for huge speeds.
    for step in 0..3000 {
        let sign = if (step / 300) % 2 == 0 { 1.0 } else { -1.0 };
        let targets: Vec<f64> = (0..w.rod_count()).map(|_| sign * 100.0).collect();
        let before = w.rates().to_vec();
        w.servo(&targets, 1.0);
        for (r, &rate) in w.rates().iter().enumerate() {
            assert!(rate.abs() <= cap * (1.0 + 1e-12), "rod {r} rate {rate}");
            // The rate changes by at most α_max·dt; the step that lands a braking joint on
            // its limit by at most twice that.
            let lands = [limits[r].0, limits[r].1].contains(&(w.theta()[r] + rate * dt));
            let change = (rate - before[r]).abs();
            let allowed = if lands { 2.0 } else { 1.0 } * alpha * dt * (1.0 + 1e-9);
            assert!(change <= allowed, "rod {r}: rate {} → {rate}", before[r]);
        }
        let _ = w.step();
        for (r, &th) in w.theta().iter().enumerate().skip(1) {
            assert!(th >= limits[r].0 && th <= limits[r].1, "rod {r} angle {th} outside {:?}", limits[r]);
        }
    }
    // And the joints really reach both limits.
    assert!(w.theta().iter().skip(1).enumerate().all(|(i, &th)| th == limits[i + 1].0 || th == limits[i + 1].1));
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

/// Net rotation of the reference rod (rad) after `cycles` closed shape cycles in flight
/// with zero angular momentum: each joint follows θ₀ + A sin(2πt/T + phase), the rates of
/// each step taking it exactly to the path's next point.
fn rotation_of_a_shape_cycle(figure: &evomotion_core::figure::Figure, dt: f64, period: f64, cycles: usize) -> f64 {
    let settings = PhysicsSettings { dt, gravity: 0.0, ..Default::default() };
    let topo = figure.validate().unwrap();
    let mut w = World::new(figure, &topo, &settings);
    w.translate(Vec2::new(0.0, 100.0));
    let start = w.theta().to_vec();
    let limits = w.limits().to_vec();
    let path = |r: usize, t: f64| {
        if r == figure.reference {
            return 0.0;
        }
        // A swing of 60% of the room to the nearer limit, each joint a quarter period later.
        let room = (start[r] - limits[r].0).min(limits[r].1 - start[r]);
        start[r] + 0.6 * room * libm::sin(core::f64::consts::TAU * t / period + r as f64 * 1.57)
            - 0.6 * room * libm::sin(r as f64 * 1.57)
    };
    let steps = libm::round(cycles as f64 * period / dt) as usize;
    let phi0 = w.state.phi;
    for k in 0..steps {
        let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
        let rates: Vec<f64> = (0..w.rod_count()).map(|r| (path(r, t1) - path(r, t0)) / dt).collect();
        w.set_rates(&rates);
        w.step().unwrap();
    }
    w.state.phi - phi0
}

#[test]
fn flight_reorientation_is_second_order() {
    // A closed cycle of the shape turns a floating figure by a net angle (the falling-cat
    // effect); at the default step it matches a 100× finer step to 1%.
    let dt = PhysicsSettings::default().dt;
    for (figure, period) in [(presets::lamp(), 0.4), (presets::biped(), 0.6)] {
        let fine = rotation_of_a_shape_cycle(&figure, dt / 100.0, period, 3);
        assert!(fine.abs() > 0.05, "{}: the cycle turns the figure by only {fine} rad", figure.name);
        for step in [dt, 2.0 * dt] {
            let coarse = rotation_of_a_shape_cycle(&figure, step, period, 3);
            let error = (coarse - fine).abs() / fine.abs();
            assert!(
                error < 0.01,
                "{} dt {step}: turned {coarse} rad, fine step {fine} rad ({:.2}%)",
                figure.name,
                100.0 * error
            );
        }
    }
}

/// `figure` with every rod's length and mass set by `size(rod)`.
fn resized(
    mut figure: evomotion_core::figure::Figure,
    size: impl Fn(usize) -> (f64, f64),
) -> evomotion_core::figure::Figure {
    for (i, r) in figure.rods.iter_mut().enumerate() {
        (r.length, r.mass) = size(i);
    }
    figure
}

#[test]
fn every_accepted_figure_stands_still_validly_with_its_joints_held() {
    use evomotion_core::figure::{ROD_LENGTH, ROD_MASS};
    let (short, long) = ROD_LENGTH;
    let (light, heavy) = ROD_MASS;
    let corners = [
        ("short and light", resized(presets::star_man(), |_| (short, light))),
        ("short and heavy", resized(presets::star_man(), |_| (short, heavy))),
        ("long and light", resized(presets::star_man(), |_| (long, light))),
        ("long and heavy", resized(presets::star_man(), |_| (long, heavy))),
        ("heavy head on light limbs", resized(presets::star_man(), |i| (0.6, if i == 0 { heavy } else { light }))),
        ("long head on short limbs", resized(presets::star_man(), |i| (if i == 0 { long } else { short }, 1.0))),
        ("long heavy biped", resized(presets::biped(), |_| (long, heavy))),
        ("short light worm", resized(presets::worm(), |_| (short, light))),
    ];
    for (what, figure) in corners {
        figure.validate().unwrap_or_else(|e| panic!("{what}: {e:?}"));
        // A controller whose every rule holds the initial pose.
        let fitness = evomotion_core::fitness::problems::jump();
        let s = Scenario::new(Config { figure: figure.clone(), physics: PhysicsSettings::default(), fitness }).unwrap();
        let l = &s.layout;
        let mut g = vec![0.0; l.len()];
        for rule in 0..l.rules {
            for k in 0..l.senses {
                (g[l.lo(rule, k)], g[l.hi(rule, k)]) = (-0.1, 1.1);
            }
            for (j, &rod) in s.topology.joints.iter().enumerate() {
                g[l.target_offset(rule, j)] = figure.rods[rod].angle;
            }
            g[l.tau_offset(rule)] = 0.1;
        }
        let e = s.evaluate(&g);
        assert!(e.invalid.is_none(), "{what}: {:?}", e.invalid);
        let mut w = s.initial_world().clone();
        w.hold();
        let (x0, extent) = (w.state.com.x, w.extent());
        for _ in 0..2000 {
            w.step().unwrap_or_else(|e| panic!("{what}: {e:?}"));
        }
        w.refresh();
        assert!(lowest(&w) > -1e-6 * extent, "{what}: sank to {}", lowest(&w));
        assert!((w.state.com.x - x0).abs() < 1e-6 * extent, "{what}: crept {}", w.state.com.x - x0);
    }
    // Outside the range, validation says why.
    for (figure, word) in [
        (resized(presets::star_man(), |_| (0.5 * short, 1.0)), "m long"),
        (resized(presets::star_man(), |_| (0.6, 2.0 * heavy)), "kg"),
    ] {
        let e = figure.validate().unwrap_err();
        assert!(e[0].message.contains(word), "{}", e[0].message);
    }
}
