//! IK + time parameterisation of a 100-waypoint Cartesian path (an arc across the table).

use criterion::{Criterion, criterion_group, criterion_main};
use robot_link::{PandaKinematics, TimeParameterisation, kinematics::READY_POSE, plan_cartesian_path};

fn hundred_waypoint_arc() -> Vec<[f64; 3]> {
    (0..100)
        .map(|i| {
            let f = i as f64 / 99.0;
            [0.45 + 0.1 * (std::f64::consts::PI * f).sin(), -0.3 + 0.6 * f, 0.25 + 0.05 * f]
        })
        .collect()
}

fn ik_and_timing(c: &mut Criterion) {
    let kinematics = PandaKinematics::default();
    let timing = TimeParameterisation::default();
    let path = hundred_waypoint_arc();
    let orientation = PandaKinematics::gripper_down();
    let start = kinematics.inverse_path(&path[..1], &orientation, &READY_POSE).expect("start reachable")[0];
    c.bench_function("ik_and_time_parameterisation_100_waypoints", |b| {
        b.iter(|| plan_cartesian_path(&kinematics, &timing, &path, &orientation, &start).expect("plan"))
    });
}

criterion_group!(benches, ik_and_timing);
criterion_main!(benches);
