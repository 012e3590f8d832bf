//! Scene builders shared by the tests.
#![allow(dead_code)]

use ressac_vof::VofScene;

/// The shipped dam-break scene with overrides (TOML snippets appended).
pub fn scene(file: &str, extra: &str) -> VofScene {
    let path = format!("{}/../examples/scenes/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("scene file");
    let mut value: toml::Table = toml::from_str(&text).expect("scene parses");
    let over: toml::Table = toml::from_str(extra).expect("override parses");
    for (k, v) in over {
        match (value.get_mut(&k), v) {
            (Some(toml::Value::Table(t)), toml::Value::Table(o)) => t.extend(o),
            (_, v) => {
                value.insert(k, v);
            }
        }
    }
    toml::Value::Table(value)
        .try_into()
        .expect("scene deserialises")
}

/// A scratch directory in the system's temporary folder, emptied first and removed when
/// dropped unless the test is failing (a failed test leaves it for inspection).
pub struct Scratch(std::path::PathBuf);

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> Scratch {
    let d = std::env::temp_dir().join(format!("ressac-vof-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    Scratch(d)
}
