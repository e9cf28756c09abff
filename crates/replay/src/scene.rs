//! The static geometry of the replay: every drawn body as shapes in its own frame, sized from the
//! scenario (segment lengths from the joint centres, radii from Table 1's masses and inertias).
//!
//! Shapes are drawings only: no physics reads them. A limb is the uniform cylinder of its mass and
//! long-axis moment, `r = sqrt(2 I_yy / m)` (segment y is the long axis); the satellite is the
//! uniform cylinder of its mass, spin moment and transverse moment (`r = sqrt(2 I_xx / m)`,
//! `L = sqrt(12 I_yy / m - 3 r^2)`), with its face on the ring plane.

use nalgebra::Vector3;
use scenario::Scenario;
use serde::Serialize;

/// Smallest drawn radius, m (keeps a light segment visible).
const MIN_RADIUS: f64 = 0.02;
/// Largest radius of the lateral tube of a segment with two lateral joints (pelvis: hips; torso:
/// shoulders), m: the segment's own radius would draw the torso's shoulder line 0.5 m thick.
const LATERAL_TUBE_RADIUS: f64 = 0.06;

/// One primitive, in its body's frame (m).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Shape {
    /// Capsule from `a` to `b` with radius `r`.
    Capsule { a: [f64; 3], b: [f64; 3], r: f64 },
    /// Closed cylinder from `a` to `b` with radius `r`.
    Cylinder { a: [f64; 3], b: [f64; 3], r: f64 },
    /// Sphere of centre `c` and radius `r`.
    Sphere { c: [f64; 3], r: f64 },
    /// Torus of centre `c`, unit `axis`, major radius `big_r` and tube radius `r`.
    Torus {
        c: [f64; 3],
        axis: [f64; 3],
        big_r: f64,
        r: f64,
    },
    /// Box of centre `c` and half-extents `h` along the body axes.
    Box { c: [f64; 3], h: [f64; 3] },
}

/// What a body is, for colours and the test's object list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// An astronaut segment (the right foot included).
    Astronaut,
    /// The capture bar.
    Bar,
    /// The satellite.
    Satellite,
    /// Fixed to the world (the foot restraint and the left boot).
    Fixed,
}

/// One drawn body.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodyVisual {
    /// Name (`l_upper_leg`, `r_foot`, `bar`, `satellite`, `restraint`).
    pub name: String,
    /// Role.
    pub role: Role,
    /// Shapes in the body frame.
    pub shapes: Vec<Shape>,
    /// Colour of each shape (linear RGB in 0..1), one per shape.
    pub colors: Vec<[f64; 3]>,
}

fn a3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

const SUIT: [f64; 3] = [0.92, 0.92, 0.88];
const GLOVE: [f64; 3] = [0.75, 0.75, 0.78];
const BOOT: [f64; 3] = [0.55, 0.55, 0.6];
const BAR: [f64; 3] = [0.95, 0.78, 0.2];
const GUIDE: [f64; 3] = [0.85, 0.25, 0.2];
const WHEEL: [f64; 3] = [0.3, 0.3, 0.32];
const SAT_BODY: [f64; 3] = [0.45, 0.5, 0.62];
const RING: [f64; 3] = [0.9, 0.55, 0.15];
const MARKER: [f64; 3] = [0.15, 0.2, 0.3];

/// Radius of the uniform cylinder with mass `m` and long-axis moment `i_long`.
fn limb_radius(m: f64, i_long: f64) -> f64 {
    (2.0 * i_long / m).sqrt().max(MIN_RADIUS)
}

