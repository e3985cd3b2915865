//! A grouped bar chart with optional error bars, written as SVG text by hand (lighter than
//! a plotting crate for two charts).

use std::fmt::Write;

/// One bar: its value and the half-length of its error bar (0 for none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bar {
    /// Height in the chart's unit.
    pub value: f64,
    /// Error bar half-length, same unit.
    pub error: f64,
}

/// A chart: groups along x, one bar per series in each group.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// The y axis' label.
    pub y_label: String,
    /// The series' names (legend), in bar order.
    pub series: Vec<String>,
    /// Each group's name and bars (one per series).
    pub groups: Vec<(String, Vec<Bar>)>,
}

const COLOURS: [&str; 6] = [
    "#4477aa", "#ee6677", "#228833", "#ccbb44", "#66ccee", "#aa3377",
];

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Chart {
    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let (width, height, left, bottom, top) = (820.0, 420.0, 70.0, 60.0, 50.0);
        let plot_h = height - bottom - top;
        let plot_w = width - left - 20.0;
        let max = self
            .groups
            .iter()
            .flat_map(|(_, bars)| bars.iter().map(|b| b.value + b.error))
            .fold(0.0_f64, f64::max)
            .max(1e-9)
            * 1.1;
        let y = |v: f64| top + plot_h * (1.0 - v / max);
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12">"#
        );
        let _ = write!(
            s,
            r#"<rect width="{width}" height="{height}" fill="white"/>"#
        );
        let _ = write!(
            s,
            r#"<text x="{}" y="24" text-anchor="middle" font-size="15">{}</text>"#,
            width / 2.0,
            escape(&self.title)
        );
        for i in 0..=5 {
            let v = max / 1.1 * f64::from(i) / 5.0;
            let _ = write!(
                s,
                r##"<line x1="{left}" x2="{}" y1="{y:.1}" y2="{y:.1}" stroke="#dddddd"/><text x="{}" y="{:.1}" text-anchor="end">{v:.1}</text>"##,
                left + plot_w,
                left - 6.0,
                y(v) + 4.0,
                y = y(v)
            );
        }
        let _ = write!(
            s,
            r#"<text transform="translate(18,{}) rotate(-90)" text-anchor="middle">{}</text>"#,
            top + plot_h / 2.0,
            escape(&self.y_label)
        );
        let group_w = plot_w / self.groups.len().max(1) as f64;
        let bar_w = group_w * 0.8 / self.series.len().max(1) as f64;
        for (g, (name, bars)) in self.groups.iter().enumerate() {
            let x0 = left + group_w * g as f64 + group_w * 0.1;
            for (k, bar) in bars.iter().enumerate() {
                let x = x0 + bar_w * k as f64;
                let colour = COLOURS[k % COLOURS.len()];
                let _ = write!(
                    s,
                    r#"<rect x="{x:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{colour}"/>"#,
                    y(bar.value),
                    bar_w * 0.9,
                    (y(0.0) - y(bar.value)).max(0.0)
                );
                if bar.error > 0.0 {
                    let cx = x + bar_w * 0.45;
                    let _ = write!(
                        s,
                        r#"<line x1="{cx:.1}" x2="{cx:.1}" y1="{:.1}" y2="{:.1}" stroke="black"/>"#,
                        y(bar.value + bar.error),
                        y((bar.value - bar.error).max(0.0))
                    );
                }
            }
            let _ = write!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                x0 + group_w * 0.4,
                top + plot_h + 18.0,
                escape(name)
            );
        }
        for (k, name) in self.series.iter().enumerate() {
            let x = left + 110.0 * k as f64;
            let colour = COLOURS[k % COLOURS.len()];
            let _ = write!(
                s,
                r#"<rect x="{x}" y="{}" width="12" height="12" fill="{colour}"/><text x="{}" y="{}">{}</text>"#,
                height - 26.0,
                x + 16.0,
                height - 16.0,
                escape(name)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}
