//! PNG line/scatter charts for reports.
//!
//! Text uses DejaVu Sans compiled into the binary (the `dejavu` crate, drawn by plotters' `ab_glyph`
//! backend), so a chart renders the same on a bare CI machine without fonts, freetype or fontconfig.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{bail, ensure, Context, Result};
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Lines suit sampled curves; points suit separate measurements that should not look interpolated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    Line,
    Points,
    LineAndPoints,
}

/// One legend entry. `point_labels` is empty or holds one label per point, so each measurement can name
/// what produced it (e.g. a resolution); an empty `label` keeps the series out of the legend.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub point_labels: Vec<String>,
    pub marker: Marker,
}

/// Log scales turn the power laws of convergence and scaling studies into straight lines.
pub enum Scale {
    Linear,
    Log,
}

/// `range: None` fits the data with a small margin (a log axis only looks at positive values); a fixed
/// range keeps charts of different runs comparable, and data outside it is clipped.
pub struct Axis {
    pub label: String,
    pub scale: Scale,
    pub range: Option<(f64, f64)>,
}

pub struct Chart {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
}

const FONT: &str = "sans-serif";

/// Tableau 10 (0xRRGGBB): hues that stay distinct on screen and in print; series past ten reuse them.
const PALETTE: [u32; 10] =
    [0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf];

/// Draws `chart` as a `size` = (width, height) PNG at `path`. Non-finite points, and points a log axis
/// cannot show, are skipped rather than failing the report; a chart left with nothing to draw still gets a
/// PNG with its title and a "no data" note, so a report's layout does not depend on its data.
pub fn draw_png(chart: &Chart, path: &Path, (w, h): (u32, u32)) -> Result<()> {
    let write = || -> Result<()> {
        ensure!((16..=16384).contains(&w) && (16..=16384).contains(&h), "image size {w}x{h} is out of range");
        let mut rgb = vec![255u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            paint(chart, &root)?;
            root.present()?;
        }
        let mut png = Vec::new();
        let mut encoder = png::Encoder::new(&mut png, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&rgb)?;
        writer.finish()?;
        Ok(std::fs::write(path, png)?)
    };
    write().with_context(|| format!("cannot draw chart {:?} to {}", chart.title, path.display()))
}

/// Registers the embedded font as plotters' "sans-serif" once per process: plotters keeps one global font
/// table, and the `ab_glyph` backend has no system fonts to fall back on.
fn embedded_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok());
    ensure!(ok, "the embedded DejaVu Sans font could not be loaded");
    Ok(())
}

