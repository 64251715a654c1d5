//! Small PNG chart helpers on plotters' bitmap backend.
//!
//! Text is drawn with the DejaVu Sans font embedded in the crate (see
//! `assets/DejaVuSans-LICENSE.txt`), registered once with plotters as `sans-serif`, so
//! no system fonts are needed.
//!
//! A figure is a grid of [`Panel`]s (`rows × cols`, filled row by row):
//! - [`Panel::Lines`]: several named series `y(x)` with a legend; series of few
//!   points get markers, and later series are drawn thinner on top of earlier ones,
//!   so that coinciding curves stay visible;
//! - [`Panel::Scatter`]: points, optionally coloured by an integer class with a legend
//!   of the class names that occur (e.g. a bifurcation diagram coloured by the kind
//!   of motion);
//!
//! Legends are drawn in a strip below the chart, never over the data.
//! - [`Panel::HeatMap`]: values on an `x × y` grid with a logarithmic colour scale over
//!   a given number of decades below the maximum (e.g. a waterfall spectrum), a
//!   colour bar and optional overlaid curves. The cell of grid point `(x_i, y_j)`
//!   extends half-way to its neighbours, so the first and last rows and columns lie
//!   wholly inside the axes; non-finite cells (no data) stay white.
//!
//! Axis ranges are the finite data ranges padded by 3 %. Non-finite values are
//! skipped. [`save_png`] writes a PNG; [`render`] returns the RGB pixels instead.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static FONT_INIT: Once = Once::new();
const FONT: &str = "sans-serif";

fn ensure_font() {
    FONT_INIT.call_once(|| {
        // The font is a compile-time constant known to parse.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// A plotting failure (backend or font), as text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlotError(pub String);

impl std::fmt::Display for PlotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "plot failed: {}", self.0)
    }
}

impl std::error::Error for PlotError {}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError(e.to_string())
    }
}

/// Title and axis labels of a panel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Labels<'a> {
    /// Panel title.
    pub title: &'a str,
    /// x-axis label.
    pub x: &'a str,
    /// y-axis label.
    pub y: &'a str,
}

/// A named series `y(x)` (equal lengths).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Series<'a> {
    /// Legend entry (empty: none).
    pub name: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
}

/// Scatter points, optionally classed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Points<'a> {
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
    /// Class index of each point (`None`: one class). Indices `≥ class_names.len()`
    /// are drawn but get no legend entry.
    pub class: Option<&'a [usize]>,
    /// Legend names of the classes, by index.
    pub class_names: &'a [&'a str],
    /// Point radius in pixels (0: single pixels).
    pub radius: u32,
}

/// Values on a grid for a heat map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid<'a> {
    /// Grid abscissae (increasing), `nx` of them.
    pub x: &'a [f64],
    /// Grid ordinates (increasing), `ny` of them.
    pub y: &'a [f64],
    /// Values, row-major by `y`: `values[j * nx + i]` at `(x[i], y[j])`.
    pub values: &'a [f64],
    /// Decades of the logarithmic colour scale below the maximum (e.g. 4).
    pub decades: f64,
    /// Label of the colour bar.
    pub value_label: &'a str,
    /// Curves drawn over the map (e.g. natural frequencies), with a legend of the
    /// named ones; non-finite points break a curve.
    pub overlay: &'a [Series<'a>],
}

/// One subplot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Panel<'a> {
    /// Line chart of several series.
    Lines {
        /// Title and axis labels.
        labels: Labels<'a>,
        /// The series.
        series: &'a [Series<'a>],
    },
    /// Scatter chart.
    Scatter {
        /// Title and axis labels.
        labels: Labels<'a>,
        /// The points.
        points: Points<'a>,
    },
    /// Heat map with a logarithmic colour scale.
    HeatMap {
        /// Title and axis labels.
        labels: Labels<'a>,
        /// The grid.
        grid: Grid<'a>,
    },
}

/// Distinguishable colours for series and classes, cycled.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn palette(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Colours of curves over a heat map, distinct from the viridis-like colour scale.
const OVERLAY: [RGBColor; 4] = [
    RGBColor(255, 40, 40),
    RGBColor(255, 0, 255),
    RGBColor(0, 220, 255),
    RGBColor(255, 140, 0),
];

fn overlay_colour(i: usize) -> RGBColor {
    OVERLAY[i % OVERLAY.len()]
}

