//! The STS-49 asset: its numbers in SI, the torso against numpy, and every bad-input message.

use nalgebra::{Matrix3, Vector3};
use scenario::{
    apply_overrides, get_value, set_value, to_canonical_text, Scenario, ScenarioError, Side,
};
use serde_json::{json, Value};
use std::f64::consts::PI;

const ASSET: &str = include_str!("../../assets/sts49.json");
const ORIGIN: &str = "assets/sts49.json";

/// Unit conversions and sums of printed decimals: only round-off.
const TOL_SI: f64 = 1e-12;
/// numpy and nalgebra sum the parallel-axis terms in different orders.
const TOL_NUMPY: f64 = 1e-12;

fn sts49() -> Scenario {
    Scenario::from_json_str(ASSET, ORIGIN).expect("the committed asset must load")
}

#[track_caller]
fn close(actual: f64, expected: f64, tol: f64) {
    assert!(
        (actual - expected).abs() <= tol * expected.abs().max(1.0),
        "{actual} != {expected} (tol {tol})"
    );
}

#[test]
fn sts49_numbers_arrive_in_si() {
    let s = sts49();
    assert_eq!(s.contact.k_normal, 1000.0);
    assert_eq!(s.contact.k_radial, 500.0);
    assert_eq!(s.contact.b_normal, 50.0);
    assert_eq!(s.contact.mu, 0.25);
    assert_eq!(s.hand.c_p, 44.0);
    assert_eq!(s.hand.c_d_sign, 1.0);
    close(s.satellite.spin_rate, 2.0 * PI / 60.0, TOL_SI);
    close(s.astronaut.k_stop, 17.45 * 180.0 / PI, TOL_SI);
    close(s.satellite.ring.radius, 1.175, TOL_SI);
    assert_eq!(
        s.satellite.ring.normal_body.into_inner(),
        Vector3::new(-1.0, 0.0, 0.0)
    );
    // docs/model.md, "Geometry": apexes (0.31, 0, -1.985) and (0.31, 0, 0.365), wheel (0.31, 0,
    // -0.81).
    let b = &s.bar;
    for (got, want) in [
        (b.guide_left_body, Vector3::new(0.31, 0.0, -1.985)),
        (b.guide_right_body, Vector3::new(0.31, 0.0, 0.365)),
        (b.wheel_centre_body, Vector3::new(0.31, 0.0, -0.81)),
        (b.palm_body(Side::Left), Vector3::new(0.31, 0.0, -0.955)),
        (b.palm_body(Side::Right), Vector3::new(0.31, 0.0, -0.665)),
    ] {
        assert!((got - want).norm() < TOL_SI, "{got} != {want}");
    }
    let wrist = s.astronaut.joint("r_wrist").unwrap();
    close(wrist.stiffness, 0.70 * 180.0 / PI, TOL_SI);
    close(wrist.damping, 0.35 * 180.0 / PI, TOL_SI);
    close(wrist.initial[2], -55.0 * PI / 180.0, TOL_SI);
    assert_eq!(wrist.bias, wrist.initial);
    let shoulder = s.astronaut.joint("r_shoulder").unwrap();
    close(shoulder.initial[0], -PI / 2.0, TOL_SI);
    close(
        s.astronaut.joint("l_shoulder").unwrap().initial[0],
        PI / 2.0,
        TOL_SI,
    );
    // docs/model.md ("The astronaut"): the leg pitch signs are flipped so the legs crouch.
    close(
        s.astronaut.joint("l_hip").unwrap().initial[2],
        PI / 4.0,
        TOL_SI,
    );
    close(
        s.astronaut.joint("r_knee").unwrap().initial[0],
        -PI / 4.0,
        TOL_SI,
    );
    assert_eq!(s.sim.duration, 8.0);
    // The gap is whatever `sandbox calibrate` last wrote (placeholder 0.05 m before that).
    assert_eq!(
        Some(s.initial.gap),
        get_value(ASSET, "initial.gap").unwrap().as_f64()
    );
    assert!(s.initial.gap > 0.0 && s.initial.gap < 0.5);
    assert_eq!(
        s.satellite_initial_omega_body(),
        Vector3::new(2.0 * PI / 60.0, 0.0, 0.0)
    );
}

