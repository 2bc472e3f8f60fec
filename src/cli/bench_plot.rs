//! `armviz bench --plot`: per scene, box plots of search time (log scale) and path length for
//! each planner, its success rate under its name (Planner Arena's view, from one run).

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, SegmentValue, ValueFormatter};
use plotters::prelude::*;

use super::CliError;
use crate::scene::bench::{BoxStats, PlannerRuns};
use crate::view::planner_colour;

/// Picture width, and the height of one scene's row, pixels.
pub const WIDTH: u32 = 1000;
pub const ROW_HEIGHT: u32 = 300;

/// Half a box's width, pixels.
const HALF_BOX: i32 = 28;

/// plotters draws text with the fonts registered under a family name; egui's own font comes
/// with the window already, so the picture needs no system fonts.
const FAMILY: &str = "sans-serif";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are egui's shipped font; should they fail to parse, text is left out.
        let _ = plotters::style::register_font(
            FAMILY,
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        );
    });
}

/// One box to draw: its planner's colour and numbers (None: no value, e.g. nothing solved).
struct Column {
    label: String,
    colour: RGBColor,
    stats: Option<BoxStats>,
}

/// The picture of `runs` (in their order, one row per scene) as RGB pixels, `WIDTH` wide.
pub fn picture(runs: &[PlannerRuns]) -> Result<image::RgbImage, String> {
    register_font();
    let mut scenes: Vec<&str> = Vec::new();
    for run in runs {
        if !scenes.contains(&run.scene.as_str()) {
            scenes.push(&run.scene);
        }
    }
    let height = ROW_HEIGHT * scenes.len().max(1) as u32;
    let mut pixels = vec![0u8; (WIDTH * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let rows = root.split_evenly((scenes.len().max(1), 1));
        for (row, scene) in rows.iter().zip(&scenes) {
            let here: Vec<&PlannerRuns> = runs.iter().filter(|r| r.scene == *scene).collect();
            let columns = |values: &dyn Fn(&PlannerRuns) -> Vec<f64>| -> Vec<Column> {
                here.iter()
                    .map(|r| {
                        let [red, green, blue] = planner_colour(r.planner);
                        Column {
                            label: format!(
                                "{} ({}/{})",
                                r.planner.name(),
                                r.solved(),
                                r.queries.len()
                            ),
                            colour: RGBColor(red, green, blue),
                            stats: BoxStats::of(&values(r)),
                        }
                    })
                    .collect()
            };
            let (left, right) = row.split_horizontally(WIDTH / 2);
            let times = columns(&|r| r.times_ms());
            let (lo, hi) = span(&times, 1e-3);
            // Whole decades around the values, so the log axis has labelled ticks.
            let (lo, hi) = (
                10f64.powf(lo.log10().floor()),
                10f64.powf(hi.log10().ceil()).max(10.0 * lo),
            );
            let title = format!("{scene}: search time, ms (log scale)");
            panel(&root, &left, &title, (lo..hi).log_scale(), &times)?;
            let lengths = columns(&|r| r.path_lengths());
            let (lo, hi) = span(&lengths, f64::NEG_INFINITY);
            let pad = 0.1 * (hi - lo).max(0.1);
            let title = format!("{scene}: path length, rad");
            panel(
                &root,
                &right,
                &title,
                (lo - pad).max(0.0)..hi + pad,
                &lengths,
            )?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    image::RgbImage::from_raw(WIDTH, height, pixels)
        .ok_or_else(|| "the plot's buffer has the wrong size".to_string())
}

/// The smallest and largest value of every box, at least `floor`; (1, 10) when there are none.
fn span(columns: &[Column], floor: f64) -> (f64, f64) {
    let (lo, hi) = columns
        .iter()
        .filter_map(|c| c.stats.as_ref().map(BoxStats::extent))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (a, b)| {
            (lo.min(a), hi.max(b))
        });
    if lo.is_finite() {
        (lo.max(floor), hi.max(lo.max(floor)))
    } else {
        (1.0, 10.0)
    }
}

/// One chart: a box per column over a segmented axis of planners, on `y`.
fn panel<Y>(
    root: &DrawingArea<BitMapBackend, Shift>,
    area: &DrawingArea<BitMapBackend, Shift>,
    title: &str,
    y: Y,
    columns: &[Column],
) -> Result<(), String>
where
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let error = |e: DrawingAreaErrorKind<_>| e.to_string();
    let count = columns.len().max(1) as i32;
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FAMILY, 18))
        .margin(12)
        .x_label_area_size(28)
        .y_label_area_size(56)
        .build_cartesian_2d((0..count - 1).into_segmented(), y)
        .map_err(error)?;
    let label = |v: &SegmentValue<i32>| match v {
        SegmentValue::CenterOf(i) => columns
            .get(*i as usize)
            .map_or(String::new(), |c| c.label.clone()),
        _ => String::new(),
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(RGBColor(238, 238, 238))
        .x_labels(columns.len().max(1))
        .x_label_formatter(&label)
        .y_label_formatter(&|v: &f64| tick_label(*v))
        .label_style((FAMILY, 13))
        .draw()
        .map_err(error)?;
    // Boxes are drawn in pixels around each planner's centre: the axis only places them.
    for (i, column) in columns.iter().enumerate() {
        let Some(stats) = &column.stats else {
            continue;
        };
        let at = |v: f64| chart.backend_coord(&(SegmentValue::CenterOf(i as i32), v));
        let (x, q1) = at(stats.q1);
        let (_, q3) = at(stats.q3);
        let (_, median) = at(stats.median);
        let (_, low) = at(stats.low_whisker);
        let (_, high) = at(stats.high_whisker);
        let colour = column.colour;
        let thick = colour.stroke_width(2);
        let elements = [
            Rectangle::new(
                [(x - HALF_BOX, q3), (x + HALF_BOX, q1)],
                colour.mix(0.35).filled(),
            ),
            Rectangle::new([(x - HALF_BOX, q3), (x + HALF_BOX, q1)], thick),
        ];
        for element in elements {
            root.draw(&element).map_err(error)?;
        }
        let lines = [
            [(x - HALF_BOX, median), (x + HALF_BOX, median)],
            [(x, q3), (x, high)],
            [(x, q1), (x, low)],
            [(x - HALF_BOX / 2, high), (x + HALF_BOX / 2, high)],
            [(x - HALF_BOX / 2, low), (x + HALF_BOX / 2, low)],
        ];
        for line in lines {
            root.draw(&PathElement::new(line, BLACK.stroke_width(2)))
                .map_err(error)?;
        }
        for &v in &stats.outliers {
            let (ox, oy) = at(v);
            root.draw(&Circle::new((ox, oy), 3, colour.stroke_width(1)))
                .map_err(error)?;
        }
    }
    Ok(())
}

/// A tick's number without trailing zeros: 0.1, 2.5, 1000.
fn tick_label(v: f64) -> String {
    let text = format!("{v:.3}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Writes the picture of `runs` to `path` as PNG.
pub fn write(path: &Path, runs: &[PlannerRuns]) -> Result<(), CliError> {
    let picture = picture(runs).map_err(|e| CliError::job(format!("--plot: {e}")))?;
    picture
        .save_with_format(path, image::ImageFormat::Png)
        .map_err(|e| CliError::job(format!("{}: cannot write: {e}", path.display())))?;
    eprintln!(
        "armviz: {} ({}x{}, {} scene(s))",
        path.display(),
        picture.width(),
        picture.height(),
        picture.height() / ROW_HEIGHT
    );
    Ok(())
}
