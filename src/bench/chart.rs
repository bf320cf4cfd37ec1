//! Benchmark charts (DESIGN §8): lines over the number of events, one per
//! solver, drawn with plotters as PNG and SVG. The font is DejaVu Sans,
//! embedded in the binary (the `dejavu` crate) and registered with
//! plotters' ab_glyph backend, so no system font is needed
//! (NOTES-crates.md §7).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::bench::runner::Stats;

/// Width and height of every chart, pixels.
pub const SIZE: (u32, u32) = (900, 600);

/// Why a chart could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ChartError {
    /// The embedded font was rejected.
    #[error("the embedded font cannot be used")]
    Font,
    /// Drawing or writing the file failed.
    #[error("cannot draw {path}: {message}")]
    Draw {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Nothing to draw.
    #[error("no data points for {0}")]
    Empty(String),
}

/// One line of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend label.
    pub label: String,
    /// (x, y) points, in x order; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
}

/// Titles and the y scale of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartSpec {
    /// The caption.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// A logarithmic y axis (runtimes).
    pub log_y: bool,
}

/// Registers the embedded DejaVu Sans as plotters' `sans-serif`, once.
fn register_font() -> Result<(), ChartError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .is_ok()
    });
    if ok { Ok(()) } else { Err(ChartError::Font) }
}

/// Draws the chart to `stem.png` and `stem.svg`; returns both paths.
pub fn write_chart(
    stem: &Path,
    spec: &ChartSpec,
    series: &[Series],
) -> Result<Vec<PathBuf>, ChartError> {
    register_font()?;
    let pts = || {
        series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    if pts().next().is_none() {
        return Err(ChartError::Empty(stem.display().to_string()));
    }
    let (x0, x1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
        (a.min(p.0), b.max(p.0))
    });
    let (y0, y1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
        (a.min(p.1), b.max(p.1))
    });
    let pad_x = ((x1 - x0) * 0.03).max(0.5);
    let x = (x0 - pad_x)..(x1 + pad_x);
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    if spec.log_y {
        let lo = pts()
            .map(|p| p.1)
            .filter(|&v| v > 0.0)
            .fold(f64::INFINITY, f64::min);
        let lo = if lo.is_finite() { lo / 1.5 } else { 1e-3 };
        draw_both(
            &png,
            &svg,
            spec,
            series,
            x,
            (lo..(y1.max(lo) * 1.5)).log_scale(),
        )?;
    } else {
        let pad_y = ((y1 - y0) * 0.08).max(0.005);
        draw_both(&png, &svg, spec, series, x, (y0 - pad_y)..(y1 + pad_y))?;
    }
    Ok(vec![png, svg])
}

/// Draws the same chart as PNG and as SVG.
fn draw_both<Y>(
    png: &Path,
    svg: &Path,
    spec: &ChartSpec,
    series: &[Series],
    x: std::ops::Range<f64>,
    y: Y,
) -> Result<(), ChartError>
where
    Y: plotters::coord::ranged1d::AsRangedCoord<Value = f64> + Clone,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let err = |path: &Path| {
        let path = path.to_path_buf();
        move |e: String| ChartError::Draw {
            path: path.clone(),
            message: e,
        }
    };
    draw(
        BitMapBackend::new(png, SIZE).into_drawing_area(),
        spec,
        series,
        x.clone(),
        y.clone(),
    )
    .map_err(err(png))?;
    draw(
        SVGBackend::new(svg, SIZE).into_drawing_area(),
        spec,
        series,
        x,
        y,
    )
    .map_err(err(svg))
}

/// Draws on one backend; `y` is a linear or a log range.
fn draw<DB, Y>(
    root: DrawingArea<DB, Shift>,
    spec: &ChartSpec,
    series: &[Series],
    x: std::ops::Range<f64>,
    y: Y,
) -> Result<(), String>
where
    DB: DrawingBackend,
    Y: plotters::coord::ranged1d::AsRangedCoord<Value = f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |e: &dyn std::fmt::Display| e.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&spec.title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d::<std::ops::Range<f64>, Y>(x, y)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(spec.x_label.as_str())
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc(spec.y_label.as_str())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|x| e(&x))?;
    for (k, s) in series.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        let points: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
            .map_err(|x| e(&x))?
            .label(s.label.as_str())
            .legend(move |(lx, ly)| {
                PathElement::new(vec![(lx, ly), (lx + 20, ly)], color.stroke_width(2))
            });
        chart
            .draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))
            .map_err(|x| e(&x))?;
    }
    chart
        .configure_series_labels()
        .position(if spec.log_y {
            SeriesLabelPosition::UpperLeft
        } else {
            SeriesLabelPosition::LowerRight
        })
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

/// One series per solver of `y(stats)` over the size, in first-seen solver order.
pub fn series_of(stats: &[Stats], y: impl Fn(&Stats) -> Option<f64>) -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    for s in stats {
        let point = (s.size as f64, y(s).unwrap_or(f64::NAN));
        match out.iter_mut().find(|x| x.label == s.solver) {
            Some(x) => x.points.push(point),
            None => out.push(Series {
                label: s.solver.clone(),
                points: vec![point],
            }),
        }
    }
    for s in &mut out {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

/// The charts of a run in `dir`: `quality.{png,svg}` (mean quality vs N),
/// `quality_lb.{png,svg}` (the same with the lower-bound offsets subtracted, the
/// paper's quality) and, when timed, `runtime.{png,svg}` (mean wall seconds
/// vs N, log scale).
pub fn write_bench_charts(
    dir: &Path,
    title: &str,
    stats: &[Stats],
) -> Result<Vec<PathBuf>, ChartError> {
    let mut files = write_chart(
        &dir.join("quality"),
        &ChartSpec {
            title: format!("{title}: mean quality f(best)/f(plan)"),
            x_label: "events N".into(),
            y_label: "mean quality".into(),
            log_y: false,
        },
        &series_of(stats, |s| Some(s.mean_quality)),
    )?;
    files.extend(write_chart(
        &dir.join("quality_lb"),
        &ChartSpec {
            title: format!(
                "{title}: mean quality, lower-bound offsets subtracted (q_lb, the paper's f)"
            ),
            x_label: "events N".into(),
            y_label: "mean quality (f - offset)".into(),
            log_y: false,
        },
        &series_of(stats, |s| Some(s.mean_quality_lb)),
    )?);
    if stats.iter().any(|s| s.mean_wall_s.is_some()) {
        files.extend(write_chart(
            &dir.join("runtime"),
            &ChartSpec {
                title: format!("{title}: mean runtime"),
                x_label: "events N".into(),
                y_label: "seconds (log)".into(),
                log_y: true,
            },
            &series_of(stats, |s| s.mean_wall_s.map(|w| w.max(1e-4))),
        )?);
    }
    Ok(files)
}
