//! A grouped bar chart with optional error bars (the figures of both experiments); drawn as
//! SVG with `plotters` (feature `plots`).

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
    /// Each group's name and bars, one per series (`None`: the series has no value there).
    pub groups: Vec<(String, Vec<Option<Bar>>)>,
}

/// Why a chart could not be drawn.
#[cfg(feature = "plots")]
#[derive(Debug, thiserror::Error)]
#[error("drawing the chart: {0}")]
pub struct ChartError(String);

#[cfg(feature = "plots")]
mod draw {
    use plotters::prelude::*;

    use super::{Chart, ChartError};

    /// The series' colours (Paul Tol's bright scheme, readable in print and by the
    /// colour-blind).
    pub const COLOURS: [RGBColor; 6] = [
        RGBColor(0x44, 0x77, 0xaa),
        RGBColor(0xee, 0x66, 0x77),
        RGBColor(0x22, 0x88, 0x33),
        RGBColor(0xcc, 0xbb, 0x44),
        RGBColor(0x66, 0xcc, 0xee),
        RGBColor(0xaa, 0x33, 0x77),
    ];
    /// The error bars' colour.
    pub const ERROR_COLOUR: RGBColor = RGBColor(0x33, 0x33, 0x33);
    const SIZE_PX: (u32, u32) = (820, 440);
    /// The share of a group's width taken by its bars.
    const GROUP_FILL: f64 = 0.8;

    fn failed(e: impl std::fmt::Display) -> ChartError {
        ChartError(e.to_string())
    }

    impl Chart {
        /// The SVG document: one filled rectangle per bar, a dark grey line per error bar, a
        /// legend with one swatch per series.
        pub fn to_svg(&self) -> Result<String, ChartError> {
            let mut svg = String::new();
            self.draw(SVGBackend::with_string(&mut svg, SIZE_PX).into_drawing_area())?;
            Ok(svg)
        }

        fn draw(
            &self,
            root: DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
        ) -> Result<(), ChartError> {
            root.fill(&WHITE).map_err(failed)?;
            let top = self
                .groups
                .iter()
                .flat_map(|(_, bars)| bars.iter().flatten().map(|b| b.value + b.error))
                .filter(|v| v.is_finite())
                .fold(0.0_f64, f64::max)
                .max(1e-9)
                * 1.45;
            let groups = self.groups.len().max(1) as f64;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(30)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..groups, 0.0..top)
                .map_err(failed)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(0)
                .y_desc(&self.y_label)
                .draw()
                .map_err(failed)?;
            let width = GROUP_FILL / self.series.len().max(1) as f64;
            for (k, name) in self.series.iter().enumerate() {
                let colour = COLOURS[k % COLOURS.len()];
                let left = |g: usize| g as f64 + (1.0 - GROUP_FILL) / 2.0 + width * k as f64;
                let bars = self.groups.iter().enumerate().filter_map(|(g, (_, bars))| {
                    let bar = bars.get(k).copied().flatten()?;
                    let x = left(g);
                    Some(Rectangle::new(
                        [
                            (x + width * 0.05, 0.0),
                            (x + width * 0.95, bar.value.max(0.0)),
                        ],
                        colour.filled(),
                    ))
                });
                chart
                    .draw_series(bars)
                    .map_err(failed)?
                    .label(name)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour.filled())
                    });
                let errors = self.groups.iter().enumerate().filter_map(|(g, (_, bars))| {
                    let bar = bars.get(k).copied().flatten().filter(|b| b.error > 0.0)?;
                    let x = left(g) + width / 2.0;
                    Some(PathElement::new(
                        [
                            (x, (bar.value - bar.error).max(0.0)),
                            (x, bar.value + bar.error),
                        ],
                        ERROR_COLOUR.stroke_width(2),
                    ))
                });
                chart.draw_series(errors).map_err(failed)?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(failed)?;
            let style = ("sans-serif", 14).into_font().color(&BLACK);
            for (g, (name, _)) in self.groups.iter().enumerate() {
                let (x, y) = chart.backend_coord(&(g as f64 + 0.5, 0.0));
                root.draw(&Text::new(
                    name.clone(),
                    (x, y + 8),
                    style.pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Top,
                    )),
                ))
                .map_err(failed)?;
            }
            root.present().map_err(failed)
        }
    }
}

#[cfg(feature = "plots")]
pub use draw::{COLOURS, ERROR_COLOUR};