fn paint(chart: &Chart, root: &DrawingArea<BitMapBackend, Shift>) -> Result<()> {
    embedded_font()?;
    // Each series' points in plotting space (log10 on log axes), with their labels.
    let mut plotted = Vec::new();
    for s in &chart.series {
        let (n, m) = (s.point_labels.len(), s.points.len());
        ensure!(n == 0 || n == m, "series {:?} has {n} point labels for {m} points", s.label);
        let plot = |(x, y): (f64, f64)| Some((chart.x.to_plot(x)?, chart.y.to_plot(y)?));
        let label = |i: usize| s.point_labels.get(i).map(String::as_str);
        plotted.push(s.points.iter().enumerate().filter_map(|(i, &p)| Some((plot(p)?, label(i)))).collect::<Vec<_>>());
    }
    let all = || plotted.iter().flatten().map(|&(p, _)| p);
    let (w, h) = root.dim_in_pixel();
    // Text and strokes scale with the image, but never below what stays legible.
    let px = |pt: f64| pt * (f64::from(w.min(h)) / 600.0).max(0.85);
    let area = root.titled(&chart.title, (FONT, px(24.0)))?;
    if all().next().is_none() {
        let (aw, ah) = area.dim_in_pixel();
        let style = (FONT, px(18.0)).into_font().color(&BLACK.mix(0.6)).pos(Pos::new(HPos::Center, VPos::Center));
        area.draw(&Text::new("no data", (aw as i32 / 2, ah as i32 / 3), style))?;
        return Ok(());
    }
    let (xs, ys) = (chart.x.span(all().map(|p| p.0))?, chart.y.span(all().map(|p| p.1))?);
    let ((xb, xl), (yb, yl)) = (chart.x.ticks(xs), chart.y.ticks(ys));
    let (tick_font, desc_font): (TextStyle, TextStyle) = ((FONT, px(14.0)).into(), (FONT, px(16.0)).into());
    let (x_text, y_text) = (chart.x.labeller(&xb), chart.y.labeller(&yb));
    let widest = yb.iter().filter_map(|t| area.estimate_text_size(&y_text(t), &tick_font).ok()).map(|s| s.0).max();
    let mut ctx = ChartBuilder::on(&area)
        .margin(px(14.0) as u32)
        .x_label_area_size(px(14.0 + 16.0 * 1.6 + 12.0) as u32)
        .y_label_area_size(widest.unwrap_or(0) + px(16.0 * 1.6 + 12.0) as u32)
        .build_cartesian_2d(Ticked::new(xs, xb, xl), Ticked::new(ys, yb, yl))?;
    (ctx.configure_mesh())
        .x_desc(chart.x.label.as_str())
        .y_desc(chart.y.label.as_str())
        .x_label_formatter(&x_text)
        .y_label_formatter(&y_text)
        .label_style(tick_font)
        .axis_desc_style(desc_font)
        .bold_line_style(BLACK.mix(0.15))
        .light_line_style(BLACK.mix(0.06))
        .draw()?;

    let inside = |p: &(f64, f64)| (xs.0..=xs.1).contains(&p.0) && (ys.0..=ys.1).contains(&p.1);
    let (gap, radius) = (px(6.0) as i32, px(4.0) as i32);
    for (i, (series, pts)) in chart.series.iter().zip(&plotted).enumerate() {
        let rgb = PALETTE[i % PALETTE.len()];
        let color = RGBColor((rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8);
        let (line, dots) = (!matches!(series.marker, Marker::Points), !matches!(series.marker, Marker::Line));
        let label_font = (FONT, px(12.0)).into_font().color(&color);
        let labelled = pts.iter().enumerate().filter(|(_, (p, l))| l.is_some() && inside(p));
        ctx.draw_series(labelled.map(|(j, &(p, label))| {
            // A label sits on the side of its point away from the curve through it, and left of points near
            // the right edge so it stays in the image.
            let (before, after) = (pts[j.saturating_sub(1)].0, pts[(j + 1).min(pts.len() - 1)].0);
            let rising = (after.0 - before.0) * (after.1 - before.1) > 0.0;
            let left = p.0 - xs.0 > 0.8 * (xs.1 - xs.0);
            let (hpos, dx) = if left { (HPos::Right, -gap) } else { (HPos::Left, gap) };
            let (vpos, dy) = if rising != left { (VPos::Top, gap / 2) } else { (VPos::Bottom, -gap / 2) };
            let style = label_font.clone().pos(Pos::new(hpos, vpos));
            EmptyElement::at(p) + Text::new(label.unwrap_or_default().to_string(), (dx, dy), style)
        }))?;
        let stroke = color.stroke_width(px(2.0) as u32);
        let ends: Vec<(f64, f64)> = pts.iter().map(|&(p, _)| p).collect();
        let runs = if line { clip_runs(&ends, xs, ys) } else { Vec::new() };
        let lines = runs.into_iter().map(|run| PathElement::new(run, stroke));
        let anno = if dots {
            ctx.draw_series(lines)?;
            ctx.draw_series(ends.into_iter().filter(inside).map(|p| Circle::new(p, radius, color.filled())))?
        } else {
            ctx.draw_series(lines)?
        };
        if !series.label.is_empty() {
            let (len, dot) = (px(24.0) as i32, if dots { color.filled() } else { TRANSPARENT.filled() });
            anno.label(series.label.as_str()).legend(move |(x, y)| {
                let path = if line { vec![(0, 0), (len, 0)] } else { Vec::new() };
                EmptyElement::at((x, y)) + PathElement::new(path, stroke) + Circle::new((len / 2, 0), radius, dot)
            });
        }
    }
    if chart.series.iter().any(|s| !s.label.is_empty()) {
        (ctx.configure_series_labels())
            .position(legend_corner(all(), xs, ys))
            .label_font((FONT, px(14.0)))
            .legend_area_size(px(32.0) as u32)
            .margin(px(10.0) as u32)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.5))
            .draw()?;
    }
    Ok(())
}

impl Axis {
    fn log(&self) -> bool {
        matches!(self.scale, Scale::Log)
    }

    /// Plotting space is log10 on log axes; `None` for values the axis cannot show.
    fn to_plot(&self, v: f64) -> Option<f64> {
        (v.is_finite() && (v > 0.0 || !self.log())).then(|| if self.log() { v.log10() } else { v })
    }

    fn value_at(&self, t: f64) -> f64 {
        if self.log() {
            10f64.powf(t)
        } else {
            t
        }
    }

