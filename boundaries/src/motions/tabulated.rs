//! A motion tabulated in a CSV file (`t,x` or `t,x,y`), interpolated linearly. The file is
//! read strictly when the scene is (a bad cell, a short row or a wrong header is an error
//! naming the file, the line and the column, before any computation).

use ressac_core::gauges::GaugeTable;
use ressac_core::motion::{Motion, VelocityJump};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A displacement `X(t)` tabulated in a CSV file with a header and columns `t,x` (or
/// `t,x,y`, or `t,x,y,z` in 3D; lines starting with `#` are comments), interpolated linearly; velocity and acceleration by central differences of the
/// table. Before the first row and after the last, the tank rests at that row's position (the
/// velocity jumps there are listed by `velocity_jumps`).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "TabulatedFile", into = "TabulatedFile")]
pub struct Tabulated {
    file: String,
    times: Vec<f64>,
    values: Vec<[f64; 3]>,
}

/// The scene form of [`Tabulated`]: the path of its CSV file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TabulatedFile {
    /// CSV path (relative to the working directory).
    pub file: String,
}

impl From<Tabulated> for TabulatedFile {
    fn from(t: Tabulated) -> Self {
        TabulatedFile { file: t.file }
    }
}

impl TryFrom<TabulatedFile> for Tabulated {
    type Error = String;
    fn try_from(spec: TabulatedFile) -> Result<Self, String> {
        let at = |reason: String| format!("tank.motion.file = \"{}\": {reason}", spec.file);
        let table = GaugeTable::read(Path::new(&spec.file)).map_err(|e| at(e.to_string()))?;
        // The columns by name: t, x, then y and z if given, in that order.
        let expected = ["t", "x", "y", "z"];
        if table.columns.len() < 2
            || table.columns.len() > expected.len()
            || table.columns.iter().zip(expected).any(|(c, e)| c != e)
        {
            return Err(at(format!(
                "the header is {}, where a tabulated motion's columns are t,x or t,x,y (or t,x,y,z in 3D)",
                table.columns.join(",")
            )));
        }
        let rows = table
            .full_columns(&expected[..table.columns.len()])
            .map_err(|e| at(e.to_string()))?;
        let mut times = Vec::new();
        let mut values = Vec::new();
        for (k, fields) in rows.iter().enumerate() {
            if let Some(k_column) = fields.iter().position(|v| !v.is_finite()) {
                let error = table.cell_error(k, expected[k_column], "not a finite number");
                return Err(at(error.to_string()));
            }
            if let Some(&last) = times.last() {
                if fields[0] <= last {
                    return Err(at(table
                        .cell_error(k, "t", "times must increase")
                        .to_string()));
                }
            }
            times.push(fields[0]);
            let mut v = [0.0; 3];
            for (axis, value) in fields[1..].iter().enumerate() {
                v[axis] = *value;
            }
            values.push(v);
        }
        if times.len() < 3 {
            return Err(format!(
                "tank.motion.file = \"{}\": needs at least 3 rows",
                spec.file
            ));
        }
        Ok(Tabulated {
            file: spec.file,
            times,
            values,
        })
    }
}

