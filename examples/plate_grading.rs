//! The grading study of the plate mesh: error against element count and wall time for the knobs
//! of `fe_mesh` (largest in-plane size, growth ratio, layers per ply), each on the two closed
//! forms of `tests/suite/plate.rs`:
//!
//! * static: the centre deflection of a simply supported 200 x 2 x 200 mm glass plate under
//!   1 N on a central 2 x 2 mm square, by dynamic relaxation, against Navier's series
//!   (Timoshenko & Woinowsky-Krieger, section 30) in Kirchhoff's theory and with Mindlin's shear
//!   deflection;
//! * dynamic: the first natural frequency of the same plate at 100 mm, simply supported, from
//!   free vibration, against Kirchhoff's 2 pi^2 / a^2 sqrt(D / rho t) and Mindlin's.
//!
//! The 3D solid tends to Mindlin's plate as the mesh is refined (both include the transverse
//! shear Kirchhoff's theory leaves out, 0.1-0.5% here), so the errors against Mindlin are the
//! discretisation's; those against Kirchhoff are what the bounds (2%, 1%) refer to.
//!
//!   cargo run --release --example plate_grading -- --markdown grading.md \
//!       --png examples/figures/plate_grading.png
//!
//! Every point is one run on this machine (2 threads); wall times are of the static run.

use lg_testkit::{plate_theory, plates};

use clap::Parser;
use laminated_glass::scene::{EdgeSupport, Material};
use laminated_glass::solver::Model;
use std::fmt::Write;

#[derive(Parser)]
struct Args {
    /// Also write the table as Markdown to this file.
    #[arg(long)]
    markdown: Option<String>,
    /// Also plot error against element count to this PNG.
    #[arg(long)]
    png: Option<String>,
    /// TTF font for the PNG text.
    #[arg(long, default_value = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")]
    font: String,
}

/// One mesh of the study.
struct Point {
    knob: &'static str,
    label: String,
    layers: u32,
    growth: f64,
    max_size: f64,
}

struct Row {
    knob: &'static str,
    label: String,
    elements: usize,
    /// Against Mindlin.
    static_error: f64,
    /// Against Kirchhoff.
    static_kirchhoff: f64,
    static_wall: f64,
    /// Against Mindlin.
    frequency_error: f64,
    /// Against Kirchhoff.
    frequency_kirchhoff: f64,
}

const HEADER: &str = "| knob | mesh | FE elements | static: vs Mindlin | vs Kirchhoff | wall s | frequency: vs Mindlin | vs Kirchhoff |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |";

fn line(r: &Row) -> String {
    format!(
        "| {} | {} | {} | {:+.3}% | {:+.3}% | {:.1} | {:+.3}% | {:+.3}% |",
        r.knob,
        r.label,
        r.elements,
        100.0 * r.static_error,
        100.0 * r.static_kirchhoff,
        r.static_wall,
        100.0 * r.frequency_error,
        100.0 * r.frequency_kirchhoff
    )
}

fn main() {
    let args = Args::parse();
    let mm = 1e-3;
    // the defaults (2 layers, growth 1.2, max 8 mm) once, then one knob at a time
    let mut points =
        vec![Point { knob: "default", label: "default".into(), layers: 2, growth: 1.2, max_size: 8.0 * mm }];
    for max in [32.0, 16.0, 4.0, 2.0] {
        points.push(Point {
            knob: "max_size",
            label: format!("max {max} mm"),
            layers: 2,
            growth: 1.2,
            max_size: max * mm,
        });
    }
    for g in [1.1, 1.5, 2.0] {
        points.push(Point { knob: "growth", label: format!("growth {g}"), layers: 2, growth: g, max_size: 8.0 * mm });
    }
    for l in [1, 3, 4] {
        points.push(Point { knob: "layers", label: format!("{l} layers"), layers: l, growth: 1.2, max_size: 8.0 * mm });
    }
    let glass = Material::GLASS;
    let (t, c, p) = (2.0 * mm, 2.0 * mm, 1.0);
    let d = plate_theory::rigidity(glass.youngs_modulus, glass.poissons_ratio, t);
    let mut rows = vec![];
    let g = glass.shear_modulus();
    println!("{HEADER}");
    for pt in &points {
        let mesh = |a: f64| {
            let mut s = plates::plate(a, t, pt.max_size, EdgeSupport::SimplySupported);
            let fe = s.fe_mesh.as_mut().unwrap();
            fe.layers = vec![pt.layers];
            fe.growth = pt.growth;
            s
        };
        // static
        let a = 0.2;
        let exact = plate_theory::navier_centre_deflection(p, a, c, d);
        let mindlin = plate_theory::mindlin_centre_deflection(p, a, c, d, g, t);
        let omega1 = plate_theory::first_frequency(plate_theory::SIMPLY_SUPPORTED_LAMBDA2, a, d, glass.density, t);
        let s = plates::central_load(mesh(a), p, c);
        let elements = Model::new(&s).unwrap().disc.counts.glass_fe;
        let clock = std::time::Instant::now();
        let w = -plates::static_deflection(s, omega1);
        let static_wall = clock.elapsed().as_secs_f64();
        // dynamic
        let a = 0.1;
        let exact_omega = plate_theory::first_frequency(plate_theory::SIMPLY_SUPPORTED_LAMBDA2, a, d, glass.density, t);
        let mindlin_omega = plate_theory::mindlin_first_frequency(a, d, g, glass.density, t);
        let shape = |x: f64, z: f64| (std::f64::consts::PI * x).sin() * (std::f64::consts::PI * z).sin();
        let omega = plates::first_frequency(&mesh(a), shape, exact_omega, 3.0);
        let row = Row {
            knob: pt.knob,
            label: pt.label.clone(),
            elements,
            static_error: w / mindlin - 1.0,
            static_kirchhoff: w / exact - 1.0,
            static_wall,
            frequency_error: omega / mindlin_omega - 1.0,
            frequency_kirchhoff: omega / exact_omega - 1.0,
        };
        println!("{}", line(&row));
        rows.push(row);
    }
    if let Some(path) = &args.markdown {
        let mut md = format!("{HEADER}\n");
        for r in &rows {
            writeln!(md, "{}", line(r)).unwrap();
        }
        std::fs::write(path, md).unwrap();
    }
    if let Some(path) = &args.png {
        chart(&rows, path, &args.font).unwrap();
        println!("wrote {path}");
    }
}