/// The astronaut's segments, in the scenario's segment order.
pub fn astronaut_visuals(scn: &Scenario) -> Vec<BodyVisual> {
    let a = &scn.astronaut;
    let mut out = Vec::new();
    for seg in &a.segments {
        let r = limb_radius(seg.mass, seg.inertia[(1, 1)]);
        // Distal joint centres (and the palm for a hand) in the segment frame.
        let mut distal: Vec<Vector3<f64>> = a
            .joints
            .iter()
            .filter(|j| j.parent == seg.name)
            .map(|j| j.origin_in_parent)
            .collect();
        if seg.name.ends_with("_hand") {
            distal.push(a.palm_in_hand);
        }
        let origin = Vector3::zeros();
        let lateral: Vec<Vector3<f64>> = distal
            .iter()
            .copied()
            .filter(|p| p.z.abs() > 1e-9)
            .collect();
        let medial: Vec<Vector3<f64>> = distal
            .iter()
            .copied()
            .filter(|p| p.z.abs() <= 1e-9)
            .collect();
        let mut shapes = Vec::new();
        if lateral.len() == 2 {
            shapes.push(Shape::Capsule {
                a: a3(&lateral[0]),
                b: a3(&lateral[1]),
                r: r.min(LATERAL_TUBE_RADIUS),
            });
            if medial.is_empty() {
                let mid = (lateral[0] + lateral[1]) * 0.5;
                shapes.push(Shape::Capsule {
                    a: a3(&origin),
                    b: a3(&mid),
                    r,
                });
            }
        } else {
            for p in &lateral {
                shapes.push(Shape::Capsule {
                    a: a3(&origin),
                    b: a3(p),
                    r,
                });
            }
        }
        for p in &medial {
            shapes.push(Shape::Capsule {
                a: a3(&origin),
                b: a3(p),
                r,
            });
        }
        if shapes.is_empty() {
            shapes.push(Shape::Sphere { c: a3(&seg.com), r });
        }
        let color = if seg.name.ends_with("_hand") {
            GLOVE
        } else {
            SUIT
        };
        out.push(BodyVisual {
            name: seg.name.clone(),
            role: Role::Astronaut,
            colors: vec![color; shapes.len()],
            shapes,
        });
    }
    out
}

/// The foot shape in a foot frame at the ankle centre: a capsule through the foot's centre of mass,
/// from the ankle to twice the CoM offset, with the radius of the uniform cylinder of the foot's
/// long-axis (x, heel to toe) moment.
pub fn foot_shapes(mass: f64, com: &Vector3<f64>, i_long: f64) -> Vec<Shape> {
    vec![Shape::Capsule {
        a: [0.0, com.y, com.z],
        b: [2.0 * com.x, com.y, com.z],
        r: limb_radius(mass, i_long),
    }]
}

/// The capture bar in its body frame: the beam joining the v-guides, each guide as its V (two
/// flanks from the apex to the mouth), the manipulation wheel (rim in the bar's y-z plane) with a
/// spoke, and a strut to the centre of mass.
pub fn bar_visual(scn: &Scenario) -> BodyVisual {
    let bar = &scn.bar;
    let mouth = &scn.contact.mouth;
    let depth = mouth.depth();
    let beam_x = bar.guide_left_body.x - 0.03;
    let mut shapes = Vec::new();
    let mut colors = Vec::new();
    let beam_a = Vector3::new(beam_x, bar.guide_left_body.y, bar.guide_left_body.z);
    let beam_b = Vector3::new(beam_x, bar.guide_right_body.y, bar.guide_right_body.z);
    shapes.push(Shape::Capsule {
        a: a3(&beam_a),
        b: a3(&beam_b),
        r: 0.025,
    });
    colors.push(BAR);
    let com_on_beam = Vector3::new(beam_x, 0.0, 0.0);
    shapes.push(Shape::Capsule {
        a: a3(&com_on_beam),
        b: [0.0, 0.0, 0.0],
        r: 0.02,
    });
    colors.push(BAR);
    shapes.push(Shape::Sphere {
        c: [0.0, 0.0, 0.0],
        r: 0.05,
    });
    colors.push(BAR);
    for apex in [bar.guide_left_body, bar.guide_right_body] {
        for s in [-1.0, 1.0] {
            let tip = apex + Vector3::new(depth, 0.0, s * mouth.half_width);
            shapes.push(Shape::Capsule {
                a: a3(&apex),
                b: a3(&tip),
                r: 0.012,
            });
            colors.push(GUIDE);
        }
    }
    let w = bar.wheel_centre_body;
    shapes.push(Shape::Torus {
        c: a3(&w),
        axis: [1.0, 0.0, 0.0],
        big_r: bar.wheel_radius,
        r: 0.012,
    });
    colors.push(WHEEL);
    shapes.push(Shape::Capsule {
        a: a3(&Vector3::new(beam_x, w.y, w.z)),
        b: a3(&w),
        r: 0.015,
    });
    colors.push(WHEEL);
    shapes.push(Shape::Capsule {
        a: a3(&(w - Vector3::new(0.0, bar.wheel_radius, 0.0))),
        b: a3(&(w + Vector3::new(0.0, bar.wheel_radius, 0.0))),
        r: 0.008,
    });
    colors.push(WHEEL);
    BodyVisual {
        name: "bar".into(),
        role: Role::Bar,
        shapes,
        colors,
    }
}

