//! The paper's figures as SVG (plotters, SVG backend only): box plots of ADE and ARMSE before
//! and after per group (Figs. 5–6), and each participant's top-view trajectories of the learnt
//! policy before and after training, with the target and the ideal path (Figs. 5a/6a).

use crate::analysis::WriteError;
use crate::analysis::write_error::{out_folder, svg_file};
use crate::folder::Folder;
use std::path::Path;

use plotters::prelude::*;

use super::cohort::{Cohort, Comparison, Participant};
use super::table::{Line, Metric, Test, values};
use crate::math::quantile::{TukeyBox, tukey_box};
use crate::math::{SkillParams, WORKSPACE_HALF};
use crate::study::Group;

const BLUE_IDEAL: RGBColor = RGBColor(40, 90, 200);
const RED_YOU: RGBColor = RGBColor(200, 40, 40);
const GREY: RGBColor = RGBColor(120, 120, 120);

/// Every figure into `dir`; returns the files written.
pub fn svg(
    cohort: &Cohort,
    lines: &[Line],
    skills: &std::collections::BTreeMap<String, SkillParams>,
    dir: &Path,
) -> Result<Vec<String>, WriteError> {
    let folder = out_folder(dir)?;
    let mut files = Vec::new();
    for c in &cohort.comparisons {
        for metric in [Metric::Ade, Metric::Armse] {
            let name = format!("box_{}_{}_{metric}.svg", c.name, c.skill);
            boxes(cohort, c, metric, lines, &folder, &name)?;
            files.push(name);
        }
    }
    for who in &cohort.participants {
        for c in &cohort.comparisons {
            let name = format!("trajectory_{}_{}.svg", who.id, c.skill);
            let skill = skills.get(&c.skill).copied().unwrap_or(SkillParams::S1);
            trajectories(who, c, skill, &folder, &name)?;
            files.push(name);
        }
    }
    Ok(files)
}

/// Before in light grey with hollow points, after in dark blue with filled ones: the two differ
/// in lightness and in shape, so they read apart in greyscale print too.
const BEFORE: RGBColor = RGBColor(150, 150, 150);
const AFTER: RGBColor = RGBColor(25, 55, 140);

