//! Shared helpers of the integration tests.
#![allow(dead_code)]

use ressac_examples::metrics::GaugeTable;
use std::path::{Path, PathBuf};

/// The repository's scene folder, `examples/scenes/`.
pub fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the crate is in examples/")
        .join("scenes")
}

/// A temporary folder of one test, removed when dropped unless the test is failing (so a
/// failed test leaves its run folder for inspection).
pub struct TempDir(PathBuf);

impl std::ops::Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TempDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A fresh temporary folder for one test.
pub fn temp_dir(name: &str) -> TempDir {
    let dir = std::env::temp_dir().join(format!("ressac-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    TempDir(dir)
}

/// Reads a run folder's gauges.
pub fn gauges(dir: &Path) -> GaugeTable {
    GaugeTable::read(&dir.join("gauges.csv")).unwrap()
}

/// A still-water tank scene (the sloshing tank at rest) in 2D with the given spacing.
pub fn still_water_2d(spacing: f64, end_time: f64, wall: &str) -> String {
    format!(
        r#"
name = "still_water"
[physics]
gravity = [0.0, -9.81]
density = 1000.0
kinematic_viscosity = 1.0e-6
[resolution]
spacing = {spacing}
[tank]
size = [0.4, 0.2]
roof = true
[[fluid]]
min = [0.0, 0.0]
max = [0.4, 0.12]
[kernel]
type = "CubicSpline"
[eos]
type = "Tait"
[integrator]
type = "PredictorCorrector"
[wall]
type = "{wall}"
[viscosity]
type = "Artificial"
alpha = 0.1
[density_diffusion]
type = "None"
[run]
end_time = {end_time}
[[gauges]]
type = "PressureProbe"
name = "p_floor"
position = [0.2, 0.0]
[[gauges]]
type = "SurfaceHeight"
name = "y_left"
x = 0.0
[[gauges]]
type = "TotalMass"
name = "mass"
[[gauges]]
type = "KineticEnergy"
name = "kinetic_energy"
"#
    )
}
