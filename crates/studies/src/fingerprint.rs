//! The fingerprint of a results file: everything that determines what a case computes (the study's
//! case list, the scenario's bytes, the fixed overrides, the engine, the coupling, the capture
//! criterion, the program version). A sweep stores it beside its results file and refuses to resume
//! into a file whose fingerprint differs, saying which parts changed.

use serde::{Deserialize, Serialize};

use crate::capture::CaptureParams;
use crate::study::{Design, Study, Values};

/// One line of JSON beside `results.jsonl`. Hashes are FNV-1a 64 in hex: they detect a change, they
/// are not a security measure.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fingerprint {
    /// Hash of the case design: every parameter's path and values (bit patterns), the design kind,
    /// its sample count and seed.
    pub cases: String,
    /// Hash of the scenario file's bytes.
    pub scenario: String,
    /// The fixed overrides, `path=value` with the value's shortest round-trip form.
    pub overrides: Vec<String>,
    pub engine: String,
    pub coupling: String,
    /// Hash of the capture criterion (trigger angles and tolerances, bit patterns).
    pub capture: String,
    /// Version of the program that ran the cases.
    pub version: String,
}

/// FNV-1a, 64 bit.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn hex(h: u64) -> String {
    format!("{h:016x}")
}

impl Fingerprint {
    pub fn new(
        study: &Study,
        scenario_bytes: &[u8],
        capture: &CaptureParams,
        version: &str,
    ) -> Self {
        let mut design = Vec::new();
        for p in &study.parameters {
            design.extend_from_slice(p.path.as_bytes());
            design.push(0);
            match &p.values {
                Values::Grid(v) => {
                    design.push(b'g');
                    design.extend_from_slice(&(v.len() as u64).to_le_bytes());
                    for x in v {
                        design.extend_from_slice(&x.to_bits().to_le_bytes());
                    }
                }
                Values::Range { start, stop, log } => {
                    design.push(b'r');
                    design.extend_from_slice(&start.to_bits().to_le_bytes());
                    design.extend_from_slice(&stop.to_bits().to_le_bytes());
                    design.push(u8::from(*log));
                }
            }
        }
        match study.design {
            Design::Grid => design.push(b'G'),
            Design::LatinHypercube { samples, seed } => {
                design.push(b'L');
                design.extend_from_slice(&(samples as u64).to_le_bytes());
                design.extend_from_slice(&seed.to_le_bytes());
            }
        }
        let mut cap = Vec::new();
        for x in capture
            .trigger_angles
            .iter()
            .chain([&capture.radial_tolerance, &capture.attitude_tolerance])
        {
            cap.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        Fingerprint {
            cases: hex(fnv1a(&design)),
            scenario: hex(fnv1a(scenario_bytes)),
            overrides: study
                .overrides
                .iter()
                .map(|(k, v)| format!("{k}={v:?}"))
                .collect(),
            engine: study.engine.to_string(),
            coupling: study.coupling.to_string(),
            capture: hex(fnv1a(&cap)),
            version: version.to_string(),
        }
    }

    /// The fingerprint as the file's text (one JSON line).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string(self).expect("a fingerprint always serialises");
        s.push('\n');
        s
    }

    pub fn from_json(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }

    /// What differs between the fingerprint stored with the results (`self`) and the current one,
    /// one readable item per changed part; empty when they agree.
    pub fn changes(&self, now: &Fingerprint) -> Vec<String> {
        let mut out = Vec::new();
        if self.cases != now.cases {
            out.push("the study's parameters or design".to_string());
        }
        if self.scenario != now.scenario {
            out.push("the scenario file's contents".to_string());
        }
        if self.overrides != now.overrides {
            out.push(format!(
                "the overrides (were [{}], now [{}])",
                self.overrides.join(", "),
                now.overrides.join(", ")
            ));
        }
        if self.engine != now.engine {
            out.push(format!(
                "the engine (was {}, now {})",
                self.engine, now.engine
            ));
        }
        if self.coupling != now.coupling {
            out.push(format!(
                "the coupling (was {}, now {})",
                self.coupling, now.coupling
            ));
        }
        if self.capture != now.capture {
            out.push("the capture criterion".to_string());
        }
        if self.version != now.version {
            out.push(format!(
                "the program version (was {}, now {})",
                self.version, now.version
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(extra: &str) -> Study {
        Study::from_json(&format!(
            r#"{{"name": "s", "scenario": "x.json", "engine": "reference",
                "coupling": "kinematic", {extra}
                "parameters": [{{"path": "contact.k_normal", "list": [1, 2]}}]}}"#
        ))
        .unwrap()
    }

    fn capture() -> CaptureParams {
        CaptureParams {
            trigger_angles: vec![0.5],
            radial_tolerance: 0.01,
            attitude_tolerance: 0.1,
        }
    }

    #[test]
    fn fingerprint_names_each_changed_part() {
        let base = Fingerprint::new(&study(""), b"{}", &capture(), "1");
        assert!(base.changes(&base.clone()).is_empty());
        let rapier = Study {
            engine: scenario::EngineKind::Rapier,
            ..study(r#""overrides": {"hand.c_d": 3},"#)
        };
        let now = Fingerprint::new(&rapier, b"{ }", &capture(), "2");
        let changes = base.changes(&now).join("; ");
        for part in ["scenario", "overrides", "engine", "version"] {
            assert!(changes.contains(part), "{changes}");
        }
        assert!(!changes.contains("coupling"), "{changes}");
        let other_values = Study::from_json(
            r#"{"name": "s", "scenario": "x.json", "engine": "reference", "coupling": "kinematic",
                "parameters": [{"path": "contact.k_normal", "list": [1, 3]}]}"#,
        )
        .unwrap();
        let c = base.changes(&Fingerprint::new(&other_values, b"{}", &capture(), "1"));
        assert_eq!(c, ["the study's parameters or design"]);
        let round = Fingerprint::from_json(&base.to_json()).unwrap();
        assert_eq!(round, base);
    }
}