#[test]
fn astronaut_has_31_dof_in_documented_order() {
    let a = sts49().astronaut;
    assert_eq!(a.n_dof(), 31);
    assert_eq!(a.segments.len(), 12);
    assert_eq!(a.joints.len(), 13);
    let names = a.dof_names();
    assert_eq!(names.len(), 31);
    assert_eq!(names[0], "l_ankle.roll");
    assert_eq!(names[3], "l_knee.pitch");
    assert_eq!(names[30], "r_wrist.pitch");
    assert_eq!(a.dof_offset(a.joint_index("sacroiliac").unwrap()), 14);
    assert_eq!(a.initial_coordinates().len(), 31);
    // Every joint's parent is a segment; children are segments or the ground; each segment but
    // the pelvis (the anatomical root) is the child of exactly one joint.
    for j in &a.joints {
        assert!(a.segment(&j.parent).is_some(), "{}", j.parent);
        assert!(j.child == scenario::GROUND || a.segment(&j.child).is_some());
    }
    for s in &a.segments {
        let n = a.joints.iter().filter(|j| j.child == s.name).count();
        assert_eq!(n, usize::from(s.name != "pelvis"), "{}", s.name);
    }
    // Table 1 total: 2 (0.53 + 1.45 + 2.05 + 10.34 + 4.04) + 5.50 + 28.61 + 66.46 + 12.30 kg.
    close(a.mass(), 149.69, TOL_SI);
}

#[test]
fn arm_lengths_add_up_to_the_reach_of_eq_4() {
    let s = sts49();
    let a = &s.astronaut;
    let upper = a.joint("r_elbow").unwrap().origin_in_parent.norm();
    let fore = a.joint("r_wrist").unwrap().origin_in_parent.norm();
    let hand = a.palm_in_hand.norm();
    close(upper + fore + hand, s.hand.reach, TOL_SI);
}

#[test]
fn torso_matches_numpy_parallel_axis() {
    // Values printed by tests/data/scenario/torso_parallel_axis.py (numpy).
    let torso = sts49().astronaut.segment("torso").unwrap().clone();
    close(torso.mass, 100.57, TOL_NUMPY);
    let com = Vector3::new(-0.14538331510390773, 0.2947419707666302, 0.0);
    assert!((torso.com - com).norm() < TOL_NUMPY, "{}", torso.com);
    let inertia = Matrix3::new(
        6.792523554141394,
        0.07687869702694633,
        0.0,
        0.07687869702694633,
        3.4809854732027445,
        0.0,
        0.0,
        0.0,
        6.063509027344139,
    );
    assert!(
        (torso.inertia - inertia).norm() < TOL_NUMPY,
        "{}",
        torso.inertia
    );
}

#[test]
fn contact_time_scale_rule() {
    let s = sts49();
    let m: f64 = 73.21 * 4065.0 / (73.21 + 4065.0);
    close(s.contact_time_scale(), (m / 2000.0).sqrt(), TOL_SI);
    assert!(s.sim.rk4_dt <= s.contact_time_scale() / 20.0);
}

fn asset_value() -> Value {
    serde_json::from_str(ASSET).unwrap()
}

fn load_value(v: &Value) -> Result<Scenario, ScenarioError> {
    Scenario::from_json_str(&to_canonical_text(v), ORIGIN)
}

/// Applies one override to the asset and asserts the exact load error.
#[track_caller]
fn check_override(path: &str, value: &str, expected: &str) {
    let text = apply_overrides(ASSET, &[(path, value)]).expect("override applies");
    let err = Scenario::from_json_str(&text, ORIGIN).expect_err("must be rejected");
    assert_eq!(err.to_string(), expected);
}

/// Edits the asset as JSON and asserts the exact load error.
#[track_caller]
fn check_edit(edit: impl FnOnce(&mut Value), expected: &str) {
    let mut v = asset_value();
    edit(&mut v);
    let err = load_value(&v).expect_err("must be rejected");
    assert_eq!(err.to_string(), expected);
}