    /// Exponent form on every tick once any tick needs it, so the axis reads uniformly.
    fn labeller<'a>(&'a self, ticks: &[f64]) -> impl Fn(&f64) -> String + 'a {
        let exponent = ticks.iter().map(|&t| self.value_at(t).abs()).any(|a| a != 0.0 && !(1e-3..1e6).contains(&a));
        move |t| tick_label(self.value_at(*t), exponent)
    }

    /// The plotted interval in plotting space: the fixed range, else the data's extent plus a 5% margin.
    fn span(&self, values: impl Iterator<Item = f64>) -> Result<(f64, f64)> {
        if let Some((a, b)) = self.range {
            match (self.to_plot(a), self.to_plot(b)) {
                (Some(lo), Some(hi)) if lo < hi => return Ok((lo, hi)),
                _ => bail!("axis {:?}: range {a}..{b} cannot be drawn on this scale", self.label),
            }
        }
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let pad = match self.scale {
            _ if hi > lo => (hi - lo) * 0.05,
            Scale::Log => 0.5,
            Scale::Linear => lo.abs().max(1.0) * 0.1,
        };
        Ok((lo - pad, hi + pad))
    }

    /// (labelled, grid-only) ticks in plotting space. Log axes label decades when they span at least three,
    /// else 1-2-5 multiples, and round linear steps when even those are too sparse.
    fn ticks(&self, (lo, hi): (f64, f64)) -> (Vec<f64>, Vec<f64>) {
        if !self.log() {
            return (nice_ticks(lo, hi), Vec::new());
        }
        let multiples = |ms: &[f64]| -> Vec<f64> {
            let decades = (lo.floor() as i32..=hi.ceil() as i32).map(f64::from);
            decades.flat_map(|k| ms.iter().map(move |m| k + m.log10())).filter(|t| (lo..=hi).contains(t)).collect()
        };
        let digits = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
        let decades = multiples(&[1.0]);
        if decades.len() >= 3 {
            let stride = decades.len().div_ceil(8) as i32;
            let bold = decades.iter().copied().filter(|k| (*k as i32).rem_euclid(stride) == 0).collect();
            return (bold, if decades.len() <= 8 { multiples(&digits) } else { decades });
        }
        match multiples(&[1.0, 2.0, 5.0]) {
            bold if bold.len() >= 3 => (bold, multiples(&digits)),
            _ => (nice_ticks(10f64.powf(lo), 10f64.powf(hi)).into_iter().map(f64::log10).collect(), Vec::new()),
        }
    }
}

/// An f64 axis with precomputed ticks: plotters' own `WithKeyPoints` lacks, over f64, the value formatter
/// that drawing a mesh requires.
struct Ticked {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ticked {
    fn new((lo, hi): (f64, f64), bold: Vec<f64>, light: Vec<f64>) -> Self {
        Ticked { inner: (lo..hi).into(), bold, light }
    }
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// Round ticks (1, 2 or 5 × 10^k apart), as near six across the range as those steps allow; capped at
/// thirteen, so a degenerate range cannot loop or flood the axis.
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let mag = 10f64.powf(((hi - lo) / 6.0).log10().floor());
    let misfit = |step: f64| ((hi - lo) / step - 6.0).abs();
    let steps = [mag, 2.0 * mag, 5.0 * mag, 10.0 * mag];
    let step = steps.into_iter().min_by(|a, b| misfit(*a).total_cmp(&misfit(*b))).unwrap_or(mag);
    let first = (lo / step).ceil();
    (0..13).map(|i| (first + f64::from(i)) * step).take_while(|t| *t <= hi + step * 1e-9).collect()
}

/// At most six significant digits (three in exponent form), trailing zeros dropped, so labels stay short.
fn tick_label(v: f64, exponent: bool) -> String {
    let trim = |s: &str| if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').into() } else { s.into() };
    if v == 0.0 {
        "0".into()
    } else if exponent {
        let s = format!("{v:.2e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exp}", trim(mantissa))
    } else {
        trim(&format!("{v:.*}", (5 - v.abs().log10().floor() as i32).max(0) as usize))
    }
}

/// Splits a polyline into its pieces inside `xs` × `ys` (Liang–Barsky): plotters clamps outside points onto
/// the frame (plotters-rs/plotters#429), which would bend lines that run past a fixed range.
fn clip_runs(pts: &[(f64, f64)], xs: (f64, f64), ys: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut joined = false;
    for seg in pts.windows(2) {
        let ((ax, ay), (dx, dy)) = (seg[0], (seg[1].0 - seg[0].0, seg[1].1 - seg[0].1));
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [(-dx, ax - xs.0), (dx, xs.1 - ax), (-dy, ay - ys.0), (dy, ys.1 - ay)] {
            match p {
                _ if p == 0.0 && q < 0.0 => t1 = -1.0,
                _ if p < 0.0 => t0 = t0.max(q / p),
                _ if p > 0.0 => t1 = t1.min(q / p),
                _ => {}
            }
        }
        let at = |t: f64| if t == 0.0 || t == 1.0 { seg[t as usize] } else { (ax + t * dx, ay + t * dy) };
        match runs.last_mut() {
            _ if t0 > t1 => {}
            Some(run) if joined && t0 == 0.0 => run.push(at(t1)),
            _ => runs.push(vec![at(t0), at(t1)]),
        }
        joined = t0 <= t1 && t1 == 1.0;
    }
    runs
}

/// The legend goes in the corner with the fewest points, to hide as little data as it can; upper right
/// wins ties.
fn legend_corner(pts: impl Iterator<Item = (f64, f64)> + Clone, xs: (f64, f64), ys: (f64, f64)) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    let near = |(x, y): (f64, f64), (u, v): (f64, f64)| {
        ((x - xs.0) / (xs.1 - xs.0) - u).abs() < 0.45 && ((y - ys.0) / (ys.1 - ys.0) - v).abs() < 0.45
    };
    let corners =
        [(UpperRight, (1.0, 1.0)), (UpperLeft, (0.0, 1.0)), (LowerRight, (1.0, 0.0)), (LowerLeft, (0.0, 0.0))];
    let busy = |corner: (f64, f64)| pts.clone().filter(|&p| near(p, corner)).count();
    corners.into_iter().min_by_key(|&(_, corner)| busy(corner)).map_or(UpperRight, |(position, _)| position)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(scale: Scale) -> Axis {
        Axis { label: "axis".into(), scale, range: None }
    }

