//! The keys a VOF scene may carry that the VOF solver cannot honour, refused by name with
//! what to do instead: the SPH solver's settings (the scene dialect is shared, the physics is
//! not) and the keys of the former flat VOF scene format. The typed reading refuses any other
//! unknown key (`deny_unknown_fields`); these checks only give the reason.

use crate::gauge_spec::{SPH_ONLY_GAUGE_TYPES, VOF_GAUGE_TYPES};
use crate::VofError;

/// Top-level sections of an SPH scene with no VOF meaning.
const SPH_SECTIONS: [(&str, &str); 10] = [
    (
        "resolution",
        "the SPH particle spacing; the VOF grid is vof.nx x vof.ny",
    ),
    ("kernel", "the SPH smoothing kernel"),
    (
        "eos",
        "the SPH equation of state (the VOF fluids are incompressible)",
    ),
    ("integrator", "the SPH time integrator"),
    (
        "wall",
        "the SPH wall model; the VOF tank wall condition is vof.walls",
    ),
    (
        "viscosity",
        "the SPH viscosity term; the VOF water viscosity is physics.kinematic_viscosity",
    ),
    ("density_diffusion", "the SPH density diffusion term"),
    ("density_filter", "the SPH density re-initialisation"),
    ("particle_shifting", "the SPH particle shifting"),
    ("pair_passes", "the SPH user pair passes"),
];

/// Keys inside shared sections with no VOF meaning.
const SPH_KEYS: [(&str, &str, &str); 11] = [
    ("physics", "sound_speed", "the SPH sound speed (the VOF fluids are incompressible)"),
    ("physics", "sound_speed_factor", "the SPH sound speed (the VOF fluids are incompressible)"),
    ("run", "cfl", "the SPH CFL number; the VOF time step is set by vof.courant"),
    ("run", "threads", "SPH worker threads; the VOF solver runs on one thread"),
    ("run", "busy_workers", "SPH worker threads; the VOF solver runs on one thread"),
    ("run", "fixed_time_step", "the SPH fixed time step; the VOF step follows vof.courant and vof.dt_max"),
    ("run", "density_band", "the SPH density watchdog"),
    ("run", "pair_traversal", "the SPH interaction pass's pair traversal"),
    ("output", "fields", "the SPH VTK particle fields; the VOF .vti files hold volume_fraction, pressure, solid and velocity"),
    ("output", "include_walls", "SPH wall particles in the VTK files"),
    ("output", "precision", "the SPH VTK precision; the VOF .vti fields are Float32"),
];

/// The keys of the former flat VOF format and where they went.
const FORMER_KEYS: [(&str, &str); 17] = [
    ("nx", "vof.nx"),
    ("ny", "vof.ny"),
    ("end_time", "run.end_time"),
    ("gauge_interval", "run.gauge_interval"),
    ("courant", "vof.courant"),
    ("dt_max", "vof.dt_max"),
    ("tolerance", "vof.tolerance"),
    ("max_iterations", "vof.max_iterations"),
    ("advection", "vof.advection"),
    ("k_gamma", "vof.k_gamma"),
    ("profile_times", "output.surface_times"),
    ("vtk_interval", "output.vtk_interval"),
    ("fraction_snapshots", "output.fluid_snapshots"),
    (
        "return_depth",
        "the depth of a [[gauges]] type = \"ReturnDepthFront\"",
    ),
    ("water", "[[fluid]] with min = [x, y] and max = [x, y]"),
    (
        "obstacle",
        "[[obstacles]] with min = [x, y] and max = [x, y]",
    ),
    (
        "motion",
        "[tank.motion], a motion of the SPH side (the two-sine law: type = \"SumOfSines\")",
    ),
];

/// The keys of the former `[tank]` and `[fluids]` tables and where they went.
const FORMER_TABLE_KEYS: [(&str, &str, &str); 9] = [
    ("tank", "width", "tank.size = [length, height]"),
    ("tank", "height", "tank.size = [length, height]"),
    ("tank", "top", "tank.roof (true: closed; false: open top)"),
    ("tank", "walls", "vof.walls"),
    ("fluids", "water_density", "physics.density"),
    (
        "fluids",
        "water_kinematic_viscosity",
        "physics.kinematic_viscosity",
    ),
    ("fluids", "air_density", "vof.air_density"),
    (
        "fluids",
        "air_dynamic_viscosity",
        "vof.air_dynamic_viscosity",
    ),
    ("fluids", "gravity", "physics.gravity = [0, -g]"),
];

fn refused(path: &str, why: &str) -> VofError {
    VofError::Invalid(format!("{path}: {why}"))
}

/// Refuses, by name, the keys of `scene` the VOF solver cannot honour (see the module docs).
pub fn check_dialect(scene: &serde_json::Value) -> Result<(), VofError> {
    let Some(top) = scene.as_object() else {
        return Ok(());
    };
    for (key, what) in SPH_SECTIONS {
        if top.contains_key(key) {
            return Err(refused(
                key,
                &format!("{what}: an SPH setting the VOF solver cannot honour; remove it from a method = \"vof\" scene"),
            ));
        }
    }
    for (table, key, what) in SPH_KEYS {
        if top.get(table).and_then(|t| t.get(key)).is_some() {
            return Err(refused(
                &format!("{table}.{key}"),
                &format!("{what}: an SPH setting the VOF solver cannot honour; remove it from a method = \"vof\" scene"),
            ));
        }
    }
    for (key, new) in FORMER_KEYS {
        if top.contains_key(key) {
            return Err(refused(
                key,
                &format!(
                    "a key of the former VOF scene format; it is now {new} (see docs/scenes.md)"
                ),
            ));
        }
    }
    if top.contains_key("fluids") {
        for (table, key, new) in FORMER_TABLE_KEYS {
            if table == "fluids" && top["fluids"].get(key).is_some() {
                return Err(refused(
                    &format!("fluids.{key}"),
                    &format!("a key of the former VOF scene format; it is now {new}"),
                ));
            }
        }
        return Err(refused(
            "fluids",
            "a table of the former VOF scene format; water in [physics], air in [vof]",
        ));
    }
    for (table, key, new) in FORMER_TABLE_KEYS {
        if table == "tank" && top.get("tank").and_then(|t| t.get(key)).is_some() {
            return Err(refused(
                &format!("tank.{key}"),
                &format!("a key of the former VOF scene format; it is now {new}"),
            ));
        }
    }
    if let Some(gauges) = top.get("gauges").and_then(|g| g.as_array()) {
        for (k, gauge) in gauges.iter().enumerate() {
            let Some(kind) = gauge.get("type").and_then(|t| t.as_str()) else {
                continue;
            };
            if let Some((_, why)) = SPH_ONLY_GAUGE_TYPES.iter().find(|(t, _)| *t == kind) {
                return Err(refused(
                    &format!("gauges[{k}].type = {kind:?}"),
                    &format!("{why}; VOF gauges: {}", VOF_GAUGE_TYPES.join(", ")),
                ));
            }
            for (gauge_type, key, why) in [
                ("RoofContact", "gap", "the SPH contact distance in particle spacings; the VOF contact is water (c >= 0.5) in the roof row"),
                ("WaterLevel", "max_gap", "the SPH column gap in particle spacings; the VOF column ends at its first cell with c < 0.5"),
            ] {
                if kind == gauge_type && gauge.get(key).is_some() {
                    return Err(refused(
                        &format!("gauges[{k}].{key}"),
                        &format!("{why}: an SPH setting the VOF solver cannot honour"),
                    ));
                }
            }
        }
    }
    Ok(())
}
