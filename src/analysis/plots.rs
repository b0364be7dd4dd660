//! The paper's figures as SVG (plotters, SVG backend only): box plots of ADE and ARMSE before
//! and after per group (Figs. 5–6), and each participant's top-view trajectories of the learnt
//! policy before and after training, with the target and the ideal path (Figs. 5a/6a).

use crate::analysis::WriteError;
use crate::analysis::write_error::{out_folder, svg_file};
use crate::folder::Folder;
use std::path::Path;

use plotters::prelude::*;

use super::cohort::{Cohort, Comparison, Participant};
use super::table::{Metric, values};
use crate::math::{SkillParams, WORKSPACE_HALF};
use crate::study::Group;

const BLUE_IDEAL: RGBColor = RGBColor(40, 90, 200);
const RED_YOU: RGBColor = RGBColor(200, 40, 40);
const GREY: RGBColor = RGBColor(120, 120, 120);

/// Every figure into `dir`; returns the files written.
pub fn svg(
    cohort: &Cohort,
    skills: &std::collections::BTreeMap<String, SkillParams>,
    dir: &Path,
) -> Result<Vec<String>, WriteError> {
    let folder = out_folder(dir)?;
    let mut files = Vec::new();
    for c in &cohort.comparisons {
        for metric in [Metric::Ade, Metric::Armse] {
            let name = format!("box_{}_{}_{metric}.svg", c.name, c.skill);
            boxes(cohort, c, metric, &folder, &name)?;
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

/// Box plots of one metric: for each group, before and after.
fn boxes(
    cohort: &Cohort,
    c: &Comparison,
    metric: Metric,
    folder: &Folder,
    name: &str,
) -> Result<(), WriteError> {
    svg_file(folder, name, (640, 420), |root| {
        root.fill(&WHITE)?;
        let series: Vec<(String, Vec<f64>)> = Group::ALL
            .iter()
            .flat_map(|&g| {
                [(&c.before, "pre"), (&c.after, "post")].map(|(phase, when)| {
                    (
                        format!("{} {when}", g.name()),
                        values(cohort, g, phase, metric),
                    )
                })
            })
            .collect();
        // plotters never finishes an axis whose end is not a finite f32: keep the values, and the
        // axis, finite.
        let series: Vec<(String, Vec<f64>)> = series
            .into_iter()
            .map(|(l, v)| (l, v.into_iter().filter(|x| x.is_finite()).collect()))
            .collect();
        let top = series
            .iter()
            .flat_map(|(_, v)| v.iter().copied())
            .fold(0.0f64, f64::max)
            .clamp(1e-9, 1e30)
            * 1.1;
        let labels: Vec<String> = series.iter().map(|(l, _)| l.clone()).collect();
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("{} — {}", metric.name().to_uppercase(), c.label()),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(34)
            .y_label_area_size(56)
            .build_cartesian_2d(labels.into_segmented(), 0.0f32..top as f32)?;
        chart
            .configure_mesh()
            .y_desc(metric.name().to_uppercase())
            .x_label_formatter(&|v| match v {
                SegmentValue::CenterOf(s) | SegmentValue::Exact(s) => s.to_string(),
                SegmentValue::Last => String::new(),
            })
            .draw()?;
        let boxes = series
            .iter()
            .filter(|(_, v)| !v.is_empty())
            .map(|(label, v)| {
                let colour = if label.contains("post") {
                    BLUE_IDEAL
                } else {
                    GREY
                };
                Boxplot::new_vertical(SegmentValue::CenterOf(label), &Quartiles::new(v))
                    .style(colour)
            });
        chart.draw_series(boxes)?;
        Ok(())
    })
}

/// The learnt policy's path before and after, the ideal path, and the target, seen from above.
fn trajectories(
    who: &Participant,
    c: &Comparison,
    skill: SkillParams,
    folder: &Folder,
    name: &str,
) -> Result<(), WriteError> {
    svg_file(folder, name, (480, 480), |root| {
        root.fill(&WHITE)?;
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
                chart
                    .draw_series(std::iter::once(Cross::new(
                        (target[0], target[1]),
                        6,
                        BLACK.stroke_width(2),
                    )))?
                    .label("target");
            }
            SkillParams::Line { alpha, d, .. } => {
                let (n, along) = ((alpha.cos(), alpha.sin()), (-alpha.sin(), alpha.cos()));
                let on = (-d * n.0, -d * n.1);
                let ends = [-3.0 * h, 3.0 * h].map(|s| (on.0 + s * along.0, on.1 + s * along.1));
                chart
                    .draw_series(LineSeries::new(ends, BLACK.stroke_width(2)))?
                    .label("target");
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
        for (points, colour, width, label) in draw {
            let pts: Vec<(f64, f64)> = points.iter().map(|p| (p[0], p[1])).collect();
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(width)))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(width))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}
