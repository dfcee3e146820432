//! The strength-limited articulated model (docs/physics.md §11): what a figure can and
//! cannot do with its motors, the energy balance of every step, the motors' bounds and
//! momentum in flight — on random, garbage and evolved controllers, figures and problems.

mod common;

use evomotion_core::figure::{presets, Figure};
use evomotion_core::fitness::problems;
use evomotion_core::physics::{PhysicsModel, PhysicsSettings, World};
use evomotion_core::rng::Rng;
use evomotion_core::scenario::{Config, Scenario};
use evomotion_core::search::{presets as search_presets, run_preset};

fn dynamic(settings: PhysicsSettings) -> PhysicsSettings {
    PhysicsSettings { model: PhysicsModel::Dynamic, ..settings }
}

fn world(figure: &Figure, settings: &PhysicsSettings) -> World {
    let topo = figure.validate().expect("a valid figure");
    World::new(figure, &topo, settings)
}

/// Hold every joint at its starting angle for `seconds`; the lowest the centre of mass
/// gets, relative to where it starts (m).
fn hold_pose(figure: &Figure, settings: &PhysicsSettings, seconds: f64) -> f64 {
    let mut w = world(figure, settings);
    let targets = w.theta().to_vec();
    let approach = evomotion_core::physics::world::approach_fraction(settings.dt, 0.05);
    let y0 = w.state.com.y;
    let mut lowest: f64 = 0.0;
    for _ in 0..(seconds / settings.dt) as usize {
        w.servo(&targets, approach);
        w.step().expect("a held pose stays valid");
        let b = w.motors.balance;
        assert!(b.residual() <= 1e-9, "energy rose {} J beyond the work done", b.residual());
        lowest = lowest.min(w.state.com.y - y0);
    }
    lowest
}

#[test]
fn star_man_stands_with_its_strength_and_sinks_without_it() {
    let figure = presets::star_man();
    let strong = hold_pose(&figure, &dynamic(PhysicsSettings::default()), 2.0);
    assert!(strong > -0.01, "Mr. Star-Man at the default strength sank {strong} m");
    // A twentieth of the default strength cannot hold the splayed legs (they need about a
    // third of it): the figure sinks to the ground.
    let weak = hold_pose(&figure, &dynamic(PhysicsSettings { joint_strength: 0.04, ..Default::default() }), 2.0);
    assert!(weak < -0.1, "Mr. Star-Man at 5% strength held on ({weak} m)");
    // Every preset figure stands at the default strength.
    for figure in [presets::lamp(), presets::biped(), presets::table(), presets::worm()] {
        let low = hold_pose(&figure, &dynamic(PhysicsSettings::default()), 1.0);
        assert!(low > -0.02, "{} sank {low} m", figure.name);
    }
}

#[test]
fn star_man_holds_a_leg_out_level() {
    // Standing on its left leg, the right leg (rod 4) is raised until it is level: the
    // motor holds it there (it needs an eighth of its torque).
    let figure = presets::star_man();
    let settings = dynamic(PhysicsSettings::default());
    let mut w = world(&figure, &settings);
    let mut targets = w.theta().to_vec();
    targets[4] = -95f64.to_radians(); // the right leg's limit nearest level
    let approach = evomotion_core::physics::world::approach_fraction(settings.dt, 0.1);
    for _ in 0..(1.5 / settings.dt) as usize {
        w.servo(&targets, approach);
        w.step().expect("valid");
    }
    assert!((w.theta()[4] - targets[4]).abs() < 0.05, "the leg stands at {} rad", w.theta()[4]);
}

/// Check one step's books and bounds; `what` names the motion.
fn check_step(w: &World, what: &str) {
    let b = w.motors.balance;
    assert!(b.residual() <= 1e-9, "{what}: energy rose {:e} J beyond the work done", b.residual());
    assert!(b.contact_work <= 1e-9, "{what}: the ground did {:e} J of work", b.contact_work);
    assert!(b.limit_work <= 1e-9, "{what}: the limits did {:e} J of work", b.limit_work);
    for r in 0..w.rod_count() {
        let (torque_max, power_max) = w.motor_bounds(r);
        let torque = w.motors.torque[r];
        assert!(torque.abs() <= torque_max * (1.0 + 1e-12), "{what}: rod {r} torque {torque} > {torque_max}");
        let power = torque * w.rates()[r];
        assert!(power <= power_max * (1.0 + 1e-9) + 1e-12, "{what}: rod {r} power {power} W > {power_max}");
    }
}