impl Tabulated {
    /// Whether t lies before the first or after the last row (the tank rests there).
    fn at_rest(&self, t: f64) -> bool {
        t < self.times[0] || t >= self.times[self.times.len() - 1]
    }
    fn interpolate(&self, t: f64, series: impl Fn(usize) -> [f64; 3]) -> [f64; 3] {
        let n = self.times.len();
        if t <= self.times[0] {
            return series(0);
        }
        if t >= self.times[n - 1] {
            return series(n - 1);
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let s = (t - self.times[k]) / (self.times[k + 1] - self.times[k]);
        let (a, b) = (series(k), series(k + 1));
        std::array::from_fn(|i| a[i] + s * (b[i] - a[i]))
    }
    fn derivative(&self, k: usize, of: &dyn Fn(usize) -> [f64; 3]) -> [f64; 3] {
        let n = self.times.len();
        let (lo, hi) = (k.saturating_sub(1), (k + 1).min(n - 1));
        let dt = self.times[hi] - self.times[lo];
        let (a, b) = (of(lo), of(hi));
        std::array::from_fn(|i| (b[i] - a[i]) / dt)
    }
}

ressac_core::plugin_example!("Tabulated", "file = \"motion.csv\"");

#[typetag::serde(name = "Tabulated")]
impl Motion for Tabulated {
    fn is_at_rest(&self) -> bool {
        self.values.windows(2).all(|pair| pair[0] == pair[1])
    }
    fn displacement(&self, t: f64) -> [f64; 3] {
        self.interpolate(t, |k| self.values[k])
    }
    fn velocity(&self, t: f64) -> [f64; 3] {
        if self.at_rest(t) {
            return [0.0; 3];
        }
        let x = |k: usize| self.values[k];
        self.interpolate(t, |k| self.derivative(k, &x))
    }
    fn acceleration(&self, t: f64) -> [f64; 3] {
        if self.at_rest(t) {
            return [0.0; 3];
        }
        let x = |k: usize| self.values[k];
        let v = |k: usize| self.derivative(k, &x);
        self.interpolate(t, |k| self.derivative(k, &v))
    }
    fn velocity_jumps(&self) -> Vec<VelocityJump> {
        // At rest before the first row and after the last: the table's end velocities jump.
        let n = self.times.len();
        let x = |k: usize| self.values[k];
        let (first, last) = (self.derivative(0, &x), self.derivative(n - 1, &x));
        [
            (self.times[0], first),
            (self.times[n - 1], last.map(|v| -v)),
        ]
        .into_iter()
        .filter(|(_, jump)| jump.iter().any(|&v| v != 0.0))
        .map(|(time, jump)| VelocityJump { time, jump })
        .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn tabulated_motion_reproduces_a_sampled_sine() {
        let path = std::env::temp_dir().join(format!("ressac-tab-{}.csv", std::process::id()));
        let mut text = String::from("t,x\n");
        for k in 0..=2000 {
            let t = k as f64 * 1e-3;
            text.push_str(&format!("{t},{}\n", 0.01 * (2.0 * PI * t).sin()));
        }
        std::fs::write(&path, text).unwrap();
        let m: Tabulated = TabulatedFile {
            file: path.display().to_string(),
        }
        .try_into()
        .unwrap();
        let t = 0.3217;
        assert!((m.displacement(t)[0] - 0.01 * (2.0 * PI * t).sin()).abs() < 1e-6);
        assert!((m.velocity(t)[0] - 0.02 * PI * (2.0 * PI * t).cos()).abs() < 1e-4);
        assert!((m.acceleration(t)[0] + 0.04 * PI * PI * (2.0 * PI * t).sin()).abs() < 1e-2);
        let missing: Result<Tabulated, _> = TabulatedFile {
            file: "/nonexistent.csv".into(),
        }
        .try_into();
        assert!(missing.unwrap_err().contains("/nonexistent.csv"));
        std::fs::remove_file(&path).unwrap();
    }

    /// The error of reading `text` as a motion table.
    fn refused(name: &str, text: &str) -> String {
        let path =
            std::env::temp_dir().join(format!("ressac-tab-{name}-{}.csv", std::process::id()));
        std::fs::write(&path, text).unwrap();
        let read: Result<Tabulated, _> = TabulatedFile {
            file: path.display().to_string(),
        }
        .try_into();
        std::fs::remove_file(&path).unwrap();
        let message = read.expect_err(text);
        assert!(message.contains(&path.display().to_string()), "{message}");
        message
    }

    #[test]
    fn a_table_with_a_bad_cell_is_refused_naming_its_line_and_column() {
        let good = "# a comment\nt,x\n0,0\n0.1,0.01\n0.2,0.02\n";
        let e = refused("cell", &good.replace("0.1,0.01", "0.1,0.0l"));
        assert!(
            e.contains("line 4, column \"x\": not a number: \"0.0l\""),
            "{e}"
        );
        let e = refused("short", &good.replace("0.1,0.01", "0.1"));
        assert!(e.contains("line 4, column \"x\": missing cell"), "{e}");
        let e = refused("empty", &good.replace("0.1,0.01", "0.1,"));
        assert!(e.contains("line 4, column \"x\": empty cell"), "{e}");
        let e = refused("nan", &good.replace("0.1,0.01", "0.1,NaN"));
        assert!(
            e.contains("line 4, column \"x\": not a finite number"),
            "{e}"
        );
        let e = refused("order", &good.replace("0.2,0.02", "0.05,0.02"));
        assert!(
            e.contains("line 5, column \"t\": times must increase"),
            "{e}"
        );
        let e = refused("header", &good.replace("t,x", "time,x"));
        assert!(e.contains("the header is time,x"), "{e}");
        let read: Tabulated = {
            let path =
                std::env::temp_dir().join(format!("ressac-tab-good-{}.csv", std::process::id()));
            std::fs::write(&path, good).unwrap();
            let read = TabulatedFile {
                file: path.display().to_string(),
            }
            .try_into();
            std::fs::remove_file(&path).unwrap();
            read.unwrap()
        };
        assert!((read.displacement(0.15)[0] - 0.015).abs() < 1e-12);
    }
}