#[test]
fn bad_values_are_named() {
    check_override(
        "contact.k_normal",
        "-1000",
        "assets/sts49.json: `contact.k_normal` = -1000: must be > 0",
    );
    check_override(
        "satellite.mass",
        "0",
        "assets/sts49.json: `satellite.mass` = 0: must be > 0",
    );
    check_override(
        "astronaut.mass_properties.pelvis.mass",
        "-12.3",
        "assets/sts49.json: `astronaut.mass_properties.pelvis.mass` = -12.3: must be > 0",
    );
    check_override(
        "bar.principal_inertia",
        "[71.763, 87.579, 15.0]",
        "assets/sts49.json: `bar.principal_inertia` = [71.763, 87.579, 15]: violates the triangle \
         inequality: Iyy = 87.579 > Ixx + Izz = 71.763 + 15",
    );
    check_override(
        "astronaut.mass_properties.hand.principal_inertia",
        "[0.001, 0, 0.001]",
        "assets/sts49.json: `astronaut.mass_properties.hand.principal_inertia` = [0.001, 0, 0.001]: \
         principal moments must be > 0",
    );
    check_override(
        "astronaut.joints.hip.limits_right.0",
        "[40, -40]",
        "assets/sts49.json: `astronaut.joints.hip.limits_right[0]` = [40, -40]: min must be <= max",
    );
    check_override(
        "astronaut.joints.knee.initial_left",
        "[0, 0, -45]",
        "assets/sts49.json: `astronaut.joints.knee.initial_left` = [0, 0, -45]: expected 1 angle(s) \
         (hinge: pitch)",
    );
    check_override(
        "sim.rk4_dt",
        "0",
        "assets/sts49.json: `sim.rk4_dt` = 0: must be > 0",
    );
    check_override(
        "sim.rk4_dt",
        "0.05",
        "assets/sts49.json: `sim.rk4_dt` = 0.05: must be <= 9.4812e-3 s (1/20 of the contact time \
         scale 1.8962e-1 s, set by `contact.k_normal`, `contact.k_radial`, `contact.b_normal`, \
         `contact.b_radial` and the bar and satellite masses)",
    );
    check_override(
        "sim.max_step",
        "0.5",
        "assets/sts49.json: `sim.max_step` = 0.5: must be <= 9.4812e-2 s (1/2 of the contact time \
         scale 1.8962e-1 s, set by `contact.k_normal`, `contact.k_radial`, `contact.b_normal`, \
         `contact.b_radial` and the bar and satellite masses)",
    );
    check_override(
        "sim.output_interval",
        "9",
        "assets/sts49.json: `sim.output_interval` = 9: must be <= `sim.duration` = 8",
    );
    check_override(
        "sim.integrator",
        "euler",
        "assets/sts49.json: `sim.integrator` = \"euler\": must be one of \"adaptive\", \"rk4\", \"dopri5\", \"ros2\", \"ros34pw2\"",
    );
    check_override(
        "contact.normal_gate",
        "sometimes",
        "assets/sts49.json: `contact.normal_gate` = \"sometimes\": must be one of \"mouth\", \"ungated\"",
    );
    check_override(
        "sim.on_capture_loss",
        "pause",
        "assets/sts49.json: `sim.on_capture_loss` = \"pause\": must be one of \"stop\", \"continue\"",
    );
    check_override(
        "contact.model",
        "quadratic",
        "assets/sts49.json: `contact.model` = \"quadratic\": must be one of \"linear\", \"hunt_crossley\"",
    );
    check_override(
        "contact.mouth.flank_angle",
        "90",
        "assets/sts49.json: `contact.mouth.flank_angle` = 90: must be < 90 (the half-angle of a V that \
         opens toward the ring)",
    );
    check_override(
        "contact.mouth.lip_thickness",
        "0.12",
        "assets/sts49.json: `contact.mouth.lip_thickness` = 0.12: must be < twice \
         `contact.mouth.half_width` = 0.12 (the lip must fit in the mouth)",
    );
    check_override(
        "hand.c_d_sign",
        "0.5",
        "assets/sts49.json: `hand.c_d_sign` = 0.5: must be 1 or -1",
    );
    check_override(
        "satellite.ring.normal_body",
        "[-1, 1, 0]",
        "assets/sts49.json: `satellite.ring.normal_body` = [-1, 1, 0]: must be a unit vector",
    );
    check_override(
        "initial.gap",
        "-0.01",
        "assets/sts49.json: `initial.gap` = -0.01: must be >= 0",
    );
    check_override(
        "astronaut.anthropometry.hand_com",
        "0.2",
        "assets/sts49.json: `astronaut.anthropometry.hand_com` = 0.2: must be < \
         `astronaut.anthropometry.hand_length` = 0.1",
    );
}

#[test]
fn forearm_on_the_triangle_inequality_is_accepted() {
    // Table 1's forearm (0.009, 0.001, 0.010): Izz = Ixx + Iyy exactly in decimal.
    let s = sts49();
    let f = &s.astronaut.segment("l_forearm").unwrap().inertia;
    assert_eq!(f[(2, 2)], 0.01);
}