#[test]
fn every_step_balances_its_energy_and_keeps_the_motors_bounds() {
    let mut rng = Rng::new(41);
    let mut figures: Vec<Figure> = vec![presets::star_man(), presets::biped(), presets::worm(), presets::lamp()];
    figures.extend((0..6).map(|k| common::random_figure(&mut rng, &format!("random {k}"))));
    for (f, figure) in figures.iter().enumerate() {
        for (name, _, fitness) in problems::all() {
            let physics = dynamic(PhysicsSettings { duration: 1.5, ..Default::default() });
            let config = Config { figure: figure.clone(), physics, fitness };
            let scenario = Scenario::new(config).expect("a valid configuration");
            for g in 0..3u64 {
                let mut genome = scenario.random_genome(1000 * f as u64 + g);
                if g == 2 {
                    // Garbage: huge and tiny genes.
                    for (k, x) in genome.iter_mut().enumerate() {
                        *x *= if k % 3 == 0 { 1e6 } else { 1e-6 };
                    }
                }
                let what = format!("{} / {name} / genome {g}", figure.name);
                scenario.evaluate_observed(&genome, |w| check_step(w, &what));
            }
        }
    }
}

#[test]
fn flight_keeps_momentum_and_angular_momentum_bit_for_bit() {
    for figure in [presets::star_man(), presets::biped(), presets::worm()] {
        let settings = dynamic(PhysicsSettings::default());
        let mut w = world(&figure, &settings);
        w.translate(evomotion_core::math::Vec2::new(0.0, 40.0));
        w.set_motion(evomotion_core::math::Vec2::new(1.5, 3.0), 0.7);
        let mut rng = Rng::new(5);
        let approach = evomotion_core::physics::world::approach_fraction(settings.dt, 0.03);
        let mut targets = w.theta().to_vec();
        for step in 0..1000 {
            if step % 40 == 0 {
                for (r, t) in targets.iter_mut().enumerate() {
                    let (lo, hi) = w.limits()[r];
                    *t = rng.range(lo.min(hi), hi.max(lo));
                }
            }
            let (vx, vy, l) = (w.state.vel.x, w.state.vel.y, w.state.ang_mom);
            w.servo(&targets, approach);
            w.step().expect("flight stays valid");
            assert!(!w.touching());
            assert_eq!(w.state.vel.x.to_bits(), vx.to_bits(), "{}", figure.name);
            assert_eq!(w.state.vel.y.to_bits(), (vy - settings.gravity * settings.dt).to_bits(), "{}", figure.name);
            assert_eq!(w.state.ang_mom.to_bits(), l.to_bits(), "{}", figure.name);
            check_step(&w, &figure.name);
        }
    }
}

#[test]
fn evolved_motions_balance_every_joule() {
    for problem in ["jump", "walk"] {
        let fitness = problems::all().into_iter().find(|p| p.0 == problem).expect("a problem").2;
        let config = Config {
            figure: presets::star_man(),
            physics: dynamic(PhysicsSettings { duration: 2.0, ..Default::default() }),
            fitness,
        };
        let scenario = Scenario::new(config).expect("valid");
        let spec = search_presets::preset("SPHC-1").expect("a preset");
        let run = run_preset(&spec, scenario.ops(), &mut |g| scenario.evaluate(g).fitness, 600, 7).expect("runs");
        let what = format!("SPHC-1 {problem}");
        let mut peak_torque: f64 = 0.0;
        let e = scenario.evaluate_observed(&run.best_genome, |w| {
            check_step(w, &what);
            peak_torque = peak_torque.max(w.motors.balance.peak_torque);
        });
        assert!(e.invalid.is_none());
        assert_eq!(e.fitness.to_bits(), run.best_fitness.to_bits());
        assert!(peak_torque > 0.0);
        // The audit counts every step and bounds every take-off by the figure's strength.
        let stats = evomotion_core::audit::motion_stats(&scenario, &run.best_genome);
        assert!(stats.energy_residual <= 1e-9 && stats.contact_work <= 1e-9, "{what}: {stats:?}");
        assert!(stats.strength_ratio <= 1.0 + 1e-9, "{what}: take-off {} × the strength bound", stats.strength_ratio);
        assert!(stats.motor_work != 0.0 && stats.window_force > 0.0 && stats.step_force >= stats.window_force);
    }
}

