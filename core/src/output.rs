//! The run folder: `gauges.csv`, `surface_<t>.csv`, `summary.json` and a `.pvd` series of
//! `.vtp` particle files that ParaView opens (File → Open → `particles.pvd`).

use crate::error::Error;
use crate::gauges::SurfacePoint;
use crate::particles::Particles;
use crate::summary::Summary;
use crate::vector::Vector;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, IOBuffer, PolyDataPiece, Version, VertexNumbers, Vtk,
};

/// Writer of one run folder.
pub struct RunFolder {
    dir: PathBuf,
    gauges: BufWriter<File>,
    vtk_entries: Vec<(f64, String)>,
}

impl RunFolder {
    /// Creates the folder (and parents) and the gauge file with its header.
    pub fn create(dir: &Path, columns: &[String]) -> Result<Self, Error> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        clear_run_outputs(dir)?;
        let path = dir.join("gauges.csv");
        let file = File::create(&path).map_err(|e| Error::io(&path, e))?;
        let mut gauges = BufWriter::new(file);
        let mut header = String::from("t");
        for c in columns {
            header.push(',');
            header.push_str(c);
        }
        writeln!(gauges, "{header}").map_err(|e| Error::io(&path, e))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            gauges,
            vtk_entries: Vec::new(),
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Appends one gauge row; `None` values are left empty.
    pub fn gauge_row(&mut self, t: f64, values: &[Option<f64>]) -> Result<(), Error> {
        let mut line = format!("{t:.6}");
        for v in values {
            line.push(',');
            if let Some(v) = v {
                line.push_str(&format!("{v:.8e}"));
            }
        }
        writeln!(self.gauges, "{line}").map_err(|e| Error::io(&self.dir.join("gauges.csv"), e))
    }

    /// Flushes the gauge file (so a stopped run keeps what it measured).
    pub fn flush(&mut self) -> Result<(), Error> {
        self.gauges
            .flush()
            .map_err(|e| Error::io(&self.dir.join("gauges.csv"), e))
    }

    /// Writes `surface_<t>.csv` (t with two decimals): every coordinate of each free-surface
    /// point (`x,y` in 2D, `x,y,z` in 3D, the last one vertical) and `detached` (1 for a
    /// drop or splash that touches no wall).
    pub fn surface<V: Vector>(&self, t: f64, points: &[SurfacePoint<V>]) -> Result<(), Error> {
        let path = self.dir.join(format!("surface_{t:.2}.csv"));
        let mut text = String::from(if V::DIM == 2 {
            "x,y,detached\n"
        } else {
            "x,y,z,detached\n"
        });
        for point in points {
            for a in 0..V::DIM {
                text.push_str(&format!("{:.6e},", point.position.component(a)));
            }
            text.push_str(if point.detached { "1\n" } else { "0\n" });
        }
        write_atomically(&path, |tmp| {
            std::fs::write(tmp, text).map_err(|e| Error::io(tmp, e))
        })
    }

    /// Writes `fluid_<t>.csv` (t with two decimals): every coordinate of each fluid particle
    /// (tank frame) and its pressure, Pa.
    pub fn fluid<V: Vector>(&self, t: f64, positions: &[V], pressure: &[f64]) -> Result<(), Error> {
        let path = self.dir.join(format!("fluid_{t:.2}.csv"));
        let mut text = String::from(if V::DIM == 2 {
            "x,y,pressure\n"
        } else {
            "x,y,z,pressure\n"
        });
        for (x, p) in positions.iter().zip(pressure) {
            for a in 0..V::DIM {
                text.push_str(&format!("{:.6e},", x.component(a)));
            }
            text.push_str(&format!("{p:.6e}\n"));
        }
        write_atomically(&path, |tmp| {
            std::fs::write(tmp, text).map_err(|e| Error::io(tmp, e))
        })
    }

    /// Writes `summary.json` (keys in alphabetical order, through a JSON value).
    pub fn summary(&self, summary: &Summary) -> Result<(), Error> {
        let path = self.dir.join("summary.json");
        let value = serde_json::to_value(summary).expect("summary serialises");
        let text = serde_json::to_string_pretty(&value).expect("summary serialises");
        write_atomically(&path, |tmp| {
            std::fs::write(tmp, text).map_err(|e| Error::io(tmp, e))
        })
    }

