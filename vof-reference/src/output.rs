//! Run-folder files: `gauges.csv`, `surface_<t>.csv`, VTK image data (`.vti`) and the `.pvd`
//! collection that ParaView opens as a time series.
//!
//! The `.vti` files are VTK XML ImageData with ASCII cell data: `volume_fraction`,
//! `pressure` (Pa), `velocity` (cell-centred mean of the face velocities, m/s, 3 components
//! with z = 0) and `solid` (1 in obstacle cells). The grid origin is the tank's bottom-left
//! inner corner and the spacing is (dx, dy, 1).

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::grid::Grid;
use crate::VofError;

pub(crate) fn io_err(path: &Path, e: std::io::Error) -> VofError {
    VofError::Io(format!("{}: {e}", path.display()))
}

/// Writes `text` to `path`.
pub(crate) fn write_file(path: &Path, text: &str) -> Result<(), VofError> {
    std::fs::write(path, text).map_err(|e| io_err(path, e))
}

/// A buffered CSV writer with a fixed header.
pub(crate) struct Csv {
    w: BufWriter<File>,
    path: std::path::PathBuf,
}

impl Csv {
    pub fn create(path: &Path, header: &str) -> Result<Self, VofError> {
        let f = File::create(path).map_err(|e| io_err(path, e))?;
        let mut csv = Csv {
            w: BufWriter::new(f),
            path: path.to_path_buf(),
        };
        csv.line(header)?;
        Ok(csv)
    }
    pub fn line(&mut self, s: &str) -> Result<(), VofError> {
        writeln!(self.w, "{s}").map_err(|e| io_err(&self.path, e))
    }
    pub fn flush(&mut self) -> Result<(), VofError> {
        self.w.flush().map_err(|e| io_err(&self.path, e))
    }
}

/// Formats an optional value for a CSV cell (empty when absent).
pub(crate) fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.6}")).unwrap_or_default()
}

/// Writes one `.vti` file.
pub(crate) fn write_vti(
    path: &Path,
    g: &Grid,
    c: &[f64],
    p: &[f64],
    u: &[f64],
    v: &[f64],
) -> Result<(), VofError> {
    let mut s = String::with_capacity(g.cells() * 64);
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">"
    );
    let _ = writeln!(
        s,
        "<ImageData WholeExtent=\"0 {} 0 {} 0 0\" Origin=\"0 0 0\" Spacing=\"{:e} {:e} 1\">",
        g.nx, g.ny, g.dx, g.dy
    );
    let _ = writeln!(s, "<Piece Extent=\"0 {} 0 {} 0 0\">", g.nx, g.ny);
    let _ = writeln!(
        s,
        "<CellData Scalars=\"volume_fraction\" Vectors=\"velocity\">"
    );
    let scalar = |s: &mut String, name: &str, f: &dyn Fn(usize) -> f64| {
        let _ = writeln!(
            s,
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
        );
        for k in 0..g.cells() {
            let _ = write!(s, "{:.7e} ", f(k));
        }
        let _ = writeln!(s, "\n</DataArray>");
    };
    scalar(&mut s, "volume_fraction", &|k| c[k]);
    scalar(&mut s, "pressure", &|k| p[k]);
    scalar(&mut s, "solid", &|k| if g.solid[k] { 1.0 } else { 0.0 });
    let _ = writeln!(
        s,
        "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">"
    );
    for j in 0..g.ny {
        for i in 0..g.nx {
            let (uc, vc) = g.centre_velocity(u, v, i, j);
            let _ = write!(s, "{uc:.7e} {vc:.7e} 0 ");
        }
    }
    let _ = writeln!(
        s,
        "\n</DataArray>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>"
    );
    write_file(path, &s)
}

/// Writes the `.pvd` collection listing `(time, file name)` pairs.
pub(crate) fn write_pvd(path: &Path, entries: &[(f64, String)]) -> Result<(), VofError> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, f) in entries {
        let _ = writeln!(
            s,
            "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{f}\"/>"
        );
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    write_file(path, &s)
}

/// Writes `fraction_<t>.csv`: centre, size and water fraction of every cell with c > 1e-6.
pub(crate) fn write_fraction(path: &Path, g: &Grid, c: &[f64]) -> Result<(), VofError> {
    let mut s = String::from("x,y,dx,dy,c\n");
    for j in 0..g.ny {
        for i in 0..g.nx {
            let value = c[g.c(i, j)];
            if value > 1e-6 && !g.solid[g.c(i, j)] {
                let (x, y) = ((i as f64 + 0.5) * g.dx, (j as f64 + 0.5) * g.dy);
                let _ = writeln!(s, "{x:.6},{y:.6},{:.6},{:.6},{value:.6}", g.dx, g.dy);
            }
        }
    }
    write_file(path, &s)
}

/// Writes `surface_<t>.csv`.
pub(crate) fn write_surface(path: &Path, pts: &[(f64, f64)]) -> Result<(), VofError> {
    let mut s = String::from("x,y\n");
    for (x, y) in pts {
        let _ = writeln!(s, "{x:.6},{y:.6}");
    }
    write_file(path, &s)
}