#[test]
fn batches_and_single_evaluations_agree_bit_for_bit() {
    let config = Config {
        figure: presets::star_man(),
        physics: dynamic(PhysicsSettings { duration: 1.0, ..Default::default() }),
        fitness: problems::walk(),
    };
    let scenario = Scenario::new(config).expect("valid");
    let genomes: Vec<Vec<f64>> = (0..5).map(|s| scenario.random_genome(s)).collect();
    let rows: Vec<&[f64]> = genomes.iter().map(Vec::as_slice).collect();
    for (g, e) in genomes.iter().zip(scenario.evaluate_batch(&rows)) {
        assert_eq!(scenario.evaluate(g).fitness.to_bits(), e.fitness.to_bits());
    }
}

#[test]
fn open_loop_replay_of_a_motions_rules_is_the_motion() {
    // Given the rules its controller chose at every tick, at the same step, a motion is
    // replayed bit for bit (the convergence study's open loop differs only in the step).
    for model in [PhysicsModel::Kinematic, PhysicsModel::Dynamic] {
        let config = Config {
            figure: presets::star_man(),
            physics: PhysicsSettings { model, duration: 1.5, ..Default::default() },
            fitness: problems::walk(),
        };
        let scenario = Scenario::new(config).expect("valid");
        for seed in 0..4 {
            let genome = scenario.random_genome(seed);
            let mut rules = Vec::new();
            let mut sim = scenario.start(&genome, |_, c, _| rules.push(c.active));
            sim.advance(&scenario, usize::MAX, |_, c, _| rules.push(c.active), |_| {});
            let closed = sim.finish(&scenario);
            let mut open = scenario.start(&genome, |_, _, _| {});
            open.advance_open_loop(&scenario, &rules, |_| {});
            assert_eq!(open.finish(&scenario).fitness.to_bits(), closed.fitness.to_bits(), "{model:?} seed {seed}");
        }
    }
}

/// The best controllers of the two-part convergence study on this model
/// (`tests/golden/evolved-dynamic.json`: five presets × jump, walk and leap × two seeds,
/// 4,000 evaluations each; regenerate with `cargo run --release --example step_study --
/// 4000 dynamic 10 2 2.5 ../tests/golden/evolved-dynamic.json`), audited step by step.
#[test]
fn evolved_controllers_of_the_study_keep_the_books_and_the_bounds() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden/evolved-dynamic.json");
    let fixture: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("tests/golden/evolved-dynamic.json"))
            .expect("json");
    let controllers = fixture["controllers"].as_array().expect("controllers");
    assert!(controllers.len() >= 30, "five presets × three problems × two seeds");
    for c in controllers {
        let problem = c["problem"].as_str().expect("a problem");
        let fitness = problems::all().into_iter().find(|p| p.0 == problem).expect("a known problem").2;
        let physics = dynamic(PhysicsSettings { dt: fixture["dt"].as_f64().expect("dt"), ..Default::default() });
        let scenario = Scenario::new(Config { figure: presets::star_man(), physics, fitness }).expect("valid");
        let genome: Vec<f64> =
            c["genome"].as_array().expect("a genome").iter().map(|g| g.as_f64().expect("a gene")).collect();
        let what = format!("{problem} {} seed {}", c["preset"], c["seed"]);
        let e = scenario.evaluate_observed(&genome, |w| check_step(w, &what));
        assert_eq!(e.fitness, c["fitness"].as_f64().expect("a fitness"), "{what}: the recorded fitness");
        let stats = evomotion_core::audit::motion_stats(&scenario, &genome);
        assert!(stats.energy_residual <= 1e-9 && stats.contact_work <= 1e-9, "{what}: {stats:?}");
        assert!(stats.strength_ratio <= 1.0 + 1e-9, "{what}: take-off {} × the strength bound", stats.strength_ratio);
        assert!(stats.window_force <= 20.0, "{what}: {} body weights over 20 ms", stats.window_force);
    }
}
