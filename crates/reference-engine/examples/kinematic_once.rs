//! One full 8 s kinematic run (with the posture), for instruction-count profiling under callgrind:
//! `valgrind --tool=callgrind target/release/examples/kinematic_once`.

use reference_engine::kinematic::{run, KinematicSettings};

fn main() {
    let text = include_str!("../../../assets/sts49.json");
    let s = scenario::Scenario::from_json_str(text, "assets/sts49.json")
        .expect("the shipped scenario is valid");
    let settings = KinematicSettings::from_scenario(&s);
    let out = run(&s, &settings, &mut |_| {}).expect("run");
    std::hint::black_box(out);
}
