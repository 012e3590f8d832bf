//! Error metrics computed from a run folder's `gauges.csv`, the same for SPH and VOF runs
//! (definitions in the reference cases document, repeated here):
//!
//! - Dam-break front: for each Martin & Moyce (1952) Table 2 station `Z_i = x_front/a`
//!   inside the tank (`Z_i < 4`), the simulated arrival time is the first time the gauge
//!   `x_front` reaches `Z_i a` (linear interpolation between gauge rows), in units of
//!   `T = t sqrt(2g/a)`. The raw error is the RMS of `T_sim − T_exp`; the shifted error is
//!   the RMS after removing the best constant shift (the mean difference), which absorbs the
//!   gate-opening delay of the experiment.

use std::path::Path;

/// Martin & Moyce (1952) Table 2 as stored in `data/mm1952_front_table2.csv` (with its
/// source line).
pub const MARTIN_MOYCE_CSV: &str = include_str!("../data/mm1952_front_table2.csv");
/// Koshizuka & Oka (1996) front, as stored in `data/ko1996_front_pysph.csv`.
pub const KOSHIZUKA_OKA_CSV: &str = include_str!("../data/ko1996_front_pysph.csv");

/// `(Z, T)` pairs of a CSV whose first data columns are named in `z_column` and `t_column`.
pub fn read_front_data(csv: &str, z_column: &str, t_column: &str) -> Vec<(f64, f64)> {
    let mut lines = csv
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let zi = header.iter().position(|h| *h == z_column);
    let ti = header.iter().position(|h| *h == t_column);
    let (Some(zi), Some(ti)) = (zi, ti) else {
        return Vec::new();
    };
    lines
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((
                f.get(zi)?.trim().parse().ok()?,
                f.get(ti)?.trim().parse().ok()?,
            ))
        })
        .collect()
}

/// Martin & Moyce Table 2 stations `(Z, T)`.
pub fn martin_moyce() -> Vec<(f64, f64)> {
    read_front_data(MARTIN_MOYCE_CSV, "Z", "T_ocellaris")
}

/// Koshizuka & Oka front points `(Z, T)`.
pub fn koshizuka_oka() -> Vec<(f64, f64)> {
    read_front_data(KOSHIZUKA_OKA_CSV, "Z", "T")
}

/// The columns of a `gauges.csv`.
#[derive(Clone, Debug, Default)]
pub struct GaugeTable {
    /// Column names (the first is `t`).
    pub columns: Vec<String>,
    /// Rows; empty cells are `None`.
    pub rows: Vec<Vec<Option<f64>>>,
}

impl GaugeTable {
    /// Reads a `gauges.csv`.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Self::parse(&text))
    }

    /// Parses CSV text.
    pub fn parse(text: &str) -> Self {
        let mut lines = text.lines();
        let columns = lines
            .next()
            .unwrap_or("")
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows = lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split(',').map(|c| c.trim().parse::<f64>().ok()).collect())
            .collect();
        Self { columns, rows }
    }

    /// `(t, value)` of a column, skipping empty cells.
    pub fn series(&self, name: &str) -> Vec<(f64, f64)> {
        let Some(k) = self.columns.iter().position(|c| c == name) else {
            return Vec::new();
        };
        self.rows
            .iter()
            .filter_map(|r| Some((r.first().copied().flatten()?, r.get(k).copied().flatten()?)))
            .collect()
    }
}

/// The front error of a dam-break run against Martin & Moyce.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FrontError {
    /// RMS of `T_sim − T_exp` over the stations reached, T units.
    pub raw: f64,
    /// RMS after the best constant shift, T units.
    pub shifted: f64,
    /// The best shift (mean of `T_sim − T_exp`), T units; negative: the simulation is early.
    pub shift: f64,
    /// Stations inside the tank.
    pub stations: usize,
    /// Stations the simulated front reached.
    pub reached: usize,
    /// `(Z, T_exp, T_sim)` per station reached.
    pub arrivals: Vec<(f64, f64, f64)>,
}

/// First time `series` (increasing in t) reaches `level`, interpolated linearly.
pub fn first_crossing(series: &[(f64, f64)], level: f64) -> Option<f64> {
    if let Some(&(t0, x0)) = series.first() {
        if x0 >= level {
            return Some(t0);
        }
    }
    series.windows(2).find_map(|w| {
        let ((t0, x0), (t1, x1)) = (w[0], w[1]);
        (x0 < level && x1 >= level).then(|| t0 + (level - x0) / (x1 - x0) * (t1 - t0))
    })
}

/// Front arrival-time error of the `x_front` series for column width `a` (m), gravity `g`
/// and tank width `4a` (stations with Z ≥ tank width / a are outside).
pub fn front_error(x_front: &[(f64, f64)], a: f64, g: f64, tank_width: f64) -> Option<FrontError> {
    let scale = (2.0 * g / a).sqrt();
    let stations: Vec<(f64, f64)> = martin_moyce()
        .into_iter()
        .filter(|(z, _)| z * a < tank_width - 1e-9)
        .collect();
    let arrivals: Vec<(f64, f64, f64)> = stations
        .iter()
        .filter_map(|&(z, t_exp)| first_crossing(x_front, z * a).map(|t| (z, t_exp, t * scale)))
        .collect();
    if arrivals.is_empty() {
        return None;
    }
    let n = arrivals.len() as f64;
    let diffs: Vec<f64> = arrivals.iter().map(|(_, e, s)| s - e).collect();
    let raw = (diffs.iter().map(|d| d * d).sum::<f64>() / n).sqrt();
    let shift = diffs.iter().sum::<f64>() / n;
    let shifted = (diffs.iter().map(|d| (d - shift) * (d - shift)).sum::<f64>() / n).sqrt();
    Some(FrontError {
        raw,
        shifted,
        shift,
        stations: stations.len(),
        reached: arrivals.len(),
        arrivals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_files_parse_with_their_stations() {
        let mm = martin_moyce();
        assert_eq!(mm.len(), 15);
        assert_eq!(mm[0], (1.11, 0.41));
        assert_eq!(mm[14], (4.11, 3.33));
        assert_eq!(koshizuka_oka().len(), 9);
    }

    #[test]
    fn a_front_that_follows_the_data_has_zero_error_and_a_shifted_one_only_shift() {
        let (a, g): (f64, f64) = (0.146, 9.81);
        let scale = (2.0 * g / a).sqrt();
        // A piecewise-linear front through the Martin & Moyce points, sampled finely.
        let mut pts = vec![(1.0, 0.0)]; // (Z, T): the column face at T = 0
        pts.extend(martin_moyce());
        let series: Vec<(f64, f64)> = (0..4000)
            .map(|k| {
                let tt = k as f64 * 0.001;
                let z = pts
                    .windows(2)
                    .find(|w| tt >= w[0].1 && tt <= w[1].1)
                    .map(|w| w[0].0 + (tt - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0))
                    .unwrap_or(4.2);
                (tt / scale, z * a)
            })
            .collect();
        let e = front_error(&series, a, g, 4.0 * a).unwrap();
        assert_eq!(e.stations, 14);
        assert_eq!(e.reached, 14);
        assert!(e.raw < 1e-2, "raw {}", e.raw);
        let late: Vec<(f64, f64)> = series.iter().map(|&(t, x)| (t + 0.2 / scale, x)).collect();
        let e = front_error(&late, a, g, 4.0 * a).unwrap();
        assert!((e.raw - 0.2).abs() < 1e-2, "raw {}", e.raw);
        assert!((e.shift - 0.2).abs() < 1e-2);
        assert!(e.shifted < 1e-2);
    }
}