    fn series(points: Vec<(f64, f64)>, point_labels: Vec<String>) -> Series {
        Series { label: "s".into(), points, point_labels, marker: Marker::LineAndPoints }
    }

    /// Draws `series` on log-log axes into the temp dir and returns the decoded PNG's size.
    fn draw_and_decode(name: &str, series: Series, size: (u32, u32)) -> (u32, u32) {
        let path = std::env::temp_dir().join(format!("tamshy-plot-{name}-{}.png", std::process::id()));
        let chart = Chart { title: name.into(), x: axis(Scale::Log), y: axis(Scale::Log), series: vec![series] };
        draw_png(&chart, &path, size).unwrap();
        let mut reader =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap())).read_info().unwrap();
        let info = reader.next_frame(&mut vec![0; reader.output_buffer_size().unwrap()]).unwrap();
        std::fs::remove_file(&path).unwrap();
        (info.width, info.height)
    }

    #[test]
    fn draws_a_decodable_png_of_the_requested_size_skipping_unplottable_points() {
        let points = vec![(1.0, 1.0), (10.0, 0.1), (100.0, 0.01), (f64::NAN, 1.0), (-1.0, 2.0)];
        let labels = ["a", "b", "c", "nan", "negative"].map(String::from).to_vec();
        assert_eq!(draw_and_decode("small", series(points, labels), (320, 240)), (320, 240));
    }

    #[test]
    fn an_empty_chart_still_writes_and_errors_name_the_path() {
        assert_eq!(draw_and_decode("empty", series(vec![(0.0, -1.0)], vec![]), (200, 150)), (200, 150));
        let bad = std::env::temp_dir().join("tamshy-no-such-dir").join("chart.png");
        let chart = Chart { title: "t".into(), x: axis(Scale::Linear), y: axis(Scale::Linear), series: vec![] };
        let err = format!("{:#}", draw_png(&chart, &bad, (200, 150)).unwrap_err());
        assert!(err.contains("tamshy-no-such-dir"), "{err}");
    }

    #[test]
    fn ticks_are_round_numbers() {
        let labels = |axis: &Axis, span| -> Vec<String> {
            let bold = axis.ticks(span).0;
            bold.iter().map(axis.labeller(&bold)).collect()
        };
        let (linear, log) = (axis(Scale::Linear), axis(Scale::Log));
        assert_eq!(labels(&linear, (-0.05, 1.05)), ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
        assert_eq!(labels(&linear, (0.0, 125.0)), ["0", "20", "40", "60", "80", "100", "120"]);
        assert_eq!(labels(&log, (-3.2, 0.1)), ["0.001", "0.01", "0.1", "1"]);
        assert_eq!(labels(&log, (-0.3, 1.8)), ["1", "2", "5", "10", "20", "50"]);
        assert_eq!(labels(&log, (-6.1, 0.1)), ["1e-6", "1e-5", "1e-4", "1e-3", "1e-2", "1e-1", "1e0"]);
        assert_eq!(labels(&log, (-0.025, 0.025)), ["0.96", "0.98", "1", "1.02", "1.04"]);
    }
}