fn chart(rows: &[Row], path: &str, font: &str) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let font = std::fs::read(font).map_err(|e| format!("font {font}: {e}"))?;
    plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()))
        .map_err(|_| "bad font")?;
    let root = BitMapBackend::new(path, (1200, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Simply supported glass plate, graded mesh: error against Mindlin's plate (static: dots, frequency: triangles)",
        ("sans-serif", 17),
    )?;
    let panels = root.split_evenly((1, 2));
    let errors = rows.iter().flat_map(|r| [r.static_error, r.frequency_error]);
    let (e_lo, e_hi) = errors.fold((0.0f64, 0.0f64), |(lo, hi), e| (lo.min(e), hi.max(e)));
    let knobs = ["max_size", "growth", "layers"];
    let colors = [BLUE, RED, GREEN];
    let default = rows.iter().find(|r| r.knob == "default");
    for (panel, (x_of, x_desc)) in panels.iter().zip([
        (&(|r: &Row| r.elements as f64) as &dyn Fn(&Row) -> f64, "FE elements (200 mm plate)"),
        (&|r: &Row| r.static_wall, "wall s of the static run"),
    ]) {
        let (x_lo, x_hi) = rows.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(x_of(r)), hi.max(x_of(r))));
        let mut c = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((x_lo * 0.8..x_hi * 1.3).log_scale(), (100.0 * e_lo - 0.1)..(100.0 * e_hi + 0.1))?;
        c.configure_mesh().x_desc(x_desc).y_desc("error, %").label_style(("sans-serif", 13)).draw()?;
        for (knob, color) in knobs.iter().zip(colors) {
            let mut mine: Vec<&Row> = rows.iter().filter(|r| r.knob == *knob).chain(default).collect();
            mine.sort_by(|a, b| x_of(a).total_cmp(&x_of(b)));
            for (err, frequency) in
                [(&(|r: &Row| r.static_error) as &dyn Fn(&Row) -> f64, false), (&|r: &Row| r.frequency_error, true)]
            {
                let pts: Vec<(f64, f64)> = mine.iter().map(|r| (x_of(r), 100.0 * err(r))).collect();
                let style = color.mix(if frequency { 0.45 } else { 0.9 });
                let series = c.draw_series(LineSeries::new(pts.clone(), style.stroke_width(2)))?;
                if !frequency {
                    series
                        .label(*knob)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
                    c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, style.filled())))?;
                } else {
                    c.draw_series(pts.iter().map(|&p| TriangleMarker::new(p, 5, style.filled())))?;
                }
            }
            for r in mine.iter().filter(|r| r.knob != "default") {
                c.draw_series(std::iter::once(Text::new(
                    r.label.clone(),
                    (x_of(r) * 1.03, 100.0 * r.static_error + 0.03),
                    ("sans-serif", 11),
                )))?;
            }
        }
        if let Some(d) = default {
            c.draw_series(std::iter::once(Text::new(
                "default",
                (x_of(d) * 1.03, 100.0 * d.static_error - 0.06),
                ("sans-serif", 12),
            )))?;
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()?;
    }
    root.present()?;
    Ok(())
}