#[test]
fn bad_structure_is_named() {
    check_edit(
        |v| {
            let joints = v["astronaut"]["joints"].as_object_mut().unwrap();
            let wrist = joints.remove("wrist").unwrap();
            joints.insert("wirst".into(), wrist);
        },
        "assets/sts49.json: `astronaut.joints.wirst`: unknown joint `wirst` (known: ankle, knee, hip, \
         sacroiliac, shoulder, elbow, wrist)",
    );
    check_edit(
        |v| {
            v["astronaut"]["joints"]
                .as_object_mut()
                .unwrap()
                .remove("elbow");
        },
        "assets/sts49.json: `astronaut.joints`: missing joint `elbow`",
    );
    check_edit(
        |v| {
            v["astronaut"]["joints"]["knee"]
                .as_object_mut()
                .unwrap()
                .remove("limits_left");
        },
        "assets/sts49.json: `astronaut.joints.knee`: missing field `limits_left`",
    );
    check_edit(
        |v| {
            let sacro = &mut v["astronaut"]["joints"]["sacroiliac"];
            sacro["initial_left"] = sacro["initial"].clone();
        },
        "assets/sts49.json: `astronaut.joints.sacroiliac.initial_left`: field `initial_left` does not \
         apply to a centre joint",
    );
    check_edit(
        |v| v["contact"]["k_normal"]["unit"] = json!("N/mm"),
        "assets/sts49.json: `contact.k_normal.unit` = \"N/mm\": expected \"N/m\"",
    );
}

#[test]
fn serde_errors_name_the_path() {
    check_edit(
        |v| {
            v["contact"].as_object_mut().unwrap().remove("mu");
        },
        "assets/sts49.json: `contact`: missing field `mu` at line 130 column 3",
    );
    check_edit(
        |v| v["contact"]["k_tangent"] = json!({"value": 1, "unit": "N/m", "source": "?"}),
        "assets/sts49.json: `contact.k_tangent`: unknown field `k_tangent`, expected one of \
         `k_normal`, `k_radial`, `b_normal`, `b_radial`, `mu`, `mouth`, `v_reg`, `normal_gate`, `model`, \
         `hunt_crossley_alpha` \
         at line 135 column 15",
    );
    check_edit(
        |v| v["contact"]["k_normal"]["value"] = json!("stiff"),
        "assets/sts49.json: `contact.k_normal.value`: invalid type: string \"stiff\", expected f64 at \
         line 76 column 22",
    );
    check_edit(
        |v| v["satellite"]["ring"]["centre_body"]["value"] = json!([-1.34, 0.0]),
        "assets/sts49.json: `satellite.ring.centre_body.value`: invalid length 2, expected an array \
         of length 3 at line 26 column 29",
    );
}

#[test]
fn bad_files_are_named() {
    #[track_caller]
    fn check(text: &str, origin: &str, expected: &str) {
        let err = Scenario::from_json_str(text, origin).expect_err("must be rejected");
        assert_eq!(err.to_string(), expected);
    }
    check(
        include_str!("../data/bad/truncated.json"),
        "tests/data/bad/truncated.json",
        "tests/data/bad/truncated.json: `format.?`: EOF while parsing an object at line 3 column 0",
    );
    check(
        include_str!("../data/bad/number_out_of_range.json"),
        "tests/data/bad/number_out_of_range.json",
        "tests/data/bad/number_out_of_range.json: `contact.k_normal.value`: number out of range at \
         line 76 column 20",
    );
}

#[test]
fn overrides_edit_the_named_value() {
    let text = apply_overrides(
        ASSET,
        &[
            ("contact.k_normal", "2000"),
            ("astronaut.joints.wrist.initial_right.2", "-50"),
            ("sim.integrator", "rk4"),
        ],
    )
    .unwrap();
    let s = Scenario::from_json_str(&text, ORIGIN).unwrap();
    assert_eq!(s.contact.k_normal, 2000.0);
    close(
        s.astronaut.joint("r_wrist").unwrap().initial[2],
        -50.0 * PI / 180.0,
        TOL_SI,
    );
    assert_eq!(s.sim.integrator, scenario::IntegratorKind::Rk4);
    assert_eq!(get_value(&text, "contact.k_normal").unwrap(), json!(2000));
}

