use evomotion_core::figure::presets;
use evomotion_core::math::Vec2;
use evomotion_core::physics::{PhysicsSettings, World};
fn main() {
    for dt in [0.0005, 0.002, 0.005] {
        let settings = PhysicsSettings { dt, ..Default::default() };
        let f = presets::star_man();
        let t = f.validate().unwrap();
        let mut w = World::new(&f, &t, &settings);
        w.translate(Vec2::new(0.0, 0.5));
        w.set_motion(Vec2::new(0.3, 0.0), 0.4);
        w.hold(); w.refresh();
        let e0 = w.energy();
        let mut runmin = e0; let mut worst: f64 = 0.0; let mut worst_step = 0; let mut rises = 0;
        let mut prev = e0;
        for step in 0..(4.0/dt) as usize {
            w.step().unwrap(); w.refresh();
            let e = w.energy();
            if e > prev { rises += 1; }
            prev = e;
            if e - runmin > worst { worst = e - runmin; worst_step = step; }
            runmin = runmin.min(e);
        }
        println!("dt {dt}: E0 {e0:.4} final {prev:.4} worst rise over running min {worst:.6} J at step {worst_step}, steps with a rise {rises}");
    }
}