/// Box plots of one metric: for each group, before and after, every participant's value a
/// point, each participant's before and after joined, a legend, and each group's n and p.
fn boxes(
    cohort: &Cohort,
    c: &Comparison,
    metric: Metric,
    lines: &[Line],
    folder: &Folder,
    name: &str,
) -> Result<(), WriteError> {
    svg_file(folder, name, (720, 480), |root| {
        root.fill(&WHITE)?;
        // plotters never finishes an axis whose end is not a finite f32: keep the values, and the
        // axis, finite (a participant with a value that is not is drawn with neither).
        let paired = |g: Group| -> Vec<(f64, f64)> {
            values(cohort, g, &c.before, metric)
                .into_iter()
                .zip(values(cohort, g, &c.after, metric))
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect()
        };
        let groups: Vec<(Group, Vec<(f64, f64)>)> =
            Group::ALL.iter().map(|&g| (g, paired(g))).collect();
        let top = groups
            .iter()
            .flat_map(|(_, v)| v.iter().flat_map(|&(a, b)| [a, b]))
            .fold(0.0f64, f64::max)
            .clamp(1e-9, 1e30)
            * 1.45;
        // The x axis is numeric, a box at 0.5, 1.5, 2.5, 3.5, named by the label formatter.
        let names: Vec<String> = Group::ALL
            .iter()
            .flat_map(|&g| {
                [
                    format!("{} before", g.name()),
                    format!("{} after", g.name()),
                ]
            })
            .collect();
        let name_at = move |x: &f32| -> String {
            let k = (*x - 0.5).round();
            if (*x - 0.5 - k).abs() < 1e-3 && k >= 0.0 {
                names.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("{} — {}", metric.name().to_uppercase(), c.label()),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(34)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0f32..4.0f32, 0.0f32..top as f32)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(9)
            .y_desc(metric.name().to_uppercase())
            .x_label_formatter(&name_at)
            .draw()?;
        for (k, (g, pairs)) in groups.iter().enumerate() {
            if pairs.is_empty() {
                continue;
            }
            let p = wilcoxon_p(lines, *g, c, metric);
            let label = format!("{}: n = {}, p = {p}", g.name(), pairs.len());
            group_boxes(&mut chart, k, pairs, label, top)?;
        }
        box_legend(&mut chart, c)
    })
}

/// What a figure's drawing returns.
type Drawn = Result<(), Box<dyn std::error::Error + Send + Sync>>;

/// A box plot's chart: boxes along x, the metric up y.
type BoxChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf32, plotters::coord::types::RangedCoordf32>,
>;

/// The `k`th group's two boxes, its participants' points before and after, each joined, and
/// `label` (its n and p) above them.
fn group_boxes(
    chart: &mut BoxChart,
    k: usize,
    pairs: &[(f64, f64)],
    label: String,
    top: f64,
) -> Drawn {
    let (pre, post) = (2.0 * k as f32 + 0.5, 2.0 * k as f32 + 1.5);
    let (a, b): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
    for (x, v, colour) in [(pre, &a, BEFORE), (post, &b, AFTER)] {
        if let Some(t) = tukey_box(v) {
            chart.draw_series(box_lines(x, t, colour))?;
        }
    }
    // Each participant's change, joined.
    chart.draw_series(pairs.iter().map(|&(x, y)| {
        PathElement::new(
            [(pre, x as f32), (post, y as f32)],
            BLACK.mix(0.25).stroke_width(1),
        )
    }))?;
    chart.draw_series(
        a.iter()
            .map(|&x| Circle::new((pre, x as f32), 4, BEFORE.stroke_width(2))),
    )?;
    chart.draw_series(
        b.iter()
            .map(|&y| Circle::new((post, y as f32), 4, AFTER.filled())),
    )?;
    chart.draw_series(std::iter::once(Text::new(
        label,
        (pre - 0.4, top as f32 * 0.76),
        ("sans-serif", 13).into_font(),
    )))?;
    Ok(())
}

/// The p of a group's paired test of the metric, as the figure writes it.
fn wilcoxon_p(lines: &[Line], g: Group, c: &Comparison, metric: Metric) -> String {
    let test = lines.iter().find(|l| {
        l.group == g.name()
            && l.comparison == c.label()
            && l.metric == metric.name()
            && l.test == Test::Wilcoxon
    });
    test.and_then(|l| l.p).map_or("—".to_string(), |p| {
        if p < 1e-3 {
            format!("{p:.2e}")
        } else {
            format!("{p:.4}")
        }
    })
}

/// The legend: what the boxes, the points and the lines are.
fn box_legend<'a, 'b: 'a>(chart: &mut BoxChart<'a, 'b>, c: &Comparison) -> Drawn {
    for (text, colour, filled) in [
        (format!("before ({})", c.before), BEFORE, false),
        (format!("after ({})", c.after), AFTER, true),
    ] {
        chart
            .draw_series(std::iter::empty::<Circle<(f32, f32), i32>>())?
            .label(text)
            .legend(move |(x, y)| {
                let style = if filled {
                    colour.filled()
                } else {
                    colour.stroke_width(2)
                };
                Circle::new((x + 8, y), 4, style)
            });
    }
    chart
        .draw_series(std::iter::empty::<Circle<(f32, f32), i32>>())?
        .label("one participant, before → after")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK.mix(0.25)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperMiddle)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// A Tukey box at `x` as lines: the box from q1 to q3 with its median, and whiskers with caps
/// that end at data. (plotters' own `Boxplot` ends them at the fences, past the data.)
fn box_lines(x: f32, t: TukeyBox, colour: RGBColor) -> Vec<PathElement<(f32, f32)>> {
    let (half, cap) = (0.125, 0.06);
    let y = |v: f64| v as f32;
    let style = colour.stroke_width(2);
    let outline = vec![
        (x - half, y(t.q1)),
        (x + half, y(t.q1)),
        (x + half, y(t.q3)),
        (x - half, y(t.q3)),
        (x - half, y(t.q1)),
    ];
    [
        outline,
        vec![(x - half, y(t.median)), (x + half, y(t.median))],
        vec![(x, y(t.q1)), (x, y(t.low))],
        vec![(x, y(t.q3)), (x, y(t.high))],
        vec![(x - cap, y(t.low)), (x + cap, y(t.low))],
        vec![(x - cap, y(t.high)), (x + cap, y(t.high))],
    ]
    .into_iter()
    .map(|points| PathElement::new(points, style))
    .collect()
}

