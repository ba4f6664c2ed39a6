//! The fracture part of the study: the three-point bending beam of section 4.2 (1 kg at
//! 3.13 m/s, cohesive fracture, 0-160 us) at DE radii r = 1, 1/2 and 1/3 mm against the finest
//! affordable run (r = 1/4 mm). A crack's onset falls on one stress peak or the next, so a run's
//! figures are not the answer: each r is run at five step fractions (0.5, 0.45, 0.4, 0.35, 0.3
//! of the measured limit: other step sequences, other round-off), r = 1/2 mm also with the
//! baseline instruction set (other summation order), and the table gives each figure's spread
//! over them beside the finest run's (two step fractions). Figures: the first bond onset's time
//! and its distance from the symmetry plane x = 100 mm, the time damage first spans the beam, the
//! main crack's distance from the plane (a crack and its mirror image are one answer) and the
//! energy fracture dissipated by 160 us.

use super::measured;
use laminated_glass::scene::{Accuracy, Scene};
use laminated_glass::solver::Model;
use std::fmt::Write as _;

const MM: f64 = 1e-3;
const END: f64 = 160e-6;
const PLANE: f64 = 100.0 * MM;

/// One run.
struct Run {
    r: f64,
    safety: f64,
    isa: String,
    onset: f64,
    onset_from_plane: f64,
    through: f64,
    main_from_plane: f64,
    fracture_energy: f64,
    wall: f64,
    steps: u64,
    peak_bytes: usize,
    estimated: f64,
    measured: f64,
}

fn run(r: f64, safety: f64, isa: Option<&str>) -> Run {
    // the instruction set is read when a model is built (none asked: the host's widest)
    match isa {
        Some(isa) => std::env::set_var("LAMINATED_GLASS_ISA", isa),
        None => std::env::remove_var("LAMINATED_GLASS_ISA"),
    }
    let mut s = Scene::preset("three_point_bending_fracture").expect("preset");
    s.de_radius = r;
    s.time_step_safety = safety;
    let ((m, step_wall), wall, bytes) = measured(|| {
        let mut m = Model::new(&s).expect("valid scene");
        m.set_threads(1).expect("threads");
        let clock = std::time::Instant::now();
        m.advance_to(END);
        let step_wall = clock.elapsed().as_secs_f64();
        // the energies are evaluated at the end only
        m.step_with_energy();
        (m, step_wall)
    });
    std::env::remove_var("LAMINATED_GLASS_ISA");
    let p = &m.crack_report().expect("fracture is on")[0];
    let nan = f64::NAN;
    Run {
        r,
        safety,
        isa: format!("{:?}", m.disc.hexes.schedule.isa.expect("a schedule")),
        onset: p.onset_time.unwrap_or(nan),
        onset_from_plane: p.onset_position.map_or(nan, |x| (x[0] - PLANE).abs()),
        through: p.through_time.unwrap_or(nan),
        main_from_plane: p.main_crack_x.map_or(nan, |x| (x - PLANE).abs()),
        fracture_energy: m.state.energy.fracture,
        wall,
        steps: m.state.steps,
        peak_bytes: bytes,
        estimated: m.estimated_cost(),
        measured: step_wall / END,
    }
}

/// The radii of `runs`, each once, in the order they first appear.
fn radii_of(runs: &[Run]) -> Vec<f64> {
    let mut rs: Vec<f64> = vec![];
    for x in runs {
        if !rs.contains(&x.r) {
            rs.push(x.r);
        }
    }
    rs
}

/// The run that is the preset at `level` (its radius by `Scene::at_accuracy`, its step fraction,
/// the host's instruction set), if the study made it.
fn at_level(runs: &[Run], level: Accuracy) -> Option<&Run> {
    let s = Scene::preset("three_point_bending_fracture").expect("preset").at_accuracy(level);
    runs.iter()
        .find(|x| (x.r / s.de_radius - 1.0).abs() < 1e-9 && x.safety == s.time_step_safety && x.isa != "Baseline")
}

