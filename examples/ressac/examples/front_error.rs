//! The dam-break front error of any code's front history, with the metric of the validation
//! (arrival times at the Martin & Moyce (1952) stations, RMS raw and after the best constant
//! shift, in units of `sqrt(2 g / a)`), so that another code's run is scored exactly as
//! Ressac's own.
//!
//! ```text
//! cargo run --release -p ressac-examples --example front_error -- FILE.csv [FILE.csv ...]
//! ```
//!
//! Each file is a CSV with a header holding `t` and `x_front` (a run folder's `gauges.csv`,
//! or a peer code's front written in those columns): the front of the dam break of
//! `examples/scenes/dam_break.toml` (column a = 0.146 m, tank 4a wide), in metres.

use ressac_examples::metrics::{front_error, GaugeTable};
use std::path::Path;

fn main() {
    let (a, g, tank_width) = (0.146, 9.81, 4.0 * 0.146);
    println!("| file | stations reached | front RMS raw | front RMS shifted | shift |");
    println!("|---|---|---|---|---|");
    let files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        eprintln!("usage: front_error FILE.csv [FILE.csv ...] (columns t, x_front)");
        std::process::exit(2);
    }
    for file in files {
        let front =
            GaugeTable::read(Path::new(&file)).and_then(|table| table.required_series("x_front"));
        let front = match front {
            Ok(series) => series,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(2);
            }
        };
        match front_error(&front, a, g, tank_width) {
            Some(e) => println!(
                "| {file} | {} of {} | {:.4} | {:.4} | {:+.4} |",
                e.reached, e.stations, e.raw, e.shifted, e.shift
            ),
            None => println!("| {file} | 0 | – | – | – |"),
        }
    }
}