/// The learnt policy's path before and after, the ideal path, and the target, seen from above.
fn trajectories(
    who: &Participant,
    c: &Comparison,
    skill: SkillParams,
    folder: &Folder,
    name: &str,
) -> Result<(), WriteError> {
    svg_file(folder, name, (660, 480), |whole| {
        whole.fill(&WHITE)?;
        // The legend in a column of its own, right of the workspace, where it covers no path.
        let (root, key) = whole.split_horizontally(480);
        let root = &root;
        let h = WORKSPACE_HALF;
        // A path the learner did not settle on is wherever LSPI stopped: the caption says so.
        let unsettled: Vec<&str> = [&c.before, &c.after]
            .into_iter()
            .filter(|ph| who.phases.get(*ph).is_some_and(|d| !d.converged))
            .map(|ph| ph.as_str())
            .collect();
        let note = if unsettled.is_empty() {
            String::new()
        } else {
            format!(" (unsettled: {})", unsettled.join(", "))
        };
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("{} ({}) — {}{note}", who.id, who.group.name(), c.label()),
                ("sans-serif", 16),
            )
            .margin(12)
            .x_label_area_size(30)
            .y_label_area_size(36)
            .build_cartesian_2d(-h..h, -h..h)?;
        chart
            .configure_mesh()
            .x_desc("r1 (mm)")
            .y_desc("r2 (mm)")
            .draw()?;
        match skill {
            SkillParams::Point { target, .. } => {
                chart.draw_series(std::iter::once(Cross::new(
                    (target[0], target[1]),
                    6,
                    BLACK.stroke_width(2),
                )))?;
            }
            SkillParams::Line { alpha, d, .. } => {
                let (n, along) = ((alpha.cos(), alpha.sin()), (-alpha.sin(), alpha.cos()));
                let on = (-d * n.0, -d * n.1);
                let ends = [-3.0 * h, 3.0 * h].map(|s| (on.0 + s * along.0, on.1 + s * along.1));
                chart.draw_series(LineSeries::new(ends, BLACK.stroke_width(2)))?;
            }
        }
        let ideal = &who.phases[&c.after].ideal;
        // The ideal path wide and pale underneath, so that a learnt path on top of it still shows.
        let draw = [
            (ideal, BLUE_IDEAL.mix(0.45), 6, "ideal".to_string()),
            (
                &who.phases[&c.before].trajectory,
                GREY.mix(1.0),
                2,
                format!("learnt before ({})", c.before),
            ),
            (
                &who.phases[&c.after].trajectory,
                RED_YOU.mix(1.0),
                2,
                format!("learnt after ({})", c.after),
            ),
        ];
        let font = ("sans-serif", 13).into_font();
        let row = |k: i32| 60 + 24 * k;
        for (k, (points, colour, width, label)) in draw.into_iter().enumerate() {
            let pts: Vec<(f64, f64)> = points.iter().map(|p| (p[0], p[1])).collect();
            chart.draw_series(LineSeries::new(pts, colour.stroke_width(width)))?;
            let y = row(k as i32 + 1);
            key.draw(&PathElement::new(
                [(6, y), (28, y)],
                colour.stroke_width(width),
            ))?;
            key.draw(&Text::new(label, (34, y - 7), font.clone()))?;
        }
        let target = match skill {
            SkillParams::Point { .. } => {
                key.draw(&Cross::new((17, row(0)), 6, BLACK.stroke_width(2)))?;
                "target"
            }
            SkillParams::Line { .. } => {
                key.draw(&PathElement::new(
                    [(6, row(0)), (28, row(0))],
                    BLACK.stroke_width(2),
                ))?;
                "target line"
            }
        };
        key.draw(&Text::new(target, (34, row(0) - 7), font))?;
        Ok(())
    })
}
