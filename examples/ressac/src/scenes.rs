//! The scene files of `examples/scenes/`, embedded so the binary runs them from anywhere, and
//! scene fragments: TOML files of scene tables (a plugin set such as
//! `examples/scenes/sets/ressac.toml`) turned into `--set` overrides, one per key, in the
//! order of the file.

use crate::CliError;
use serde::de::{Deserialize, Deserializer, Error as _, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::path::Path;

/// The embedded scene files, by file name.
pub const SCENES: [(&str, &str); 9] = [
    (
        "dam_break.toml",
        include_str!("../../scenes/dam_break.toml"),
    ),
    ("sloshing.toml", include_str!("../../scenes/sloshing.toml")),
    ("obstacle.toml", include_str!("../../scenes/obstacle.toml")),
    (
        "vof_dam_break.toml",
        include_str!("../../scenes/vof_dam_break.toml"),
    ),
    (
        "vof_sloshing.toml",
        include_str!("../../scenes/vof_sloshing.toml"),
    ),
    (
        "vof_obstacle.toml",
        include_str!("../../scenes/vof_obstacle.toml"),
    ),
    (
        "lobovsky_dam_break.toml",
        include_str!("../../scenes/lobovsky_dam_break.toml"),
    ),
    (
        "vof_lobovsky_dam_break.toml",
        include_str!("../../scenes/vof_lobovsky_dam_break.toml"),
    ),
    (
        "spheric2_dam_break_3d.toml",
        include_str!("../../scenes/spheric2_dam_break_3d.toml"),
    ),
];

/// The embedded scene file `name` (one of [`SCENES`]).
pub fn scene_text(name: &str) -> &'static str {
    SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .expect("embedded scene")
}

/// `examples/scenes/sets/ressac.toml`: Ressac's recommended plugin set, as a scene fragment.
pub const RECOMMENDED_SET: &str = include_str!("../../scenes/sets/ressac.toml");

/// Ressac's recommended plugin set as `--set` overrides (applied over a case's scene).
pub fn recommended_set() -> Result<Vec<String>, CliError> {
    fragment_overrides(RECOMMENDED_SET)
        .map_err(|e| CliError::Input(format!("scenes/sets/ressac.toml: {e}")))
}

/// Reads the scene fragment `path` (`ressac run --with`) as `--set` overrides.
pub fn read_fragment(path: &Path) -> Result<Vec<String>, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("scene fragment {}: {e}", path.display())))?;
    fragment_overrides(&text).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
}

/// The `key=value` overrides of a scene fragment, in the order of its text: tables (also
/// inline ones) are flattened to dotted keys, any other value (an array too) is one
/// override with the value as TOML writes it.
pub fn fragment_overrides(text: &str) -> Result<Vec<String>, String> {
    let root: FragmentValue =
        toml::from_str(text).map_err(|e| ressac_core::scene::one_line(&e.to_string()))?;
    let FragmentValue::Table(entries) = root else {
        return Err("a scene fragment is a table".into());
    };
    let mut overrides = Vec::new();
    flatten("", entries, &mut overrides);
    Ok(overrides)
}

fn flatten(prefix: &str, entries: Vec<(String, FragmentValue)>, overrides: &mut Vec<String>) {
    for (key, value) in entries {
        let key = if prefix.is_empty() {
            key
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            FragmentValue::Table(entries) => flatten(&key, entries, overrides),
            FragmentValue::Value(value) => overrides.push(format!("{key}={value}")),
        }
    }
}

/// A value of a scene fragment: a table with its entries in the order of the text (a
/// `toml::Table` sorts them), or any other TOML value.
enum FragmentValue {
    Table(Vec<(String, FragmentValue)>),
    Value(toml::Value),
}

impl<'de> Deserialize<'de> for FragmentValue {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(FragmentVisitor)
    }
}

struct FragmentVisitor;

impl<'de> Visitor<'de> for FragmentVisitor {
    type Value = FragmentValue;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a scene value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<FragmentValue, E> {
        Ok(FragmentValue::Value(v.into()))
    }

    fn visit_i64<E>(self, v: i64) -> Result<FragmentValue, E> {
        Ok(FragmentValue::Value(v.into()))
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<FragmentValue, E> {
        let v = i64::try_from(v).map_err(|_| E::custom(format!("{v} is too large")))?;
        Ok(FragmentValue::Value(v.into()))
    }

    fn visit_f64<E>(self, v: f64) -> Result<FragmentValue, E> {
        Ok(FragmentValue::Value(v.into()))
    }

    fn visit_str<E>(self, v: &str) -> Result<FragmentValue, E> {
        Ok(FragmentValue::Value(v.into()))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<FragmentValue, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element::<toml::Value>()? {
            items.push(item);
        }
        Ok(FragmentValue::Value(toml::Value::Array(items)))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<FragmentValue, A::Error> {
        let mut entries = Vec::new();
        while let Some((key, value)) = map.next_entry::<String, FragmentValue>()? {
            if key.starts_with("$__toml_private") {
                return Err(A::Error::custom("dates and times are not scene values"));
            }
            entries.push((key, value));
        }
        Ok(FragmentValue::Table(entries))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_recommended_set_is_the_nine_overrides_in_the_order_of_its_file() {
        assert_eq!(
            recommended_set().unwrap(),
            [
                "resolution.smoothing_ratio=1.6",
                "kernel.type=\"WendlandC2\"",
                "integrator.type=\"Symplectic\"",
                "viscosity.alpha=0.1",
                "density_diffusion.type=\"Fourtakas\"",
                "density_diffusion.delta=0.1",
                "run.cfl=0.5",
                "run.pair_precision=\"F32\"",
                "wall.type=\"GeneralisedWall\"",
            ]
        );
    }

    #[test]
    fn fragments_flatten_nested_and_inline_tables_and_keep_arrays_whole() {
        let text = "
            zeta = 1
            [run]
            end_time = 0.5
            threads = 2
            [tank]
            motion = { type = \"SumOfSines\", terms = [{ amplitude = 0.01, frequency = 1.0 }] }
            size = [0.4, 0.2]
            [output]
            fields = [\"velocity\", \"pressure\"]
            fluid_snapshots = true
        ";
        assert_eq!(
            fragment_overrides(text).unwrap(),
            [
                "zeta=1",
                "run.end_time=0.5",
                "run.threads=2",
                "tank.motion.type=\"SumOfSines\"",
                "tank.motion.terms=[{ amplitude = 0.01, frequency = 1.0 }]",
                "tank.size=[0.4, 0.2]",
                "output.fields=[\"velocity\", \"pressure\"]",
                "output.fluid_snapshots=true",
            ]
        );
    }

    #[test]
    fn a_fragment_that_is_not_toml_gets_a_one_line_error() {
        let e = fragment_overrides("[kernel\ntype = 1").unwrap_err();
        assert!(!e.contains('\n'), "{e}");
    }
}