/// Viridis-like colour for `t ∈ [0, 1]`.
fn colour_map(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.03 * span
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad)..(hi + pad)
}

/// The min/max envelope of a polyline sorted by x, in `columns` equal bins of x:
/// each bin contributes its minimum and maximum (in the order they occur), so every
/// extreme of the data is kept.
fn envelope(points: &[(f64, f64)], columns: usize) -> Vec<(f64, f64)> {
    let (x0, x1) = (points[0].0, points[points.len() - 1].0);
    let width = (x1 - x0) / columns as f64;
    if width.is_nan() || width <= 0.0 {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(2 * columns + 2);
    let mut start = 0;
    while start < points.len() {
        let bin = ((points[start].0 - x0) / width).floor();
        let mut end = start;
        let (mut lo, mut hi) = (start, start);
        while end < points.len() && ((points[end].0 - x0) / width).floor() == bin {
            if points[end].1 < points[lo].1 {
                lo = end;
            }
            if points[end].1 > points[hi].1 {
                hi = end;
            }
            end += 1;
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(points[a]);
        if b != a {
            out.push(points[b]);
        }
        start = end;
    }
    out
}

fn check_len(what: &str, a: usize, b: usize) -> Result<(), PlotError> {
    if a == b {
        Ok(())
    } else {
        Err(PlotError(format!("{what}: lengths {a} and {b} differ")))
    }
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn axes<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    labels: &Labels,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<Chart<'a, DB>, PlotError>
where
    DB::ErrorType: 'static,
{
    // The title's font shrinks (down to 11 px) until the title fits the panel.
    let width = area.dim_in_pixel().0.saturating_sub(20) as f64;
    let mut size = 20.0_f64;
    while size > 11.0 {
        let fits = TextStyle::from((FONT, size).into_font())
            .font
            .box_size(labels.title)
            .map_or(true, |(w, _)| f64::from(w) <= width);
        if fits {
            break;
        }
        size -= 1.0;
    }
    let mut chart = ChartBuilder::on(area)
        .caption(labels.title, (FONT, size))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(labels.x)
        .y_desc(labels.y)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(246, 246, 246))
        .draw()?;
    Ok(chart)
}

/// One entry of a legend: a line or a marker in `colour`.
struct LegendEntry<'a> {
    name: &'a str,
    colour: RGBColor,
    line: bool,
}

/// Height [px] of one row of the legend strip below a chart.
const LEGEND_ROW: u32 = 22;

/// Left margin [px] of the legend (under the y-axis labels).
const LEGEND_LEFT: i32 = 70;

/// Top-left positions of the legend entries in a strip `width` pixels wide: side by
/// side, wrapped onto further rows when a row is full.
fn legend_layout(entries: &[LegendEntry], width: u32) -> Vec<(i32, i32)> {
    let style = TextStyle::from((FONT, 13).into_font());
    let (mut x, mut y) = (LEGEND_LEFT, 0_i32);
    entries
        .iter()
        .map(|e| {
            let w = 28 + style.font.box_size(e.name).map_or(80, |(w, _)| w as i32) + 24;
            if x > LEGEND_LEFT && x + w > width as i32 {
                x = LEGEND_LEFT;
                y += LEGEND_ROW as i32;
            }
            let at = (x, y);
            x += w;
            at
        })
        .collect()
}

/// Splits off a strip at the bottom of `area` for a legend (if there are entries),
/// so that the legend never covers data.
fn with_legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> (DrawingArea<DB, Shift>, Option<DrawingArea<DB, Shift>>) {
    if entries.is_empty() {
        return (area.clone(), None);
    }
    let (w, h) = area.dim_in_pixel();
    let rows = legend_layout(entries, w).last().map_or(0, |p| p.1) as u32 / LEGEND_ROW + 1;
    let (chart, strip) = area.split_vertically(h.saturating_sub(rows * LEGEND_ROW + 4));
    (chart, Some(strip))
}

/// Draws the entries in the strip.
fn draw_legend<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let style = TextStyle::from((FONT, 13).into_font());
    let layout = legend_layout(entries, strip.dim_in_pixel().0);
    for (e, &(x, row)) in entries.iter().zip(&layout) {
        let y = row + (LEGEND_ROW / 2) as i32;
        if e.line {
            strip.draw(&PathElement::new(
                vec![(x, y), (x + 22, y)],
                e.colour.stroke_width(3),
            ))?;
        } else {
            strip.draw(&Circle::new((x + 11, y), 5, e.colour.filled()))?;
        }
        strip.draw(&Text::new(
            e.name.to_string(),
            (x + 28, y - 7),
            style.clone(),
        ))?;
    }
    Ok(())
}

