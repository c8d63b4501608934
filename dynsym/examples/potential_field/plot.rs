//! The picture: joint angles over the steps (top) and the distances to the goal and to the
//! nearest obstacle (bottom), drawn with `plotters` into an SVG string (no system fonts: the SVG
//! names a generic font family and the viewer draws the text).

use crate::planner::{Run, StepKind};
use plotters::prelude::*;

/// Width and height (px).
const SIZE: (u32, u32) = (960, 720);

/// The SVG of `run` (`title` names its scene), with `reference` (the free-space run) drawn grey
/// in the lower panel for comparison; the random walks shaded.
pub(crate) fn svg<const N: usize>(
    title: &str,
    run: &Run<N>,
    reference: Option<(&str, &Run<N>)>,
) -> Result<String, String> {
    let mut out = String::new();
    draw(&mut out, title, run, reference).map_err(|e| format!("drawing the plot: {e}"))?;
    Ok(out)
}

/// The step ranges `[a, b]` of the random walks (from the configuration a walk leaves to its
/// last step).
fn walks<const N: usize>(run: &Run<N>) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (k, s) in run.trace.iter().enumerate() {
        if s.kind == StepKind::Walk {
            match out.last_mut() {
                Some(last) if last.1 == (k - 1) as f64 => last.1 = k as f64,
                _ => out.push(((k - 1) as f64, k as f64)),
            }
        }
    }
    out
}

fn draw<const N: usize>(
    out: &mut String,
    title: &str,
    run: &Run<N>,
    reference: Option<(&str, &Run<N>)>,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::with_string(out, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let (upper, lower) = root.split_vertically(SIZE.1 / 2);
    let steps = run
        .steps()
        .max(reference.map_or(0, |(_, r)| r.steps()))
        .max(1) as f64;

    // Joint angles.
    let (lo, hi) = run
        .trace
        .iter()
        .flat_map(|s| s.q)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    let pad = 0.05 * (hi - lo).max(0.1);
    let mut chart = ChartBuilder::on(&upper)
        .caption(format!("{title}: joint angles"), ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(32)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..steps, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("step")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc("q (rad)")
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let shade = RGBColor(0, 0, 0).mix(0.08).filled();
    let bands = walks(run);
    chart.draw_series(
        bands
            .iter()
            .map(|&(a, b)| Rectangle::new([(a, lo - pad), (b, hi + pad)], shade)),
    )?;
    for j in 0..N {
        let colour = Palette99::pick(j).to_rgba();
        chart
            .draw_series(LineSeries::new(
                run.trace
                    .iter()
                    .enumerate()
                    .map(|(k, s)| (k as f64, s.q[j])),
                colour.stroke_width(2),
            ))?
            .label(format!("q{}", j + 1))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .draw()?;

    // Distances.
    let finite_max = |r: &Run<N>| {
        r.trace
            .iter()
            .flat_map(|s| [s.task_distance, s.clearance])
            .filter(|x| x.is_finite())
            .fold(0.0, f64::max)
    };
    let top = finite_max(run).max(reference.map_or(0.0, |(_, r)| finite_max(r)));
    let mut chart = ChartBuilder::on(&lower)
        .caption(
            "distance to the goal (largest control-point distance) and to the nearest obstacle",
            ("sans-serif", 16),
        )
        .margin(12)
        .x_label_area_size(32)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..steps, 0.0..(1.05 * top).max(0.01))?;
    chart
        .configure_mesh()
        .x_desc("step")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc("m")
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    chart
        .draw_series(
            bands
                .iter()
                .map(|&(a, b)| Rectangle::new([(a, 0.0), (b, (1.05 * top).max(0.01))], shade)),
        )?
        .label("random walk")
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], shade));
    if let Some((name, r)) = reference {
        let grey = RGBColor(150, 150, 150);
        chart
            .draw_series(LineSeries::new(
                r.trace
                    .iter()
                    .enumerate()
                    .map(|(k, s)| (k as f64, s.task_distance)),
                grey.stroke_width(2),
            ))?
            .label(format!("distance to the goal, {name}"))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], grey.stroke_width(2)));
    }
    let blue = RGBColor(31, 119, 180);
    let red = RGBColor(214, 39, 40);
    chart
        .draw_series(LineSeries::new(
            run.trace
                .iter()
                .enumerate()
                .map(|(k, s)| (k as f64, s.task_distance)),
            blue.stroke_width(2),
        ))?
        .label("distance to the goal")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], blue.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(
            run.trace
                .iter()
                .enumerate()
                .filter(|(_, s)| s.clearance.is_finite())
                .map(|(k, s)| (k as f64, s.clearance)),
            red.stroke_width(2),
        ))?
        .label("clearance to the nearest obstacle")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], red.stroke_width(2)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .draw()?;
    root.present()?;
    Ok(())
}
