//! Peak joint torques per anatomical joint, and the table of two runs side by side.
//!
//! A dof is named `joint.dof` (`l_ankle.roll`, `r_elbow.pitch`); a joint's peak is the largest
//! `|tau|` over its dof and over time, N m.

use serde::Serialize;

/// Peak |torque| of one joint (largest over its dof and over time) in two runs, N m.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TorqueRow {
    /// Joint name (`l_ankle`, ...).
    pub joint: String,
    /// Peak of the reference run, N m.
    pub reference: f64,
    /// Peak of the rapier run, N m.
    pub rapier: f64,
}

/// Peak `|tau|` per joint, in the order in which the joints first appear among `dof_names`.
///
/// `samples`: one torque row per output instant, N m, in `dof_names` order. A dof's peak is the
/// first sample's `|tau|` unless a later sample's is strictly larger.
pub fn peak_per_joint<'a>(
    dof_names: &[String],
    samples: impl IntoIterator<Item = &'a [f64]>,
) -> Vec<(String, f64)> {
    let mut best: Vec<Option<f64>> = vec![None; dof_names.len()];
    for tau in samples {
        for (b, &x) in best.iter_mut().zip(tau) {
            match b {
                Some(v) if x.abs() > v.abs() => *b = Some(x),
                Some(_) => {}
                None => *b = Some(x),
            }
        }
    }
    let mut per_joint: Vec<(String, f64)> = Vec::new();
    for (dof, peak) in dof_names.iter().zip(best) {
        let torque = peak.unwrap_or(0.0).abs();
        let joint = dof.split('.').next().unwrap_or(dof).to_string();
        match per_joint.iter_mut().find(|(j, _)| *j == joint) {
            Some((_, v)) => *v = v.max(torque),
            None => per_joint.push((joint, torque)),
        }
    }
    per_joint
}

/// The two runs' [`peak_per_joint`] results side by side (joints in `reference`'s order; a joint
/// missing from either run is left out).
pub fn torque_rows(reference: &[(String, f64)], rapier: &[(String, f64)]) -> Vec<TorqueRow> {
    reference
        .iter()
        .filter_map(|(joint, r)| {
            rapier
                .iter()
                .find(|(j, _)| j == joint)
                .map(|(_, p)| TorqueRow {
                    joint: joint.clone(),
                    reference: *r,
                    rapier: *p,
                })
        })
        .collect()
}

#[cfg(test)]
mod tests;