/// Marker radius for a series of `n` points: visible markers on small grids.
fn marker_radius(n: usize) -> u32 {
    match n {
        0..=60 => 4,
        61..=200 => 3,
        _ => 0,
    }
}

fn draw_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &Labels,
    series: &[Series],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    for s in series {
        check_len(s.name, s.x.len(), s.y.len())?;
    }
    let entries: Vec<LegendEntry> = series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.name.is_empty())
        .map(|(i, s)| LegendEntry {
            name: s.name,
            colour: palette(i),
            line: true,
        })
        .collect();
    let (area, strip) = with_legend_strip(area, &entries);
    let xr = range(series.iter().flat_map(|s| s.x.iter().copied()));
    let yr = range(series.iter().flat_map(|s| s.y.iter().copied()));
    let mut chart = axes(&area, labels, xr, yr)?;
    let columns = area.dim_in_pixel().0.max(1) as usize;
    let count = series.len();
    for (i, s) in series.iter().enumerate() {
        let colour = palette(i);
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(s.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(&x, &y)| (x, y))
                .collect();
        // A series denser than the pixels is drawn as its min/max envelope per pixel
        // column with thin lines: thick polylines that reverse at every point grow
        // miter spikes far beyond the data. Later series are drawn thinner, on top,
        // so that coinciding curves all stay visible.
        let (pts, width) = if pts.len() > 2 * columns {
            (envelope(&pts, columns), 1)
        } else {
            (pts, (count - i).clamp(1, 4) as u32 + 1)
        };
        let radius = marker_radius(s.x.len()).saturating_sub(i.min(2) as u32);
        if radius > 0 {
            chart.draw_series(pts.iter().map(|&q| Circle::new(q, radius, colour.filled())))?;
        }
        chart.draw_series(LineSeries::new(pts, colour.stroke_width(width)))?;
    }
    if let Some(strip) = strip {
        draw_legend(&strip, &entries)?;
    }
    Ok(())
}

fn draw_scatter<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &Labels,
    p: &Points,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    check_len("scatter x/y", p.x.len(), p.y.len())?;
    if let Some(c) = p.class {
        check_len("scatter classes", p.x.len(), c.len())?;
    }
    let n_classes = p
        .class
        .map_or(1, |c| c.iter().max().map_or(0, |m| m + 1))
        .max(p.class_names.len());
    let mut present = vec![false; n_classes];
    for i in 0..p.x.len() {
        if p.x[i].is_finite() && p.y[i].is_finite() {
            present[p.class.map_or(0, |c| c[i])] = true;
        }
    }
    // Only the classes that occur get a legend entry.
    let entries: Vec<LegendEntry> = p
        .class_names
        .iter()
        .enumerate()
        .filter(|&(k, _)| present[k])
        .map(|(k, name)| LegendEntry {
            name,
            colour: palette(k),
            line: false,
        })
        .collect();
    let (area, strip) = with_legend_strip(area, &entries);
    let mut chart = axes(
        &area,
        labels,
        range(p.x.iter().copied()),
        range(p.y.iter().copied()),
    )?;
    let radius = p.radius;
    for (k, _) in present.iter().enumerate().filter(|(_, &on)| on) {
        let colour = palette(k);
        let pts = (0..p.x.len())
            .filter(|&i| p.class.map_or(0, |c| c[i]) == k)
            .map(|i| (p.x[i], p.y[i]))
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        if radius == 0 {
            chart.draw_series(pts.map(|q| Pixel::new(q, colour)))?;
        } else {
            chart.draw_series(pts.map(|q| Circle::new(q, radius, colour.filled())))?;
        }
    }
    if let Some(strip) = strip {
        draw_legend(&strip, &entries)?;
    }
    Ok(())
}

/// Cell edges around increasing grid coordinates (midpoints, extrapolated at the ends).
fn edges(c: &[f64]) -> Vec<f64> {
    match c.len() {
        0 => Vec::new(),
        1 => vec![c[0] - 0.5, c[0] + 0.5],
        n => {
            let mut e = Vec::with_capacity(n + 1);
            e.push(c[0] - 0.5 * (c[1] - c[0]));
            e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
            e
        }
    }
}

