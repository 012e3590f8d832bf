//! Run-folder files: `gauges.csv`, `surface_<t>.csv`, VTK image data (`.vti`) and the `.pvd`
//! collection that ParaView opens as a time series.
//!
//! Every file but the streamed CSV files is written whole to a temporary name in the same
//! folder (`.tmp-<name>`) and then renamed into place, so that a killed run or a failed write
//! never leaves a truncated file under its final name (nor lists one in `vof.pvd`). The
//! streamed CSV files (`gauges.csv`, `air_pocket.csv`) are written one whole row at a time;
//! a row that cannot be written whole is cut off again, so they always end with a whole row.
//! A write error names the file and the system's reason.
//!
//! The `.vti` files are VTK XML ImageData with ASCII cell data: `volume_fraction`,
//! `pressure` (Pa), `velocity` (cell-centred mean of the face velocities, m/s, 3 components
//! with z = 0) and `solid` (1 in obstacle cells). The grid origin is the tank's bottom-left
//! inner corner and the spacing is (dx, dy, 1).

use std::fmt::Write as _;
use std::fs::File;
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::grid::Grid;
use crate::VofError;

/// The error of a failed write of `path`.
pub(crate) fn io_err(path: &Path, e: std::io::Error) -> VofError {
    VofError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `text` to `path` through a temporary file in the same folder (`.tmp-<name>`) that
/// is renamed into place once it is written whole; on failure the temporary file is removed
/// and the error names `path`.
pub(crate) fn write_file(path: &Path, text: &str) -> Result<(), VofError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".tmp-{name}"));
    let written = std::fs::write(&temporary, text).and_then(|()| std::fs::rename(&temporary, path));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        io_err(path, e)
    })
}

/// Deletes the files an earlier VOF run wrote into `dir` (gauges, air pocket, summary, VTK
/// series, surface and fraction profiles, temporaries), so that the folder holds one run
/// only. Other files are left alone.
pub(crate) fn clear_run_outputs(dir: &Path) -> Result<(), VofError> {
    let entries = std::fs::read_dir(dir).map_err(|e| io_err(dir, e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let stale = matches!(
            name.as_str(),
            "gauges.csv" | "air_pocket.csv" | "summary.json" | "vof.pvd"
        ) || name.starts_with(".tmp-")
            || (name.starts_with("vof_") && name.ends_with(".vti"))
            || ((name.starts_with("surface_") || name.starts_with("fraction_"))
                && name.ends_with(".csv"));
        if stale && entry.path().is_file() {
            std::fs::remove_file(entry.path()).map_err(|e| io_err(&entry.path(), e))?;
        }
    }
    Ok(())
}

/// A CSV file with a fixed header, written one whole row at a time (unbuffered, so every row
/// is in the file when [`Csv::line`] returns).
pub(crate) struct Csv {
    file: File,
    path: PathBuf,
    /// The length of the rows written whole so far, bytes.
    whole_length: u64,
}

impl Csv {
    /// Creates (or truncates) `path` and writes the header.
    pub fn create(path: &Path, header: &str) -> Result<Self, VofError> {
        let file = File::create(path).map_err(|e| io_err(path, e))?;
        let mut csv = Csv {
            file,
            path: path.to_path_buf(),
            whole_length: 0,
        };
        csv.line(header)?;
        Ok(csv)
    }

    /// Appends one row; a row that cannot be written whole (a full disk, a file size limit)
    /// is cut off again, so that the file still ends with a whole row.
    pub fn line(&mut self, s: &str) -> Result<(), VofError> {
        let row = format!("{s}\n");
        if let Err(e) = self.file.write_all(row.as_bytes()) {
            let _ = self.file.set_len(self.whole_length);
            let _ = self.file.seek(SeekFrom::Start(self.whole_length));
            return Err(io_err(&self.path, e));
        }
        self.whole_length += row.len() as u64;
        Ok(())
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