    /// Writes one `.vtp` file of the series and rewrites `particles.pvd`.
    pub fn vtk<V: Vector>(
        &mut self,
        t: f64,
        particles: &Particles<V>,
        fields: &[String],
        include_walls: bool,
    ) -> Result<(), Error> {
        let name = format!("particles_{:05}.vtp", self.vtk_entries.len());
        let count = if include_walls {
            particles.len()
        } else {
            particles.fluid_count
        };
        let indices: Vec<usize> = (0..count).collect();
        write_vtp(&self.dir.join(&name), particles, &indices, fields)?;
        self.vtk_entries.push((t, name));
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (time, file) in &self.vtk_entries {
            pvd.push_str(&format!(
                "    <DataSet timestep=\"{time:.6}\" group=\"\" part=\"0\" file=\"{file}\"/>\n"
            ));
        }
        pvd.push_str("  </Collection>\n</VTKFile>\n");
        let path = self.dir.join("particles.pvd");
        write_atomically(&path, |tmp| {
            std::fs::write(tmp, pvd).map_err(|e| Error::io(tmp, e))
        })
    }
}

/// Writes the particles `indices` with the named fields to a `.vtp` file.
pub fn write_vtp<V: Vector>(
    path: &Path,
    particles: &Particles<V>,
    indices: &[usize],
    fields: &[String],
) -> Result<(), Error> {
    let points: Vec<f64> = indices
        .iter()
        .flat_map(|&i| particles.position[i].to_array3())
        .collect();
    let mut vertices = Vec::with_capacity(indices.len() * 2);
    for k in 0..indices.len() as u32 {
        vertices.push(1);
        vertices.push(k);
    }
    let vector_field = |name: &str, data: &[V]| {
        Attribute::vectors(name).with_data(IOBuffer::F64(
            indices.iter().flat_map(|&i| data[i].to_array3()).collect(),
        ))
    };
    let scalar_field = |name: &str, data: &[f64]| {
        Attribute::scalars(name, 1)
            .with_data(IOBuffer::F64(indices.iter().map(|&i| data[i]).collect()))
    };
    let mut point_data = Vec::new();
    for field in fields {
        point_data.push(match field.as_str() {
            "velocity" => vector_field("velocity", &particles.velocity),
            "acceleration" => vector_field("acceleration", &particles.acceleration),
            "pressure" => scalar_field("pressure", &particles.pressure),
            "density" => scalar_field("density", &particles.density),
            "mass" => scalar_field("mass", &particles.mass),
            "id" => Attribute::scalars("id", 1).with_data(IOBuffer::U32(
                indices.iter().map(|&i| particles.id[i]).collect(),
            )),
            "body" => Attribute::scalars("body", 1).with_data(IOBuffer::I32(
                indices
                    .iter()
                    .map(|&i| {
                        let b = particles.body[i];
                        if b == crate::particles::FLUID_BODY {
                            -1
                        } else {
                            b as i32
                        }
                    })
                    .collect(),
            )),
            _ => continue,
        });
    }
    let piece = PolyDataPiece {
        points: IOBuffer::F64(points),
        verts: Some(VertexNumbers::Legacy {
            num_cells: indices.len() as u32,
            vertices,
        }),
        lines: None,
        polys: None,
        strips: None,
        data: Attributes {
            point: point_data,
            cell: Vec::new(),
        },
    };
    let vtk = Vtk {
        version: Version::Auto,
        title: "ressac particles".into(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::inline(piece),
        file_path: None,
    };
    write_atomically(path, |tmp| vtk.export(tmp).map_err(|e| Error::io(path, e)))
}

/// Writes `path` through a temporary file in the same folder (`.tmp-<name>`, same extension)
/// that is then renamed into place, so that a killed run never leaves a truncated file under
/// the final name.
fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), Error>,
) -> Result<(), Error> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".tmp-{name}"));
    write(&temporary)?;
    std::fs::rename(&temporary, path).map_err(|e| Error::io(path, e))
}

/// Deletes the files an earlier SPH run wrote into `dir` (gauges and own-interval gauges,
/// summary, VTK series, surfaces, fluid snapshots, failure neighbourhood, temporaries), so that the folder holds
/// one run only. Other files are left alone.
pub fn clear_run_outputs(dir: &Path) -> Result<(), Error> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let stale = matches!(
            name.as_str(),
            "gauges.csv" | "summary.json" | "particles.pvd" | "failure_neighbourhood.vtp"
        ) || name.starts_with(".tmp-")
            || (name.starts_with("particles_") && name.ends_with(".vtp"))
            || ((name.starts_with("surface_")
                || name.starts_with("fluid_")
                || name.starts_with("gauge_"))
                && name.ends_with(".csv"));
        if stale && entry.path().is_file() {
            std::fs::remove_file(entry.path()).map_err(|e| Error::io(&entry.path(), e))?;
        }
    }
    Ok(())
}