fn draw_heat_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &Labels,
    g: &Grid,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (nx, ny) = (g.x.len(), g.y.len());
    check_len("heat map values", g.values.len(), nx * ny)?;
    if nx == 0 || ny == 0 {
        return Err(PlotError("heat map: empty grid".into()));
    }
    let decades = if g.decades.is_finite() && g.decades > 0.0 {
        g.decades
    } else {
        4.0
    };
    let vmax = g
        .values
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, &v| m.max(v));
    let top = if vmax > 0.0 { vmax.log10() } else { 0.0 };
    let bottom = top - decades;
    let scale = |v: f64| {
        if v > 0.0 && v.is_finite() {
            (v.log10() - bottom) / decades
        } else {
            0.0
        }
    };
    let (ex, ey) = (edges(g.x), edges(g.y));
    let entries: Vec<LegendEntry> = g
        .overlay
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.name.is_empty())
        .map(|(i, s)| LegendEntry {
            name: s.name,
            colour: overlay_colour(i),
            line: true,
        })
        .collect();
    let (area, strip) = with_legend_strip(area, &entries);
    let bar_width = (area.dim_in_pixel().0 / 8).clamp(90, 130);
    let (main, bar) = area.split_horizontally(area.dim_in_pixel().0 - bar_width);
    let (xr, yr) = (ex[0]..ex[nx], ey[0]..ey[ny]);
    let mut chart = axes(&main, labels, xr.clone(), yr.clone())?;
    chart.draw_series((0..ny).flat_map(|j| {
        let (ex, ey) = (&ex, &ey);
        (0..nx).filter_map(move |i| {
            let v = g.values[j * nx + i];
            v.is_finite().then(|| {
                let colour = colour_map(scale(v));
                Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], colour.filled())
            })
        })
    }))?;
    for (i, s) in g.overlay.iter().enumerate() {
        check_len(s.name, s.x.len(), s.y.len())?;
        let colour = overlay_colour(i);
        let inside = |k: usize| {
            s.x[k].is_finite() && s.y[k].is_finite() && yr.contains(&s.y[k]) && xr.contains(&s.x[k])
        };
        let mut k = 0;
        while k < s.x.len() {
            let start = k;
            while k < s.x.len() && inside(k) {
                k += 1;
            }
            if k > start + 1 {
                let segment: Vec<(f64, f64)> = (start..k).map(|m| (s.x[m], s.y[m])).collect();
                chart.draw_series(LineSeries::new(segment, colour.stroke_width(2)))?;
            }
            k += 1;
        }
    }
    if let Some(strip) = strip {
        draw_legend(&strip, &entries)?;
    }
    // Colour bar in log10 units.
    let mut cb = ChartBuilder::on(&bar)
        .caption(" ", (FONT, 20))
        .margin_top(10)
        .margin_bottom(10)
        .x_label_area_size(40)
        .y_label_area_size(0)
        .right_y_label_area_size(45)
        .build_cartesian_2d(0.0..1.0, bottom..top)?
        .set_secondary_coord(0.0..1.0, bottom..top);
    let steps = 100;
    cb.draw_series((0..steps).map(|s| {
        let (a, b) = (
            bottom + decades * s as f64 / steps as f64,
            bottom + decades * (s + 1) as f64 / steps as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            colour_map((s as f64 + 0.5) / steps as f64).filled(),
        )
    }))?;
    cb.configure_mesh()
        .disable_mesh()
        .x_labels(0)
        .y_labels(0)
        .x_desc(format!("log10 {}", g.value_label))
        .axis_desc_style((FONT, 13))
        .draw()?;
    cb.configure_secondary_axes()
        .label_style((FONT, 12))
        .x_labels(0)
        .draw()?;
    Ok(())
}

/// Draws one panel into any plotters drawing area (e.g. one cell of a split area).
pub fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    ensure_font();
    match panel {
        Panel::Lines { labels, series } => draw_lines(area, labels, series),
        Panel::Scatter { labels, points } => draw_scatter(area, labels, points),
        Panel::HeatMap { labels, grid } => draw_heat_map(area, labels, grid),
    }
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: (usize, usize),
    panels: &[Panel],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (rows, cols) = layout;
    if rows == 0 || cols == 0 || panels.len() > rows * cols {
        return Err(PlotError(format!(
            "{} panels do not fit a {rows}×{cols} layout",
            panels.len()
        )));
    }
    root.fill(&WHITE)?;
    for (area, panel) in root.split_evenly(layout).iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    root.present()?;
    Ok(())
}

