//! Reading a run folder's `gauges.csv` back: the columns and rows, and one column as a
//! time series. Empty cells (a quantity that did not exist at that time) are `None`.

use std::path::Path;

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
