//! A small SVG plot writer for the report: line, dashed and point series over linear axes with
//! round-number ticks, axis labels and a legend. It draws the same plain data the workbench's
//! plots draw (energy sweeps, band plots, rig comparisons), so the two cannot disagree.

use std::fmt::Write;

use super::esc;
use super::svg::n;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Line,
    Dashed,
    Points,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    pub points: Vec<[f64; 2]>,
    pub style: Style,
    pub colour: &'static str,
}

impl Series {
    pub fn new(name: &str, points: Vec<[f64; 2]>, style: Style, colour: &'static str) -> Series {
        Series { name: name.to_string(), points, style, colour }
    }
}

/// A plot: its series and labels; the axes fit the finite points.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// A shaded band of x (e.g. a range), drawn behind the series.
    pub x_band: Option<[f64; 2]>,
    /// A shaded band of y (e.g. a tolerance), drawn behind the series.
    pub y_band: Option<[f64; 2]>,
    /// The y axis's range, where the data's own would mislead (round-off drawn full height).
    pub y_range: Option<[f64; 2]>,
}

/// The colours the report's plots use.
pub const BLUE: &str = "#1f77b4";
pub const ORANGE: &str = "#ff7f0e";
pub const GREEN: &str = "#2ca02c";
pub const RED: &str = "#d62728";
pub const PURPLE: &str = "#9467bd";
pub const GREY: &str = "#7f7f7f";

const W: f64 = 640.0;
const H: f64 = 300.0;
const LEFT: f64 = 64.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 28.0;
const BOTTOM: f64 = 44.0;

/// Round-number ticks covering [lo, hi]: steps of 1, 2 or 5 × 10^k, about five of them.
pub fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return Vec::new();
    }
    let step = crate::units::nice_step((hi - lo) / 5.0);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

fn range(values: impl Iterator<Item = f64>) -> [f64; 2] {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return [0.0, 1.0];
    }
    if hi - lo <= 1e-12 * (1.0 + lo.abs().max(hi.abs())) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return [lo - d, hi + d];
    }
    let pad = 0.04 * (hi - lo);
    [lo - pad, hi + pad]
}

/// A tick's label: as few digits as tell the ticks apart.
fn label(v: f64, step: f64) -> String {
    if v.abs() <= 1e-9 * step.abs() {
        return "0".into();
    }
    if v.abs() >= 1e5 || step.abs() < 1e-3 {
        return crate::units::plain(v, 2);
    }
    let digits = if step > 0.0 { (-step.log10().floor()).max(0.0) as usize } else { 0 };
    format!("{:.*}", digits, v + 0.0)
}

