//! Plots a column of one or more CSV histories (as written by the `three_point_bending`
//! example) against time, to a PNG.
//!
//!   cargo run --release --example plot_history -- --column deflection_m --scale 1e3 \
//!       --ylabel "bottom-centre y-displacement (mm)" --out examples/figures/tpb.png \
//!       "FE only=fe.csv" "four-point=fp.csv" "surface-centre=sc.csv"
//!
//! Text is drawn with DejaVu Sans, read from /usr/share/fonts (Debian's fonts-dejavu-core);
//! pass another TTF with --font.

use clap::Parser;
use plotters::prelude::*;

#[derive(Parser)]
struct Args {
    /// Column to plot.
    #[arg(long, default_value = "deflection_m")]
    column: String,
    /// Factor applied to the column (e.g. 1e3 for m -> mm).
    #[arg(long, default_value_t = 1.0)]
    scale: f64,
    /// y-axis label.
    #[arg(long, default_value = "deflection (m)")]
    ylabel: String,
    /// Title.
    #[arg(long, default_value = "")]
    title: String,
    /// Output PNG.
    #[arg(long, default_value = "history.png")]
    out: String,
    /// TTF font file for the text.
    #[arg(long, default_value = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")]
    font: String,
    /// Series as label=file.csv, or label=file.csv:column to plot another column than --column.
    series: Vec<String>,
}

fn read(path: &str, column: &str, scale: f64) -> Result<Vec<(f64, f64)>, Box<dyn std::error::Error>> {
    let mut r = csv::Reader::from_path(path)?;
    let headers = r.headers()?.clone();
    let ti = headers.iter().position(|h| h == "time_s").ok_or("no time_s column")?;
    let ci = headers.iter().position(|h| h == column).ok_or_else(|| format!("no column {column} in {path}"))?;
    let mut out = vec![];
    for rec in r.records() {
        let rec = rec?;
        out.push((rec[ti].parse::<f64>()? * 1e3, rec[ci].parse::<f64>()? * scale));
    }
    Ok(out)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let font = std::fs::read(&args.font).map_err(|e| format!("font {}: {e}", args.font))?;
    plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()))
        .map_err(|_| "bad font")?;
    let mut data = vec![];
    for s in &args.series {
        let (label, file) = s.rsplit_once('=').ok_or("series must be label=file.csv")?;
        let (file, column) = file.split_once(':').unwrap_or((file, args.column.as_str()));
        data.push((label.to_string(), read(file, column, args.scale)?));
    }
    let (mut t1, mut y0, mut y1) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for (_, d) in &data {
        for &(t, y) in d {
            t1 = t1.max(t);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    let pad = 0.05 * (y1 - y0).max(1e-30);
    let root = BitMapBackend::new(&args.out, (900, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&args.title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t1, (y0 - pad)..(y1 + pad))?;
    chart.configure_mesh().x_desc("time (ms)").y_desc(&args.ylabel).label_style(("sans-serif", 15)).draw()?;
    let colors = [BLACK, RED, BLUE, GREEN, MAGENTA];
    for (k, (label, d)) in data.iter().enumerate() {
        let c = colors[k % colors.len()];
        chart
            .draw_series(LineSeries::new(d.iter().copied(), c.stroke_width(2)))?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()?;
    root.present()?;
    eprintln!("wrote {}", args.out);
    Ok(())
}
