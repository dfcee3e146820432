use evomotion_core::scenario::{Config, Scenario};
fn main() {
    let s = Scenario::new(Config::default_problem()).unwrap();
    let g: Vec<f64> = serde_json::from_str(&std::fs::read_to_string("/tmp/genome.json").unwrap()).unwrap();
    let w0 = s.initial_world().mass * 9.81;
    let mut prev = vec![0.0; 6];
    let mut prev_rates = vec![0.0; 5];
    let e = s.evaluate_observed(&g, |w| {
        let imp = w.normal_impulse();
        let staying: f64 = imp.iter().zip(&prev).filter(|(_, &p)| p > 0.0).map(|(j, _)| j).sum();
        let f = staying / w.settings.dt / w0;
        if f > 12.0 {
            let rates: Vec<String> = w.rates().iter().map(|r| format!("{:.2}", r)).collect();
            let acc: Vec<String> = w.rates().iter().zip(&prev_rates).map(|(a, b)| format!("{:.0}", (a - b) / w.settings.dt)).collect();
            let th: Vec<String> = w.theta().iter().map(|r| format!("{:.2}", r)).collect();
            println!("t {:.4} F {:.1} vy {:.2} om {:.2} rates {:?} acc {:?} th {:?} imp {:?}", w.time, f, w.vel.y, w.omega, rates, acc, th, imp.iter().map(|j| format!("{:.1}", j / w.settings.dt / w0)).collect::<Vec<_>>());
        }
        prev = imp.to_vec();
        prev_rates = w.rates().to_vec();
    });
    println!("fitness {}", e.fitness);
}
