//! Compares CSV histories written by the `three_point_bending` example against the first one:
//! peak deflection, RMS deviation of the deflection, peak von Mises stress and its ratio.
//!
//!   cargo run --release --example compare_histories -- fe.csv four_point.csv surface_center.csv

use std::error::Error;

fn column(path: &str, name: &str) -> Result<Vec<f64>, Box<dyn Error>> {
    let mut r = csv::Reader::from_path(path)?;
    let i = r.headers()?.iter().position(|h| h == name).ok_or_else(|| format!("{path}: no column {name}"))?;
    r.records().map(|rec| Ok(rec?[i].parse::<f64>()?)).collect()
}

fn main() -> Result<(), Box<dyn Error>> {
    let files: Vec<String> = std::env::args().skip(1).collect();
    let first = files.first().ok_or("usage: compare_histories REFERENCE.csv OTHER.csv ...")?;
    let (d0, s0) = (column(first, "deflection_m")?, column(first, "von_mises_Pa")?);
    let peak_s0 = s0.iter().copied().fold(0.0, f64::max);
    println!("| file | min deflection (m) | RMS deviation from {first} (m) | peak von Mises (Pa) | ratio |");
    println!("|---|---|---|---|---|");
    for f in &files {
        let (d, s) = (column(f, "deflection_m")?, column(f, "von_mises_Pa")?);
        let n = d.len().min(d0.len());
        let rms = (d.iter().zip(&d0).take(n).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n as f64).sqrt();
        let peak_s = s.iter().copied().fold(0.0, f64::max);
        let min_d = d.iter().copied().fold(f64::INFINITY, f64::min);
        println!("| {f} | {min_d:.4e} | {rms:.3e} | {peak_s:.4e} | {:.4} |", peak_s / peak_s0);
    }
    Ok(())
}
