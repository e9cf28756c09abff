//! Plots of a study's results (plotters, SVG and PNG): durations over one parameter (lines) or two
//! (heat maps), satellite velocity and spin-down, and peak hand force against the suit threshold.

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use studies::study::{Design, Values};
use studies::{CaseRecord, Study};

const FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
static FONT_ONCE: Once = Once::new();

/// PNG text needs a registered font (plotters' ab_glyph backend has no system fonts).
pub fn register_font() {
    FONT_ONCE.call_once(|| {
        // The font is committed and known good; a failure here is a broken asset.
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("assets/fonts/DejaVuSans.ttf is not a valid font"));
    });
}

/// Viridis (matplotlib's perceptually uniform map), from nine of its published anchor colours,
/// interpolated linearly; `v` is clamped into `[lo, hi]`.
fn viridis(v: f64, lo: f64, hi: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let u = if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let f = u * (ANCHORS.len() - 1) as f64;
    let i = (f.floor() as usize).min(ANCHORS.len() - 2);
    let w = f - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + w * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn err<E: std::error::Error>(e: E) -> anyhow::Error {
    anyhow!("cannot draw the plot: {}", crate::plots::sentence(&e))
}

const SIZE: (u32, u32) = (900, 560);

/// One line series: label, y values (None where the case failed), colour.
struct Series<'a> {
    label: &'a str,
    y: Vec<Option<f64>>,
    color: RGBColor,
}

fn bounds(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        return (lo - 0.5 - 0.05 * lo.abs(), hi + 0.5 + 0.05 * hi.abs());
    }
    let pad = 0.06 * (hi - lo);
    (lo - pad, hi + pad)
}

#[allow(clippy::too_many_arguments)]
fn draw_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    series: &[Series],
    hline: Option<(f64, &str)>,
    points_only: bool,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = bounds(x.iter().copied());
    let mut ys: Vec<f64> = series
        .iter()
        .flat_map(|s| s.y.iter().flatten().copied())
        .collect();
    if let Some((h, _)) = hline {
        ys.push(h);
        ys.push(0.0);
    }
    let (y0, y1) = bounds(ys.into_iter());
    // Room above the data for the legend box.
    let y1 = y1 + 0.15 * (y1 - y0);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(85)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let decimals = |span: f64| (1.0 - span.log10().floor()).clamp(0.0, 10.0) as usize;
    let (dx, dy) = (decimals(x1 - x0), decimals(y1 - y0));
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|v| format!("{v:.dx$}"))
        .y_label_formatter(&|v| format!("{v:.dy$}"))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(err)?;
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    for s in series {
        let pts: Vec<(f64, f64)> = order
            .iter()
            .filter_map(|&i| s.y[i].map(|y| (x[i], y)))
            .collect();
        let color = s.color;
        if points_only {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(err)?
                .label(s.label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(err)?
                .label(s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(err)?;
        }
    }
    if let Some((h, label)) = hline {
        chart
            .draw_series(LineSeries::new(vec![(x0, h), (x1, h)], RED.stroke_width(2)))
            .map_err(err)?
            .label(label)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn draw_heat<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    xv: &[f64],
    yv: &[f64],
    z: &[Option<f64>],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (nx, ny) = (xv.len(), yv.len());
    let finite: Vec<f64> = z
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (lo.min(0.0), lo.max(0.0) + 1.0)
    };
    let (main, bar) = area.split_horizontally(SIZE.0 - 110);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
        .map_err(err)?;
    let fmt = |vals: &[f64], v: f64| -> String {
        let i = v.floor() as usize;
        if (v - v.floor() - 0.5).abs() < 1e-6 && i < vals.len() {
            format!("{:.4}", vals[i])
                .trim_end_matches('0')
                .trim_end_matches('.')
                .to_string()
        } else {
            String::new()
        }
    };
    let xs = xv.to_vec();
    let ys = yv.to_vec();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(nx * 2 + 1)
        .y_labels(ny * 2 + 1)
        .x_label_formatter(&|v| fmt(&xs, *v))
        .y_label_formatter(&|v| fmt(&ys, *v))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(err)?;
    for i in 0..nx {
        for j in 0..ny {
            let cell = z[i * ny + j];
            let color = match cell {
                Some(v) if v.is_finite() => viridis(v, lo, hi),
                _ => RGBColor(180, 180, 180),
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(i as f64, j as f64), (i as f64 + 1.0, j as f64 + 1.0)],
                    color.filled(),
                )))
                .map_err(err)?;
            if nx <= 12 && ny <= 12 {
                let text = cell
                    .map(|v| format!("{v:.2}"))
                    .unwrap_or_else(|| "fail".into());
                let shade = cell.map(|v| (v - lo) / (hi - lo)).unwrap_or(1.0);
                let tcolor = if shade > 0.6 { BLACK } else { WHITE };
                chart
                    .draw_series(std::iter::once(Text::new(
                        text,
                        (i as f64 + 0.2, j as f64 + 0.55),
                        ("sans-serif", 12).into_font().color(&tcolor),
                    )))
                    .map_err(err)?;
            }
        }
    }
    // Colour bar.
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(50)
        .margin_bottom(50)
        .margin_right(50)
        .y_label_area_size(0)
        .right_y_label_area_size(45)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    let steps = 64;
    cb.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * k as f64 / steps as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new([(0.0, a), (1.0, b)], viridis(a, lo, hi).filled())
    }))
    .map_err(err)?;
    Ok(())
}

