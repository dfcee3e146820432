//! Nothing accepted that then cannot run: the heaviest configurations that validation
//! accepts (most steps, most control ticks, most rods, longest motion) evaluate, trace
//! and search; one control tick more is refused with the reason and the limit.

use evomotion_core::experiment::Run;
use evomotion_core::figure::{Figure, Rod, MAX_RODS};
use evomotion_core::scenario::{control_ticks, Config, ConfigError, Scenario, MAX_TICKS, TRACE_HEADER};

/// Mr. Star-Man jump with `dt`, `duration` and `control_interval`.
fn star(dt: f64, duration: f64, control_interval: f64) -> Config {
    let mut c = Config::default_problem();
    c.physics.dt = dt;
    c.physics.duration = duration;
    c.physics.control_interval = control_interval;
    c
}

/// A star of `MAX_RODS` rods from node 0, on Mr. Star-Man's physics and fitness.
fn sixteen_rods(dt: f64, duration: f64, control_interval: f64) -> Config {
    let mut c = star(dt, duration, control_interval);
    let base = c.figure.rods.clone();
    let mut rods: Vec<Rod> = base.clone();
    for k in base.len()..MAX_RODS {
        rods.push(Rod {
            a: 0,
            b: k + 1,
            angle: 0.4 + 0.15 * (k - base.len()) as f64,
            length: 0.3,
            min: -3.1,
            max: 3.1,
            ..base[1]
        });
    }
    c.figure = Figure { rods, ..c.figure.clone() };
    c
}

#[test]
fn ten_million_steps_controlled_every_step_is_refused_with_the_reason_and_the_limit() {
    let err = Scenario::new(star(1.2e-5, 120.0, 1.2e-5)).unwrap_err();
    let ConfigError::Physics(m) = &err else { panic!("{err}") };
    assert!(m.contains("10,000,000 control ticks"), "{m}");
    assert!(m.contains("at most 100,000"), "{m}");
    assert!(m.contains("control interval to at least 0.0012 s"), "{m}");
    assert!(m.contains("duration to at most 1.2 s"), "{m}");
}

#[test]
fn one_tick_over_the_limit_is_refused_and_the_limit_itself_accepted() {
    let dt = 1e-4;
    let at = star(dt, MAX_TICKS as f64 * dt, dt);
    assert_eq!(control_ticks(&at.physics), MAX_TICKS);
    assert!(Scenario::new(at).is_ok());
    let over = star(dt, (MAX_TICKS + 1) as f64 * dt, dt);
    assert!(Scenario::new(over).is_err());
}

/// Evaluates, traces and searches (a few evaluations, recall on) `config`.
fn runs(config: Config) {
    let scenario = Scenario::new(config.clone()).expect("accepted");
    let genome = scenario.random_genome(5);
    let eval = scenario.evaluate(&genome);
    let flat = scenario.trace_flat(&genome);
    assert_eq!(flat[6].to_bits(), eval.fitness.to_bits(), "the trace scores the evaluation's fitness");
    let frames = flat[2] as usize;
    assert!(frames <= MAX_TICKS + 1);
    assert_eq!(flat.len(), TRACE_HEADER + eval.terms.len() + frames * flat[3] as usize);
    let spec = serde_json::json!({ "config": config, "algorithm": { "preset": "GGA-1" }, "budget": 12, "seed": 1 });
    let mut run = Run::from_json(&spec.to_string()).expect("a run");
    while !run.driver().is_done() {
        run.step(12);
    }
    assert_eq!(run.driver().evaluations(), 12);
}

#[test]
fn the_heaviest_accepted_configurations_evaluate_trace_and_search() {
    // Most control ticks, at the finest step.
    runs(star(1e-5, MAX_TICKS as f64 * 1e-5, 1e-5));
    // Most rods at the most control ticks.
    runs(sixteen_rods(1e-5, MAX_TICKS as f64 * 1e-5, 1e-5));
}

#[test]
#[ignore = "10 million steps: seconds natively, run with --ignored"]
fn the_most_steps_and_the_longest_motion_evaluate_trace_and_search() {
    // Most steps (the finest dt over the longest motion), at the default control interval.
    runs(star(1.2e-5, 120.0, 0.01));
    runs(sixteen_rods(1.2e-5, 120.0, 0.01));
}