#[test]
fn bad_overrides_are_named() {
    #[track_caller]
    fn check(path: &str, value: &str, expected: &str) {
        let err = apply_overrides(ASSET, &[(path, value)]).expect_err("must be rejected");
        assert_eq!(err.to_string(), expected);
    }
    check(
        "contact.k_nromal",
        "2000",
        "override `contact.k_nromal`: no field `k_nromal` in `contact` (fields: k_normal, k_radial, \
         b_normal, b_radial, mu, mouth, v_reg, normal_gate, model, hunt_crossley_alpha)",
    );
    check(
        "contact.k_normal",
        "stiff",
        "override `contact.k_normal`: expected a number (like 1000.0), got \"stiff\"",
    );
    check(
        "astronaut.joints.wrist.initial_right.3",
        "0",
        "override `astronaut.joints.wrist.initial_right.3`: index 3 out of range: \
         `astronaut.joints.wrist.initial_right` has 3 elements",
    );
}

#[test]
fn set_value_preserves_the_file() {
    // Writing back the value already there reproduces the file byte for byte.
    let gap = get_value(ASSET, "initial.gap").unwrap();
    assert_eq!(set_value(ASSET, "initial.gap", gap).unwrap(), ASSET);
    let text = set_value(ASSET, "initial.gap", json!(0.0731)).unwrap();
    let changed: Vec<(&str, &str)> = ASSET
        .lines()
        .zip(text.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(changed.len(), 1, "{changed:?}");
    assert_eq!(
        Scenario::from_json_str(&text, ORIGIN).unwrap().initial.gap,
        0.0731
    );
}

#[test]
fn loading_is_deterministic() {
    let a = sts49();
    let b = sts49();
    let bits = |s: &Scenario| {
        let t = &s.astronaut.segment("torso").unwrap().inertia;
        t.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a, b);
}

/// `R = Rx(roll) Ry(yaw) Rz(pitch)` (ball) or `Rz(pitch)` (hinge), docs/model.md, "Frames".
fn joint_rotation(angles: &[f64]) -> nalgebra::Rotation3<f64> {
    use nalgebra::Rotation3;
    match angles {
        [pitch] => Rotation3::from_axis_angle(&Vector3::z_axis(), *pitch),
        [roll, yaw, pitch] => {
            Rotation3::from_axis_angle(&Vector3::x_axis(), *roll)
                * Rotation3::from_axis_angle(&Vector3::y_axis(), *yaw)
                * Rotation3::from_axis_angle(&Vector3::z_axis(), *pitch)
        }
        other => panic!("unexpected dof count {}", other.len()),
    }
}

/// Mid-palm of one arm in the torso frame at the initial posture (forward kinematics written out
/// here, independent of the solver crates).
fn palm_in_torso(a: &scenario::Astronaut, side: &str) -> Vector3<f64> {
    let sh = a.joint(&format!("{side}_shoulder")).unwrap();
    let el = a.joint(&format!("{side}_elbow")).unwrap();
    let wr = a.joint(&format!("{side}_wrist")).unwrap();
    sh.origin_in_parent
        + joint_rotation(&sh.initial)
            * (el.origin_in_parent
                + joint_rotation(&el.initial)
                    * (wr.origin_in_parent + joint_rotation(&wr.initial) * a.palm_in_hand))
}

#[test]
fn initial_arm_extension_is_near_the_papers_0_51_m() {
    // Paper, Results: "The initial configuration of the astronaut's arms was 0.51 m of
    // extension". Our anthropometry is docs/model.md's ("The astronaut"), not the paper's
    // (unknown), and 0.51 is printed
    // to two decimals: agreement within 1 cm is what the choice can promise.
    const TOL_PAPER_EXTENSION: f64 = 0.01;
    let a = sts49().astronaut;
    let left = palm_in_torso(&a, "l");
    let right = palm_in_torso(&a, "r");
    let sh_l = a.joint("l_shoulder").unwrap().origin_in_parent;
    let sh_r = a.joint("r_shoulder").unwrap().origin_in_parent;
    // Elbow 90 and wrist -55 deg put the palm at (0.27 + 0.1 sin 35, -0.30 - 0.1 cos 35) in the
    // upper arm's frame.
    let d35 = 35f64.to_radians();
    let closed_form = (0.27 + 0.1 * d35.sin()).hypot(0.30 + 0.1 * d35.cos());
    close((left - sh_l).norm(), closed_form, TOL_SI);
    close((right - sh_r).norm(), closed_form, TOL_SI);
    // The hand law's e: shoulder midpoint to the palms' midpoint (the wheel centre).
    let e0 = ((left + right) / 2.0 - (sh_l + sh_r) / 2.0).norm();
    assert!((e0 - 0.51).abs() < TOL_PAPER_EXTENSION, "e0 = {e0}");
    // Shoulder roll -/+90 deg lays both forearms horizontal, palms forward at shoulder height,
    // 0.282 m apart: within 1 cm of the 0.29 m wheel the welds hold.
    let separation = (right - left).norm();
    assert!(
        (separation - 0.29).abs() < 0.01,
        "palm separation {separation}"
    );
    assert!((left.y - sh_l.y).abs() < TOL_SI && (right.y - sh_r.y).abs() < TOL_SI);
}

/// Dotted paths of the quantities whose `value` differs between two scenario texts.
fn differing_values(a: &Value, b: &Value, path: &str, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Object(ma), Value::Object(mb)) => {
            for (k, va) in ma {
                if k == "source" {
                    continue;
                }
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                match mb.get(k) {
                    Some(vb) => differing_values(va, vb, &p, out),
                    // An optional field left out means its default.
                    None if p == "contact.normal_gate" && va["value"] == "mouth" => {}
                    None => out.push(p),
                }
            }
        }
        _ if a != b => out.push(path.trim_end_matches(".value").to_string()),
        _ => {}
    }
}