/// Writes the panels, laid out `rows × cols` (row by row), as a PNG of `size` pixels.
pub fn save_png(
    path: &Path,
    size: (u32, u32),
    layout: (usize, usize),
    panels: &[Panel],
) -> Result<(), PlotError> {
    // Rendered, then encoded and written here (as plotters' file backend does, with
    // the same encoder): a failed write is then one line that names the file.
    let pixels = render(size, layout, panels)?;
    image::RgbImage::from_raw(size.0, size.1, pixels)
        .ok_or_else(|| PlotError(format!("{}: no image of {size:?} pixels", path.display())))?
        .save_with_format(path, image::ImageFormat::Png)
        .map_err(|e| PlotError(format!("cannot write {}: {e}", path.display())))
}

/// Renders the panels into RGB pixels (`3 · width · height` bytes, row-major).
pub fn render(
    size: (u32, u32),
    layout: (usize, usize),
    panels: &[Panel],
) -> Result<Vec<u8>, PlotError> {
    let mut buffer = vec![0u8; 3 * size.0 as usize * size.1 as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, size).into_drawing_area();
        draw_figure(&root, layout, panels)?;
    }
    Ok(buffer)
}

/// A line chart of several named series, as a PNG.
pub fn line_chart(
    path: &Path,
    size: (u32, u32),
    labels: Labels,
    series: &[Series],
) -> Result<(), PlotError> {
    save_png(path, size, (1, 1), &[Panel::Lines { labels, series }])
}

/// A scatter chart (optionally coloured by class, with a legend), as a PNG.
pub fn scatter_chart(
    path: &Path,
    size: (u32, u32),
    labels: Labels,
    points: Points,
) -> Result<(), PlotError> {
    save_png(path, size, (1, 1), &[Panel::Scatter { labels, points }])
}

/// A heat map with a logarithmic colour scale, as a PNG.
pub fn heat_map(
    path: &Path,
    size: (u32, u32),
    labels: Labels,
    grid: Grid,
) -> Result<(), PlotError> {
    save_png(path, size, (1, 1), &[Panel::HeatMap { labels, grid }])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_map_ends_and_clamps() {
        assert_eq!(colour_map(0.0), RGBColor(68, 1, 84));
        assert_eq!(colour_map(1.0), RGBColor(253, 231, 37));
        assert_eq!(colour_map(-3.0), colour_map(0.0));
        assert_eq!(colour_map(7.0), colour_map(1.0));
        assert_eq!(colour_map(f64::NAN), colour_map(0.0));
    }

    #[test]
    fn cell_edges_are_midpoints() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), vec![-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(edges(&[2.0]), vec![1.5, 2.5]);
        assert!(edges(&[]).is_empty());
    }

    #[test]
    fn envelope_keeps_every_extreme() {
        let points: Vec<(f64, f64)> = (0..10_000)
            .map(|k| {
                (
                    k as f64,
                    ((k * 7919) % 1000) as f64 - if k == 4321 { 5000.0 } else { 0.0 },
                )
            })
            .collect();
        let e = envelope(&points, 100);
        assert!(e.len() <= 2 * (100 + 1), "{}", e.len());
        let extreme = |p: &[(f64, f64)]| p.iter().map(|q| q.1).fold(f64::INFINITY, f64::min);
        assert_eq!(extreme(&e), extreme(&points));
        assert!(e.windows(2).all(|w| w[0].0 <= w[1].0), "x order kept");
    }

    #[test]
    fn ranges_skip_non_finite_and_pad() {
        let r = range([0.0, f64::NAN, 10.0, f64::INFINITY].into_iter());
        assert!((r.start + 0.3).abs() < 1e-12 && (r.end - 10.3).abs() < 1e-12);
        let r = range([2.0, 2.0].into_iter());
        assert!(r.start < 2.0 && r.end > 2.0);
        assert_eq!(range(std::iter::empty()), 0.0..1.0);
    }

    #[test]
    fn embedded_font_parses() {
        ensure_font();
        let style = TextStyle::from((FONT, 20).into_font());
        let (w, h) = style.font.box_size("period-1").unwrap();
        assert!(w > 40 && h > 10, "{w}×{h}");
    }
}
