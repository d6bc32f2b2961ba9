use ricochet::record::collect::CollectSpec;
use ricochet::run::track_one;
use ricochet::scene::{self, Sampling};
use ricochet::world::World;
use std::path::Path;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let s = scene::load(Path::new(&args[1])).unwrap();
    let id: u64 = args[2].parse().unwrap();
    let w = World::build(&s).unwrap();
    let init = w.injection.particle(id, &*w.carrier);
    let r = track_one(
        &w,
        &init,
        CollectSpec {
            sampling: Some(Sampling::EverySteps(1)),
            impacts: true,
            grid: None,
        },
    );
    println!("{:?}", r.outcome);
    for e in &r.impacts {
        println!(
            "impact t={:.6e} pt=({:.5},{:.5}) vin={:?} vout={:?} w={:.4e} beta={:.3} an={:.3} at={:.3}",
            e.time,
            e.point.x,
            e.point.y,
            e.vel_in,
            e.vel_out,
            e.record.omega_out,
            e.record.angle,
            e.record.a_n,
            e.record.a_tau
        );
    }
    let n = r.samples.len();
    for (i, smp) in r.samples.iter().enumerate() {
        if i % (n / 40).max(1) == 0 || i == n - 1 {
            let st = smp.state;
            println!(
                "t={:.5e} x={:.5} y={:.5} vx={:.3} vy={:.3} w={:.3e} imp={}",
                st.t, st.pos.x, st.pos.y, st.vel.x, st.vel.y, st.omega, smp.impacts
            );
        }
    }
}
