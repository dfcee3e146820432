use evomotion_core::figure::presets;
use evomotion_core::math::Vec2;
use evomotion_core::physics::{PhysicsSettings, World};
fn main() {
    let settings = PhysicsSettings { friction: 0.3, ..Default::default() };
    let f = presets::star_man();
    let t = f.validate().unwrap();
    let mut w = World::new(&f, &t, &settings);
    w.hold();
    for _ in 0..500 { w.step().unwrap(); }
    w.set_motion(Vec2::new(1.0, w.vel.y), w.ang_mom);
    for k in 0..200 {
        w.step().unwrap();
        if k % 10 == 0 {
            let n: f64 = w.normal().iter().sum(); let tt: f64 = w.tangent().iter().sum();
            println!("t {:.3} vx {:.4} vy {:.4} omega {:.4} N {:.2} T {:.2} normals {:?} tang {:?}", w.time, w.vel.x, w.vel.y, w.omega, n, tt, &w.normal()[4..], &w.tangent()[4..]);
        }
    }
}