/// The satellite in its body frame: the uniform cylinder of its inertia (axis x) with its face on
/// the ring plane, the interface ring, and eight markers on the face so that the spin shows.
pub fn satellite_visual(scn: &Scenario) -> BodyVisual {
    let sat = &scn.satellite;
    let ring = &sat.ring;
    let r = (2.0 * sat.inertia[(0, 0)] / sat.mass).sqrt();
    let l2 = 12.0 * sat.inertia[(1, 1)] / sat.mass - 3.0 * r * r;
    // A transverse moment below the thin disc's (l2 <= 0) draws a disc of 0.2 m.
    let length = if l2 > 0.04 { l2.sqrt() } else { 0.2 };
    let n = ring.normal_body.into_inner();
    let c = ring.centre_body;
    let face = c - n * 0.02;
    let back = c - n * length;
    let mut shapes = vec![
        Shape::Cylinder {
            a: a3(&face),
            b: a3(&back),
            r,
        },
        Shape::Torus {
            c: a3(&c),
            axis: a3(&n),
            big_r: ring.radius,
            r: 0.03,
        },
    ];
    let mut colors = vec![SAT_BODY, RING];
    // Two unit vectors in the ring plane.
    let u = if n.x.abs() < 0.9 {
        n.cross(&Vector3::x()).normalize()
    } else {
        n.cross(&Vector3::y()).normalize()
    };
    let v = n.cross(&u);
    for k in 0..8 {
        let ang = k as f64 * std::f64::consts::PI / 4.0;
        let p = c + (u * ang.cos() + v * ang.sin()) * (0.5 * (ring.radius + r)) + n * 0.0;
        shapes.push(Shape::Sphere {
            c: a3(&(p - n * 0.01)),
            r: if k == 0 { 0.12 } else { 0.07 },
        });
        colors.push(if k == 0 { RING } else { MARKER });
    }
    BodyVisual {
        name: "satellite".into(),
        role: Role::Satellite,
        shapes,
        colors,
    }
}

/// The foot restraint (a plate under both boots, world frame) and the left boot, fixed in the world;
/// `right_ankle` is the right ankle centre at t = 0 (world, m).
pub fn restraint_visual(
    right_ankle: &Vector3<f64>,
    foot: Option<crate::frames::FootInertia>,
) -> BodyVisual {
    let mut shapes = Vec::new();
    let mut colors = Vec::new();
    let plate_y = -0.09;
    let mid = right_ankle * 0.5;
    shapes.push(Shape::Box {
        c: [mid.x + 0.05, plate_y, mid.z],
        h: [0.2, 0.01, 0.5 * right_ankle.z.abs() + 0.15],
    });
    colors.push(BOOT);
    if let Some(f) = foot {
        for s in foot_shapes(f.mass, &f.com, f.i_long) {
            shapes.push(s);
            colors.push(BOOT);
        }
    }
    BodyVisual {
        name: "restraint".into(),
        role: Role::Fixed,
        shapes,
        colors,
    }
}
