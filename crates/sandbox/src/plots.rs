//! Figures as SVG and PNG (plotters): stacked panels of time series, one file pair per figure.
//!
//! Text in PNGs is drawn with ab_glyph, which needs a font: DejaVu Sans ships in `assets/fonts/`
//! (Bitstream Vera licence, `assets/fonts/DejaVuSans-LICENSE.txt`) and is embedded in the binary.

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The font is embedded at compile time, so failure here is a broken build, not bad input.
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| ())
            .expect("embedded DejaVu Sans must parse");
    });
}

/// One line: `y(x)` with a legend label.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// One panel: a set of series sharing a y axis.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

/// One figure: panels stacked vertically over a shared x label.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem: `<stem>.svg` and `<stem>.png`.
    pub stem: String,
    pub title: String,
    pub x_label: String,
    pub panels: Vec<Panel>,
}

const PANEL_HEIGHT: u32 = 300;
const WIDTH: u32 = 1000;
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn bounds(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &panel.series {
        for (&a, &b) in s.x.iter().zip(&s.y) {
            if a.is_finite() && b.is_finite() {
                x = (x.0.min(a), x.1.max(a));
                y = (y.0.min(b), y.1.max(b));
            }
        }
    }
    if !x.0.is_finite() {
        x = (0.0, 1.0);
        y = (-1.0, 1.0);
    }
    if x.1 <= x.0 {
        x.1 = x.0 + 1.0;
    }
    let span = y.1 - y.0;
    let pad = if span > 0.0 {
        0.06 * span
    } else {
        0.5 * y.0.abs().max(1e-6)
    };
    ((x.0, x.1), (y.0 - pad, y.1 + pad))
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| {
        anyhow!(
            "cannot draw the plot `{}`: {}",
            fig.stem,
            crate::plots::sentence(&e)
        )
    };
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(&fig.title, ("sans-serif", 22)).map_err(err)?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    for (area, panel) in areas.into_iter().zip(&fig.panels) {
        let ((x0, x1), (y0, y1)) = bounds(panel);
        let mut chart = ChartBuilder::on(&area)
            .caption(&panel.title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&fig.x_label)
            .y_desc(&panel.y_label)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        for (i, s) in panel.series.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let points =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .map(|(&a, &b)| (a, b));
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(err)?
                .label(s.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        if panel.series.len() > 1 || panel.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Writes `<dir>/<stem>.svg` and `<dir>/<stem>.png`.
pub fn render(fig: &Figure, dir: &Path) -> Result<()> {
    register_font();
    let height = 50 + PANEL_HEIGHT * fig.panels.len().max(1) as u32;
    let svg = dir.join(format!("{}.svg", fig.stem));
    let png = dir.join(format!("{}.png", fig.stem));
    crate::atomic::write_via_path(&svg, |tmp| {
        draw(
            SVGBackend::new(tmp, (WIDTH, height)).into_drawing_area(),
            fig,
        )
    })?;
    crate::atomic::write_via_path(&png, |tmp| {
        draw(
            BitMapBackend::new(tmp, (WIDTH, height)).into_drawing_area(),
            fig,
        )
    })?;
    Ok(())
}

/// A plotting error as a sentence: the innermost message of the backend's error chain (for a
/// file error, the operating system's message), not its debug form.
pub fn sentence(e: &dyn std::error::Error) -> String {
    let mut inner: &dyn std::error::Error = e;
    while let Some(next) = inner.source() {
        inner = next;
    }
    let text = inner.to_string();
    // Some backends print their cause in debug form (`ImageError(IoError(Custom { kind: Other,
    // error: "File too large (os error 27)" }))`): keep the quoted message only.
    if let Some(quoted) = text
        .rfind("error: \"")
        .map(|i| &text[i + 8..])
        .and_then(|rest| rest.split('"').next())
        .filter(|q| !q.is_empty())
    {
        return quoted.to_string();
    }
    if text.is_empty() {
        e.to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    #[derive(Debug)]
    struct Backend(&'static str);
    impl std::fmt::Display for Backend {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(self.0)
        }
    }
    impl std::error::Error for Backend {}

    #[test]
    fn plot_errors_read_as_sentences_without_debug_chains() {
        let e = Backend(
            "Drawing backend error: ImageError(IoError(Custom { kind: Other, error: \"File too \
             large (os error 27)\" }))",
        );
        assert_eq!(super::sentence(&e), "File too large (os error 27)");
        let plain = Backend("No space left on device (os error 28)");
        assert_eq!(super::sentence(&plain), plain.0);
    }
}
