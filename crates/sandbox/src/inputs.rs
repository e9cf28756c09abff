//! Paths of the shipped inputs and outputs, and reading the scenario and published files (shared
//! by every command; depends on no other module of the binary).

use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use report::{BudgetConstants, Published};
use scenario::Scenario;

/// Default scenario file.
pub const DEFAULT_SCENARIO: &str = "assets/sts49.json";
/// Published results shipped with the repository.
pub const DEFAULT_PUBLISHED: &str = "assets/published.json";
/// Default output directory.
pub const DEFAULT_OUT: &str = "out/sts49";
/// Output directory of the default run's dynamic-coupling part.
pub const DEFAULT_DYNAMIC_OUT: &str = "out/sts49-dynamic";
/// The one-constant variant written by `sandbox calibrate --one-constant`.
pub const CALIBRATED_SCENARIO: &str = "assets/sts49-calibrated.json";
/// The calibrated variants of `sandbox calibrate`, per coupling.
pub const CALIBRATED_KINEMATIC: &str = "assets/sts49-calibrated-kinematic.json";
pub const CALIBRATED_DYNAMIC: &str = "assets/sts49-calibrated-dynamic.json";

/// A scenario loaded from a file with overrides applied, and the edited text.
pub struct Loaded {
    pub scenario: Scenario,
    pub origin: String,
}

/// Splits `PATH=VALUE`.
fn parse_set(s: &str) -> Result<(String, String)> {
    match s.split_once('=') {
        Some((p, v)) if !p.trim().is_empty() => Ok((p.trim().to_string(), v.to_string())),
        _ => bail!("`--set {s}`: expected PATH=VALUE, e.g. `--set contact.k_normal=2000`"),
    }
}

/// Reads, overrides and validates a scenario file.
pub fn load_scenario(path: &Path, sets: &[String]) -> Result<Loaded> {
    let origin = path.display().to_string();
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading scenario {origin}"))?;
    let overrides = sets
        .iter()
        .map(|s| parse_set(s))
        .collect::<Result<Vec<_>>>()?;
    if overrides.is_empty() {
        let scenario = Scenario::from_json_str(&text, &origin)?;
        return Ok(Loaded { scenario, origin });
    }
    let edited =
        scenario::apply_overrides(&text, &overrides).map_err(|e| anyhow!("{origin}: {e}"))?;
    match Scenario::from_json_str(&edited, &origin) {
        Ok(scenario) => Ok(Loaded { scenario, origin }),
        // A shape error's line and column refer to the rewritten text: report the same error
        // from the user's file when it has it there.
        Err(e @ scenario::ScenarioError::Format { .. }) => {
            match Scenario::from_json_str(&text, &origin) {
                Err(original @ scenario::ScenarioError::Format { .. }) => Err(original.into()),
                _ => Err(e.into()),
            }
        }
        Err(e) => Err(e.into()),
    }
}

/// Reads the published results.
pub fn load_published(path: &Path) -> Result<Published> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading published results {}", path.display()))?;
    Published::from_json(&text).with_context(|| path.display().to_string())
}

/// The momentum-budget constants from the scenario.
pub fn budget_constants(s: &Scenario) -> BudgetConstants {
    BudgetConstants {
        satellite_mass: s.satellite.mass,
        satellite_ixx: s.satellite.inertia[(0, 0)],
        mu: s.contact.mu,
        ring_radius: s.satellite.ring.radius,
        c_p: s.hand.c_p,
        reach: s.hand.reach,
    }
}

/// The orbiter's geodetic position (WGS84) from the scenario's ECEF `orbit` block, if it has one.
pub fn orbit_summary(s: &Scenario) -> Option<report::OrbitSummary> {
    let o = s.orbit?;
    let g = geodetic::to_geodetic(
        &geodetic::Ellipsoid::WGS84,
        geodetic::Ecef {
            x: o.ecef.x,
            y: o.ecef.y,
            z: o.ecef.z,
        },
    );
    Some(report::OrbitSummary {
        lat_deg: g.lat.to_degrees(),
        lon_deg: g.lon.to_degrees(),
        height: g.h,
    })
}