/// The `accuracy` levels' runs: their figures, the onset against `converged`'s, the wall time.
fn level_table(runs: &[Run]) -> String {
    let mut md = String::from("\n| fracture: accuracy | r mm | onset us | onset against converged | through us | main crack from plane mm | fracture energy J | wall s |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    let converged = at_level(runs, Accuracy::Converged);
    for a in Accuracy::ALL {
        if let Some(x) = at_level(runs, a) {
            writeln!(
                md,
                "| {} | {:.3} | {:.1} | {} | {:.1} | {:.1} | {:.4e} | {:.1} |",
                a.name(),
                x.r / MM,
                x.onset * 1e6,
                converged.map_or("-".into(), |c| format!("{:+.1}%", 100.0 * (x.onset / c.onset - 1.0))),
                x.through * 1e6,
                x.main_from_plane / MM,
                x.fracture_energy,
                x.wall
            )
            .unwrap();
        }
    }
    if let (Some(d), Some(c)) = (at_level(runs, Accuracy::Draft), converged) {
        writeln!(md, "\nconverged / draft: {:.0} x the wall time (one thread each)", c.wall / d.wall).unwrap();
    }
    md
}

/// min-max of a figure over runs, in `unit`.
fn spread(runs: &[&Run], f: impl Fn(&Run) -> f64, unit: f64, digits: usize) -> String {
    let (lo, hi) = runs.iter().map(|r| f(r)).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo == hi {
        format!("{:.*}", digits, lo / unit)
    } else {
        format!("{:.*}-{:.*}", digits, lo / unit, digits, hi / unit)
    }
}

/// Runs the study; prints and returns its Markdown, writes its CSV and PNG.
/// The runs of a CSV this study wrote (`--replot-fracture`: the table and the plot again without
/// running).
fn read_csv(path: &str) -> Vec<Run> {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    r.records()
        .map(|rec| {
            let rec = rec.expect("a CSV record");
            let f = |i: usize| rec[i].parse::<f64>().unwrap_or_else(|e| panic!("{path}: column {i}: {e}"));
            Run {
                r: f(0),
                safety: f(1),
                isa: rec[2].to_string(),
                onset: f(3),
                onset_from_plane: f(4),
                through: f(5),
                main_from_plane: f(6),
                fracture_energy: f(7),
                steps: f(8) as u64,
                wall: f(9),
                peak_bytes: f(10) as usize,
                estimated: f(11),
                measured: f(12),
            }
        })
        .collect()
}

pub fn study(quick: bool, replot: Option<&str>, csv: Option<&str>, png_dir: Option<&str>, font: &str) -> String {
    let safeties = [0.5, 0.45, 0.4, 0.35, 0.3];
    let mut plan: Vec<(f64, f64, Option<&str>)> = vec![];
    let radii: &[f64] = if quick { &[1.0] } else { &[1.0, 0.5, 1.0 / 3.0] };
    for &r in radii {
        for &f in if quick { &safeties[..2] } else { &safeties[..] } {
            plan.push((r * MM, f, None));
        }
    }
    if !quick {
        plan.push((0.5 * MM, 0.5, Some("baseline")));
    }
    let finest_r = if quick { 0.5 * MM } else { 0.25 * MM };
    for f in [0.5, 0.4] {
        plan.push((finest_r, f, None));
    }
    println!("## fracture: three-point bending, 0-160 us\n");
    println!("| r mm | step fraction | ISA | onset us | onset from plane mm | through us | main crack from plane mm | fracture J | steps | wall s | peak MB | estimated s/s | measured s/s |");
    println!("| ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    // each run's row as it finishes (a full study runs for half an hour)
    let show = |x: Run| {
        println!(
            "| {:.3} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.4e} | {} | {:.1} | {:.1} | {:.3e} | {:.3e} |",
            x.r / MM,
            x.safety,
            x.isa,
            x.onset * 1e6,
            x.onset_from_plane / MM,
            x.through * 1e6,
            x.main_from_plane / MM,
            x.fracture_energy,
            x.steps,
            x.wall,
            x.peak_bytes as f64 / 1e6,
            x.estimated,
            x.measured
        );
        x
    };
    let runs: Vec<Run> = match replot {
        Some(path) => read_csv(path).into_iter().map(show).collect(),
        None => plan.into_iter().map(|(r, f, isa)| show(run(r, f, isa))).collect(),
    };
    // per r: the spread of each figure over its runs
    let mut md = String::from("### fracture\n\nThree-point bending (section 4.2), 0-160 us; each figure's range over the runs of one r (step fractions 0.5-0.3, at r = 1/2 mm also the baseline instruction set; the finest r at 0.5 and 0.4).\n\n| r mm | runs | onset us | onset from plane mm | through us | main crack from plane mm | fracture energy J | wall s per run |\n| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    let rs = radii_of(&runs);
    for r in &rs {
        let mine: Vec<&Run> = runs.iter().filter(|x| x.r == *r).collect();
        writeln!(
            md,
            "| {:.3} | {} | {} | {} | {} | {} | {} | {} |",
            r / MM,
            mine.len(),
            spread(&mine, |x| x.onset, 1e-6, 1),
            spread(&mine, |x| x.onset_from_plane, MM, 1),
            spread(&mine, |x| x.through, 1e-6, 1),
            spread(&mine, |x| x.main_from_plane, MM, 1),
            spread(&mine, |x| x.fracture_energy, 1.0, 4),
            spread(&mine, |x| x.wall, 1.0, 1),
        )
        .unwrap();
    }
    md += &level_table(&runs);
    println!("\n{md}");
    if let Some(prefix) = csv {
        let path = format!("{prefix}_fracture.csv");
        let mut w = csv::Writer::from_path(&path).expect("writable CSV");
        w.write_record([
            "r_m",
            "step_fraction",
            "isa",
            "onset_s",
            "onset_from_plane_m",
            "through_s",
            "main_crack_from_plane_m",
            "fracture_energy_j",
            "steps",
            "wall_s",
            "peak_bytes",
            "estimated_cost",
            "measured_cost",
        ])
        .unwrap();
        for x in &runs {
            w.write_record([
                format!("{:e}", x.r),
                x.safety.to_string(),
                x.isa.to_string(),
                format!("{:e}", x.onset),
                format!("{:e}", x.onset_from_plane),
                format!("{:e}", x.through),
                format!("{:e}", x.main_from_plane),
                format!("{:e}", x.fracture_energy),
                x.steps.to_string(),
                format!("{:.3}", x.wall),
                x.peak_bytes.to_string(),
                format!("{:e}", x.estimated),
                format!("{:e}", x.measured),
            ])
            .unwrap();
        }
        w.flush().unwrap();
        println!("wrote {path}");
    }
    if let Some(dir) = png_dir {
        let path = format!("{dir}/accuracy_cost_fracture.png");
        let finest = runs.iter().map(|x| x.r).fold(f64::INFINITY, f64::min);
        chart(&runs, finest, &path, font).expect("PNG");
        println!("wrote {path}");
    }
    md
}

/// Onset and through times against wall time, every run a point, coloured by r; the finest
/// run's ranges shaded.
fn chart(runs: &[Run], finest: f64, path: &str, font: &str) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let font = std::fs::read(font).map_err(|e| format!("font {font}: {e}"))?;
    plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()))
        .map_err(|_| "bad font")?;
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let (w_lo, w_hi) = runs.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(r.wall), hi.max(r.wall)));
    let times = runs.iter().flat_map(|r| [r.onset, r.through]).filter(|t| t.is_finite());
    let (t_lo, t_hi) = times.fold((f64::INFINITY, 0.0f64), |(lo, hi), t| (lo.min(t), hi.max(t)));
    let mut c = ChartBuilder::on(&root)
        .caption(
            "three-point bending fracture: onset (dots) and through (triangles) times against wall time",
            ("sans-serif", 18),
        )
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d((w_lo * 0.7..w_hi * 1.5).log_scale(), (t_lo * 1e6 - 10.0)..(t_hi * 1e6 + 10.0))?;
    c.configure_mesh()
        .x_desc("wall s of a run (one thread)")
        .y_desc("time, us")
        .light_line_style(WHITE)
        .label_style(("sans-serif", 13))
        .draw()?;
    // the finest run's ranges
    for f in [|r: &Run| r.onset, |r: &Run| r.through] {
        let fine: Vec<f64> = runs.iter().filter(|r| r.r == finest).map(f).collect();
        let (lo, hi) = fine.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        c.draw_series(std::iter::once(Rectangle::new(
            [(w_lo * 0.7, lo * 1e6 - 0.5), (w_hi * 1.5, hi * 1e6 + 0.5)],
            BLACK.mix(0.12).filled(),
        )))?;
    }
    let rs = radii_of(runs);
    for (i, r) in rs.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let mine: Vec<&Run> = runs.iter().filter(|x| x.r == *r).collect();
        c.draw_series(mine.iter().map(|x| Circle::new((x.wall, x.onset * 1e6), 5, color.filled())))?
            .label(format!("r = {:.3} mm", r / MM))
            .legend(move |(x, y)| Circle::new((x + 9, y), 5, color.filled()));
        c.draw_series(mine.iter().map(|x| TriangleMarker::new((x.wall, x.through * 1e6), 6, color.filled())))?;
    }
    // the accuracy levels' runs: a square around the onset, the level's name beside it
    let red = RGBColor(200, 0, 0);
    let marked: Vec<(Accuracy, &Run)> =
        Accuracy::ALL.iter().filter_map(|&a| at_level(runs, a).map(|x| (a, x))).collect();
    c.draw_series(marked.iter().map(|(a, x)| {
        EmptyElement::at((x.wall, x.onset * 1e6))
            + Rectangle::new([(-10, -10), (10, 10)], red.stroke_width(3))
            + Text::new(a.name(), (-24, 14), ("sans-serif", 14).into_font().color(&red))
    }))?
    .label("accuracy levels (onset)")
    .legend(move |(x, y)| Rectangle::new([(x + 2, y - 6), (x + 14, y + 6)], red.stroke_width(3)));
    c.configure_series_labels()
        .position(SeriesLabelPosition::MiddleRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()?;
    root.present()?;
    Ok(())
}