impl Plot {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Plot {
        Plot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_band: None,
            y_band: None,
            y_range: None,
        }
    }

    pub fn with(mut self, s: Series) -> Plot {
        self.series.push(s);
        self
    }

    /// The plot as an `<svg>` element (pixels; it scales with its container).
    pub fn to_svg(&self) -> String {
        let ax = self.axes();
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" class="plot" viewBox="0 0 {W} {H}" role="img" aria-label="{}">"#,
            esc(&self.title)
        );
        let _ = write!(s, r#"<rect x="0" y="0" width="{W}" height="{H}" fill="white"/>"#);
        let _ = write!(s, r#"<text x="{}" y="18" font-size="13" font-weight="bold">{}</text>"#, LEFT, esc(&self.title));
        self.grid(&mut s, &ax);
        self.draw_series(&mut s, &ax);
        self.legend(&mut s, &ax);
        s.push_str("</svg>");
        s
    }

    /// The data ranges and where the legend goes: in the corner where it covers the fewest data
    /// points; where every corner covers some, the y axis grows above the data to make room for
    /// it on top.
    fn axes(&self) -> Axes {
        let pts = || self.series.iter().flat_map(|s| s.points.iter());
        let xr = range(pts().map(|p| p[0]).chain(self.x_band.into_iter().flatten()));
        let mut yr =
            self.y_range.unwrap_or_else(|| range(pts().map(|p| p[1]).chain(self.y_band.into_iter().flatten())));
        let (pw, ph) = (W - LEFT - RIGHT, H - TOP - BOTTOM);
        let legend = (!self.series.is_empty()).then_some((146.0, 15.0 * self.series.len() as f64 + 4.0));
        let mut corner = (true, true); // (top, right)
        if let Some((lw, lh)) = legend {
            let covered = |yr: [f64; 2], top: bool, right: bool| -> usize {
                let x0 = if right { LEFT + pw - 154.0 } else { LEFT + 8.0 };
                let y0 = if top { TOP + 3.0 } else { TOP + ph - 3.0 - lh };
                pts()
                    .filter(|p| p[0].is_finite() && p[1].is_finite())
                    .filter(|p| {
                        let (x, y) = (
                            LEFT + (p[0] - xr[0]) / (xr[1] - xr[0]) * pw,
                            TOP + ph - (p[1] - yr[0]) / (yr[1] - yr[0]) * ph,
                        );
                        x >= x0 - 4.0 && x <= x0 + lw + 4.0 && y >= y0 - 4.0 && y <= y0 + lh + 4.0
                    })
                    .count()
            };
            let best = [(true, true), (true, false), (false, true), (false, false)]
                .into_iter()
                .map(|(t, r)| (covered(yr, t, r), (t, r)))
                .min_by_key(|(c, _)| *c);
            match best {
                Some((0, c)) => corner = c,
                _ if self.y_range.is_none() => {
                    let grow = (yr[1] - yr[0]) * (lh + 10.0) / (ph - lh - 10.0).max(1.0);
                    yr[1] += grow;
                }
                Some((_, c)) => corner = c,
                None => {}
            }
        }
        Axes { xr, yr, corner, legend }
    }

    /// The bands, the grid with its tick labels, the zero line, the frame and the axis labels.
    fn grid(&self, s: &mut String, ax: &Axes) {
        let (pw, ph) = (W - LEFT - RIGHT, H - TOP - BOTTOM);
        if let Some([a, b]) = self.x_band {
            let _ = write!(
                s,
                r##"<rect x="{}" y="{TOP}" width="{}" height="{ph}" fill="#2ca02c" fill-opacity="0.12"/>"##,
                n(ax.x(a.max(ax.xr[0]))),
                n((ax.x(b.min(ax.xr[1])) - ax.x(a.max(ax.xr[0]))).max(0.0))
            );
        }
        if let Some([a, b]) = self.y_band {
            let (ya, yb) = (ax.y(b.min(ax.yr[1])), ax.y(a.max(ax.yr[0])));
            let _ = write!(
                s,
                r##"<rect x="{LEFT}" y="{}" width="{pw}" height="{}" fill="#2ca02c" fill-opacity="0.12"/>"##,
                n(ya),
                n((yb - ya).max(0.0))
            );
        }
        let xt = ticks(ax.xr[0], ax.xr[1]);
        let yt = ticks(ax.yr[0], ax.yr[1]);
        let step = |t: &[f64]| if t.len() > 1 { t[1] - t[0] } else { 1.0 };
        for t in &xt {
            let x = n(ax.x(*t));
            let _ = write!(s, r##"<line x1="{x}" y1="{TOP}" x2="{x}" y2="{}" stroke="#e3e3e3"/>"##, TOP + ph);
            let _ = write!(
                s,
                r#"<text x="{x}" y="{}" font-size="11" text-anchor="middle">{}</text>"#,
                TOP + ph + 15.0,
                label(*t, step(&xt))
            );
        }
        for t in &yt {
            let y = n(ax.y(*t));
            let _ = write!(s, r##"<line x1="{LEFT}" y1="{y}" x2="{}" y2="{y}" stroke="#e3e3e3"/>"##, LEFT + pw);
            let _ = write!(
                s,
                r#"<text x="{}" y="{y}" font-size="11" text-anchor="end" dy="4">{}</text>"#,
                LEFT - 5.0,
                label(*t, step(&yt))
            );
        }
        if ax.yr[0] < 0.0 && ax.yr[1] > 0.0 {
            let y = n(ax.y(0.0));
            let _ = write!(s, r##"<line x1="{LEFT}" y1="{y}" x2="{}" y2="{y}" stroke="#999"/>"##, LEFT + pw);
        }
        let _ = write!(s, r##"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="#555"/>"##);
        let _ = write!(
            s,
            r#"<text x="{}" y="{}" font-size="12" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            H - 8.0,
            esc(&self.x_label)
        );
        let _ = write!(
            s,
            r#"<text x="14" y="{}" font-size="12" text-anchor="middle" transform="rotate(-90 14 {})">{}</text>"#,
            TOP + ph / 2.0,
            TOP + ph / 2.0,
            esc(&self.y_label)
        );
    }

    /// Each series: points as dots, lines as polylines through the finite points.
    fn draw_series(&self, s: &mut String, ax: &Axes) {
        for se in &self.series {
            let finite: Vec<&[f64; 2]> = se.points.iter().filter(|p| p[0].is_finite() && p[1].is_finite()).collect();
            match se.style {
                Style::Points => {
                    for p in finite {
                        let _ = write!(
                            s,
                            r#"<circle cx="{}" cy="{}" r="2.2" fill="{}"/>"#,
                            n(ax.x(p[0])),
                            n(ax.y(p[1])),
                            se.colour
                        );
                    }
                }
                Style::Line | Style::Dashed => {
                    if finite.len() < 2 {
                        continue;
                    }
                    let d: Vec<String> =
                        finite.iter().map(|p| format!("{},{}", n(ax.x(p[0])), n(ax.y(p[1])))).collect();
                    let dash = if se.style == Style::Dashed { r#" stroke-dasharray="6 4""# } else { "" };
                    let _ = write!(
                        s,
                        r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="1.6"{dash}/>"#,
                        d.join(" "),
                        se.colour
                    );
                }
            }
        }
    }

    /// The legend, inside the frame in the corner chosen, on a white ground.
    fn legend(&self, s: &mut String, ax: &Axes) {
        let (pw, ph) = (W - LEFT - RIGHT, H - TOP - BOTTOM);
        let (lx, ly) = match ax.legend {
            Some((_, lh)) => (
                if ax.corner.1 { LEFT + pw - 154.0 } else { LEFT + 8.0 },
                if ax.corner.0 { TOP + 3.0 } else { TOP + ph - 3.0 - lh },
            ),
            None => (0.0, 0.0),
        };
        if let Some((lw, lh)) = ax.legend {
            let _ = write!(
                s,
                r##"<rect x="{lx}" y="{ly}" width="{lw}" height="{lh}" fill="white" fill-opacity="0.85" stroke="#ccc"/>"##,
            );
        }
        for (i, se) in self.series.iter().enumerate() {
            let y = ly + 11.0 + 15.0 * i as f64;
            let x = lx + 4.0;
            match se.style {
                Style::Points => {
                    let _ = write!(s, r#"<circle cx="{}" cy="{}" r="3" fill="{}"/>"#, x + 9.0, y - 4.0, se.colour);
                }
                _ => {
                    let dash = if se.style == Style::Dashed { r#" stroke-dasharray="6 4""# } else { "" };
                    let _ = write!(
                        s,
                        r#"<line x1="{x}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="2"{dash}/>"#,
                        y - 4.0,
                        x + 18.0,
                        y - 4.0,
                        se.colour
                    );
                }
            }
            let _ = write!(s, r#"<text x="{}" y="{y}" font-size="11">{}</text>"#, x + 24.0, esc(&se.name));
        }
    }
}

/// A plot's data ranges, the legend's size and its corner (top, right).
struct Axes {
    xr: [f64; 2],
    yr: [f64; 2],
    corner: (bool, bool),
    legend: Option<(f64, f64)>,
}

impl Axes {
    /// A data x in the plot's coordinates.
    fn x(&self, x: f64) -> f64 {
        LEFT + (x - self.xr[0]) / (self.xr[1] - self.xr[0]) * (W - LEFT - RIGHT)
    }

    /// A data y in the plot's coordinates.
    fn y(&self, y: f64) -> f64 {
        let ph = H - TOP - BOTTOM;
        TOP + ph - (y - self.yr[0]) / (self.yr[1] - self.yr[0]) * ph
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The legend goes where it covers no data: points filling the upper right push it to
    /// another corner.
    #[test]
    fn the_legend_keeps_clear_of_the_data() {
        let pts: Vec<[f64; 2]> = (0..50).map(|i| [f64::from(i) / 49.0, (f64::from(i) / 49.0).powi(4)]).collect();
        let svg = Plot::new("t", "x", "y").with(Series::new("rising", pts, Style::Points, RED)).to_svg();
        // The legend's box: the first rect after the frame with a #ccc stroke.
        let at = svg.find(r##"stroke="#ccc""##).unwrap();
        let rect = &svg[svg[..at].rfind("<rect").unwrap()..at];
        let x: f64 = rect.split("x=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
        assert!(x < 100.0, "the legend sits over the rising data at the right: {rect}");
    }
}