#[test]
fn calibrated_variant_loads_and_changes_one_constant() {
    // `sandbox calibrate` reports which *single* constant brings the outcome nearest the
    // paper, as a separate scenario; everything else must stay the published set.
    let text = include_str!("../../assets/sts49-calibrated.json");
    Scenario::from_json_str(text, "assets/sts49-calibrated.json").unwrap();
    let mut diff = Vec::new();
    differing_values(
        &asset_value(),
        &serde_json::from_str(text).unwrap(),
        "",
        &mut diff,
    );
    assert_eq!(diff.len(), 1, "{diff:?}");
}

#[test]
fn calibrated_variants_change_only_their_fitted_parameters() {
    // `sandbox calibrate` writes the default scenario with its fitted parameters (the paths its
    // report lists) and the coupling it was fitted in; everything else stays the published set.
    for (text, fit, coupling) in [
        (
            include_str!("../../assets/sts49-calibrated-kinematic.json"),
            include_str!("../../assets/sts49-calibrated-kinematic.fit.json"),
            "kinematic",
        ),
        (
            include_str!("../../assets/sts49-calibrated-dynamic.json"),
            include_str!("../../assets/sts49-calibrated-dynamic.fit.json"),
            "dynamic",
        ),
    ] {
        let s = Scenario::from_json_str(text, coupling).unwrap();
        assert_eq!(s.sim.coupling.name(), coupling);
        let fit: Value = serde_json::from_str(fit).unwrap();
        let mut fitted: Vec<String> = fit["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["value"] != p["before"])
            .map(|p| p["path"].as_str().unwrap().to_string())
            .collect();
        if coupling != "kinematic" {
            fitted.push("sim.coupling".into());
        }
        fitted.sort();
        let mut diff = Vec::new();
        differing_values(
            &asset_value(),
            &serde_json::from_str(text).unwrap(),
            "",
            &mut diff,
        );
        diff.sort();
        assert_eq!(diff, fitted, "{coupling}");
        assert!(fitted.len() >= 3, "{coupling}: {fitted:?}");
    }
}

#[test]
fn every_number_has_a_unit_and_a_source() {
    // The developers' guide: every number of the paper lives in assets/ with its source noted.
    assert_eq!(scenario::bare_numbers(ASSET).unwrap(), Vec::<String>::new());
    let rows = scenario::quantities(ASSET).unwrap();
    assert!(rows.len() > 80, "{} quantities", rows.len());
    for row in &rows {
        assert!(row.source.len() > 10, "`{}` has no real source", row.path);
        let tagged = [
            "Table 1",
            "eq. ",
            "paper",
            "docs/model.md",
            "NASA-STD-3000",
            "AAOS",
            "mirror",
            "same as",
            "calibrated",
            "our choice",
        ]
        .iter()
        .any(|tag| row.source.contains(tag));
        assert!(
            tagged,
            "`{}`: source does not say where it comes from: {}",
            row.path, row.source
        );
    }
    let k_n = rows.iter().find(|r| r.path == "contact.k_normal").unwrap();
    assert_eq!(k_n.unit.as_deref(), Some("N/m"));
    assert_eq!(k_n.value, "1000.0");
}