/// Draw the same picture to `<base>.svg` and `<base>.png`.
fn both(
    base: &Path,
    draw: impl Fn(&DrawingArea<SVGBackend, Shift>) -> Result<()>,
    draw_png: impl Fn(&DrawingArea<BitMapBackend, Shift>) -> Result<()>,
) -> Result<()> {
    let svg = base.with_extension("svg");
    crate::atomic::write_via_path(&svg, |tmp| {
        let root = SVGBackend::new(tmp, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        draw(&root)?;
        root.present().map_err(err)?;
        Ok(())
    })?;
    let png = base.with_extension("png");
    crate::atomic::write_via_path(&png, |tmp| {
        let root = BitMapBackend::new(tmp, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        draw_png(&root)?;
        root.present().map_err(err)?;
        Ok(())
    })
}

fn metric(records: &[CaseRecord], name: &str) -> Vec<Option<f64>> {
    records
        .iter()
        .map(|r| r.outcome.as_ref().and_then(|o| o.metric(name)))
        .collect()
}

const BLUE_: RGBColor = RGBColor(31, 119, 180);
const ORANGE_: RGBColor = RGBColor(255, 127, 14);
const GREEN_: RGBColor = RGBColor(44, 160, 44);

/// Write the study's plots into `out`; returns the file stems written.
pub fn study_plots(
    study: &Study,
    records: &[CaseRecord],
    out: &Path,
    suit_threshold: f64,
) -> Result<Vec<String>> {
    register_font();
    let mut written = Vec::new();
    if records.is_empty() {
        return Ok(written);
    }
    let p0 = &study.parameters[0].path;
    let x: Vec<f64> = records
        .iter()
        .map(|r| r.params.get(p0).copied().unwrap_or(f64::NAN))
        .collect();
    let points_only = study.parameters.len() > 1;
    let dur = || {
        vec![
            Series {
                label: "longest contact [s]",
                y: metric(records, "contact_duration_s"),
                color: BLUE_,
            },
            Series {
                label: "longest seated [s]",
                y: metric(records, "longest_seated_s"),
                color: ORANGE_,
            },
            Series {
                label: "total seated [s]",
                y: metric(records, "time_seated_s"),
                color: GREEN_,
            },
        ]
    };
    let note = if points_only { " (all cases)" } else { "" };
    let t = format!("{}: contact and seated time{note}", study.name);
    both(
        &out.join("durations"),
        |a| draw_lines(a, &t, p0, "s", &x, &dur(), None, points_only),
        |a| draw_lines(a, &t, p0, "s", &x, &dur(), None, points_only),
    )?;
    written.push("durations".to_string());

    let sat = |a_top: &dyn Fn(&str, &[Series]) -> Result<()>,
               a_bot: &dyn Fn(&str, &[Series]) -> Result<()>|
     -> Result<()> {
        a_top(
            "satellite final X velocity [m/s]",
            &[Series {
                label: "v_x final",
                y: metric(records, "sat_final_vx_m_per_s"),
                color: BLUE_,
            }],
        )?;
        a_bot(
            "spin-down [deg/s]",
            &[Series {
                label: "spin-down",
                y: metric(records, "spin_down_deg_per_s"),
                color: ORANGE_,
            }],
        )
    };
    let t = format!("{}: satellite velocity and spin-down{note}", study.name);
    both(
        &out.join("satellite"),
        |a| {
            let (top, bot) = a.split_vertically(SIZE.1 / 2);
            sat(
                &|y, s| draw_lines(&top, &t, p0, y, &x, s, None, points_only),
                &|y, s| draw_lines(&bot, "", p0, y, &x, s, None, points_only),
            )
        },
        |a| {
            let (top, bot) = a.split_vertically(SIZE.1 / 2);
            sat(
                &|y, s| draw_lines(&top, &t, p0, y, &x, s, None, points_only),
                &|y, s| draw_lines(&bot, "", p0, y, &x, s, None, points_only),
            )
        },
    )?;
    written.push("satellite".to_string());

    let hand = || {
        vec![Series {
            label: "peak hand force",
            y: metric(records, "peak_hand_force_n"),
            color: BLUE_,
        }]
    };
    let t = format!(
        "{}: peak hand force vs the suit threshold{note}",
        study.name
    );
    let label = format!("suit threshold {suit_threshold} N");
    both(
        &out.join("hand_force"),
        |a| {
            draw_lines(
                a,
                &t,
                p0,
                "N",
                &x,
                &hand(),
                Some((suit_threshold, &label)),
                points_only,
            )
        },
        |a| {
            draw_lines(
                a,
                &t,
                p0,
                "N",
                &x,
                &hand(),
                Some((suit_threshold, &label)),
                points_only,
            )
        },
    )?;
    written.push("hand_force".to_string());

    // Heat maps for two-parameter grids (records sorted by case = row-major, second axis fastest).
    if study.design == Design::Grid
        && study.parameters.len() == 2
        && records.len() == study.n_cases()
    {
        let (Values::Grid(xv), Values::Grid(yv)) =
            (&study.parameters[0].values, &study.parameters[1].values)
        else {
            return Ok(written);
        };
        let p1 = &study.parameters[1].path;
        // One line per value of the second parameter.
        let labels: Vec<String> = yv.iter().map(|y| format!("{p1} = {y}")).collect();
        let ny = yv.len();
        let by_second = |name: &str| -> Vec<Series> {
            let all = metric(records, name);
            labels
                .iter()
                .enumerate()
                .map(|(j, label)| Series {
                    label,
                    // Only this line's cases carry values; the others are gaps.
                    y: all
                        .iter()
                        .enumerate()
                        .map(|(k, v)| if k % ny == j { *v } else { None })
                        .collect(),
                    color: viridis(j as f64, 0.0, (ny.max(2) - 1) as f64 * 1.15),
                })
                .collect()
        };
        let threshold_label = format!("suit threshold {suit_threshold} N");
        for (stem, name, title, unit, hline) in [
            (
                "lines_seated",
                "longest_seated_s",
                "longest seated interval",
                "s",
                None,
            ),
            (
                "lines_contact",
                "contact_duration_s",
                "longest contact",
                "s",
                None,
            ),
            (
                "lines_hand_force",
                "peak_hand_force_n",
                "peak hand force vs the suit threshold",
                "N",
                Some((suit_threshold, threshold_label.as_str())),
            ),
        ] {
            let t = format!("{}: {title}", study.name);
            both(
                &out.join(stem),
                |a| draw_lines(a, &t, p0, unit, &x, &by_second(name), hline, false),
                |a| draw_lines(a, &t, p0, unit, &x, &by_second(name), hline, false),
            )?;
            written.push(stem.to_string());
        }
        for (stem, name, title) in [
            ("heat_contact", "contact_duration_s", "longest contact [s]"),
            (
                "heat_seated",
                "longest_seated_s",
                "longest seated interval [s]",
            ),
            ("heat_spin_down", "spin_down_deg_per_s", "spin-down [deg/s]"),
            (
                "heat_vx",
                "sat_final_vx_m_per_s",
                "satellite final X velocity [m/s]",
            ),
            (
                "heat_hand_force",
                "peak_hand_force_n",
                "peak hand force [N]",
            ),
        ] {
            let z = metric(records, name);
            let t = format!("{}: {title}", study.name);
            both(
                &out.join(stem),
                |a| draw_heat(a, &t, p0, p1, xv, yv, &z),
                |a| draw_heat(a, &t, p0, p1, xv, yv, &z),
            )?;
            written.push(stem.to_string());
        }
    }
    Ok(written)
}
