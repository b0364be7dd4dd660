//! The results table as text: one aligned row per line for scripts (`--plain`), or, where that
//! is wider than the terminal, two lines per row with every number labelled. Either way each
//! number is named for what it is (a Mann–Whitney row's medians are the groups' changes), and a
//! test that could not run says why.

use super::table::Line;

/// A value to three decimals, `—` for none.
fn num(v: Option<f64>) -> String {
    v.map_or("—".to_string(), |v| format!("{v:.3}"))
}

/// A p-value: four decimals, or scientific below 0.001.
fn p_value(v: Option<f64>) -> String {
    v.map_or("—".to_string(), |v| {
        if v < 1e-3 {
            format!("{v:.2e}")
        } else {
            format!("{v:.4}")
        }
    })
}

/// The change of the median in percent, as printed (`after − before`, sign shown).
fn change(l: &Line) -> String {
    l.reduction_pct.map_or("—".into(), |r| match -r {
        c if c.abs() < 0.05 => "0.0".into(),
        c => format!("{c:+.1}"),
    })
}

/// Sample sizes: pairs for a paired test, `target + control` between the groups.
fn sizes(l: &Line) -> String {
    if l.test.between_groups() {
        format!("{}+{}", l.before.len(), l.after.len())
    } else {
        l.n.to_string()
    }
}

/// Why a line has no test, if it has none.
fn untested(l: &Line) -> Option<&'static str> {
    match (
        l.before.is_empty(),
        l.after.is_empty(),
        l.test.between_groups(),
    ) {
        (true, true, _) => Some("not tested: no participants"),
        (true, false, true) => Some("not tested: the target group is empty"),
        (false, true, true) => Some("not tested: the control group is empty"),
        _ if l.p.is_none() => Some("not tested: too few values"),
        _ => None,
    }
}

/// The test as printed: its name and how p was computed, or why there is none; then, for a
/// line about the learnt policies, how many of them the learner did not settle on.
fn test(l: &Line) -> String {
    let mut t = test_name(l);
    if let Some(u) = l.unconverged {
        t += &format!("; unsettled {}/{} → {}/{}", u.before, u.of, u.after, u.of);
    }
    t
}

/// The test's name and how p was computed, or why there is none.
fn test_name(l: &Line) -> String {
    match (untested(l), l.method) {
        (Some(why), _) => format!("{}: {why}", l.test.name()),
        (None, Some(m)) => format!("{} ({})", l.test.name(), m.name()),
        (None, None) => l.test.name().to_string(),
    }
}

/// What the two medians of a row are, and what "unsettled" counts.
const KEY: &str = "median 1 → 2: before → after; for target vs control, the target's and the control's median change (after − before); unsettled k/n: phases the learner did not settle on (plain LSPI: it reached its iteration cap), before → after";

/// One aligned row per line, with a header and the key of the medians.
pub fn plain(lines: &[Line]) -> String {
    let width = |f: &dyn Fn(&Line) -> usize, head: &str| {
        lines
            .iter()
            .map(f)
            .chain([head.chars().count()])
            .max()
            .unwrap_or(0)
    };
    let wg = width(&|l| l.group.chars().count(), "group");
    let wc = width(&|l| l.comparison.chars().count(), "comparison");
    let wm = width(&|l| l.metric.chars().count(), "metric");
    let row = |cells: [&str; 9]| {
        let [g, c, m, n, a, b, ch, p, t] = cells;
        format!("{g:<wg$} {c:<wc$} {m:<wm$} {n:>5} {a:>11} {b:>11} {ch:>9} {p:>9}  {t}\n")
    };
    let mut out = format!("# {KEY}\n");
    out += &row([
        "group",
        "comparison",
        "metric",
        "n",
        "median 1",
        "median 2",
        "change %",
        "p",
        "test",
    ]);
    for l in lines {
        out += &row([
            &l.group,
            &l.comparison,
            &l.metric,
            &sizes(l),
            &num(l.median_before),
            &num(l.median_after),
            &change(l),
            &p_value(l.p),
            &test(l),
        ]);
    }
    out
}

/// The table for a terminal `width` columns wide: [`plain`] if it fits, else two lines a row.
pub fn fitted(lines: &[Line], width: u16) -> String {
    let one = plain(lines);
    let widest = one
        .lines()
        .skip(1)
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0);
    if widest <= usize::from(width) {
        return one;
    }
    let mut out = String::new();
    for l in lines {
        out += &format!(
            "{} · {} · {} · {}\n",
            l.group,
            l.comparison,
            l.metric,
            test_name(l)
        );
        let medians = if l.test.between_groups() {
            format!(
                "median change: target {}, control {}",
                num(l.median_before),
                num(l.median_after)
            )
        } else {
            format!(
                "median {} → {}   change {} %",
                num(l.median_before),
                num(l.median_after),
                change(l)
            )
        };
        out += &format!("    n {}   {medians}   p {}\n", sizes(l), p_value(l.p));
        // With nobody there is nothing to say of their phases.
        if let Some(u) = l.unconverged.filter(|u| u.of > 0) {
            out += &format!(
                "    the learner did not settle on {} of {} phases before, {} of {} after\n",
                u.before, u.of, u.after, u.of
            );
        }
    }
    out
}

/// What the rows of [`side_by_side`] hold, in lines that fit 80 columns.
const SIDE_BY_SIDE_KEY: &str = "# each row: median before → after and the change (for target vs control, the\n# target's and the control's median change), p, and the phases the learner did\n# not settle on, before → after\n";

/// The lines about the learnt policies (ARMSE, ATR, regret: the ones a learner changes) of
/// several learners' tables, side by side: each line's label once, then one row per learner
/// with its medians, change, p and unsettled phases. The first table's lines lead; a line the
/// others lack shows `—`.
pub fn side_by_side(tables: &[(&str, &[Line])]) -> String {
    let same = |a: &Line, b: &Line| {
        (&a.group, &a.comparison, &a.metric, a.test) == (&b.group, &b.comparison, &b.metric, b.test)
    };
    let name_width = tables
        .iter()
        .map(|(n, _)| n.chars().count())
        .max()
        .unwrap_or(0);
    let one = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.1}"));
    let mut out = String::from(SIDE_BY_SIDE_KEY);
    let Some((_, first)) = tables.first() else {
        return out;
    };
    for lead in first.iter().filter(|l| l.unconverged.is_some()) {
        out += &format!(
            "{} · {} · {} · {}, n {}\n",
            lead.group,
            lead.comparison,
            lead.metric,
            lead.test.name(),
            sizes(lead)
        );
        for (name, lines) in tables {
            let Some(l) = lines.iter().find(|l| same(l, lead)) else {
                out += &format!("    {name:<name_width$}   —\n");
                continue;
            };
            let medians = if l.test.between_groups() {
                format!("{}, {}", one(l.median_before), one(l.median_after))
            } else {
                format!(
                    "{} → {}, {} %",
                    one(l.median_before),
                    one(l.median_after),
                    change(l)
                )
            };
            let unsettled = l.unconverged.map_or(String::new(), |u| {
                format!("   unsettled {} → {} of {}", u.before, u.after, u.of)
            });
            out += &format!(
                "    {name:<name_width$}   {medians}   p {}{unsettled}\n",
                p_value(l.p)
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::table::Test;

    fn line(group: &str, metric: &str, test: Test, before: Vec<f64>, after: Vec<f64>) -> Line {
        Line {
            group: group.into(),
            comparison: "h1: P1 → P9 (S1)".into(),
            metric: metric.into(),
            test,
            n: before.len()
                + if test.between_groups() {
                    after.len()
                } else {
                    0
                },
            median_before: before.first().copied(),
            median_after: after.first().copied(),
            quartiles_before: None,
            quartiles_after: None,
            reduction_pct: None,
            statistic: None,
            p: (!before.is_empty() && !after.is_empty()).then_some(0.5),
            method: None,
            before,
            after,
            unconverged: None,
        }
    }

    #[test]
    fn an_empty_group_is_said_not_tested_and_sizes_are_per_group() {
        let l = line(
            "target vs control",
            "ade",
            Test::MannWhitneyU,
            vec![-3.0],
            vec![],
        );
        let text = plain(std::slice::from_ref(&l));
        assert!(
            text.contains("not tested: the control group is empty"),
            "{text}"
        );
        assert!(text.contains("  1+0 "), "{text}");
        let two = fitted(&[l], 40);
        assert!(
            two.contains("median change: target -3.000, control —"),
            "{two}"
        );
    }

    #[test]
    fn rows_align_whatever_the_metric_and_fit_80_columns_when_asked() {
        let lines = vec![
            line(
                "target",
                "ade",
                Test::Wilcoxon,
                vec![1.0; 10],
                vec![2.0; 10],
            ),
            line(
                "target vs control",
                "w_s toward ideal",
                Test::MannWhitneyU,
                vec![1.0; 10],
                vec![2.0; 10],
            ),
        ];
        let text = plain(&lines);
        let rows: Vec<&str> = text.lines().skip(2).collect();
        // The numbers start in the same column on every row, however long the metric's name.
        let col = |r: &str, word: &str| r.find(word).map(|b| r[..b].chars().count());
        assert_eq!(col(rows[0], "1.000"), col(rows[1], "1.000"), "{text}");
        assert_eq!(col(rows[0], "0.5000"), col(rows[1], "0.5000"), "{text}");
        for row in fitted(&lines, 80).lines() {
            assert!(row.chars().count() <= 80, "{row}");
        }
    }

    #[test]
    fn learners_side_by_side_show_each_policy_line_once_with_a_row_per_learner() {
        use crate::analysis::table::Unconverged;
        let mut armse = line(
            "target vs control",
            "armse",
            Test::MannWhitneyU,
            vec![-13569.414; 10],
            vec![-7424.371; 10],
        );
        let unsettled = |before, after| {
            Some(Unconverged {
                before,
                after,
                of: 20,
            })
        };
        armse.unconverged = unsettled(17, 19);
        let ade = line(
            "target",
            "ade",
            Test::Wilcoxon,
            vec![1.0; 10],
            vec![2.0; 10],
        );
        let plain_lines = vec![ade.clone(), armse.clone()];
        armse.unconverged = unsettled(3, 2);
        armse.p = Some(0.0123);
        let early_lines = vec![ade, armse];
        let text = side_by_side(&[("lspi", &plain_lines), ("lspi-early", &early_lines)]);
        let rows: Vec<&str> = text.lines().skip(3).collect();
        // ADE does not depend on the learner: only the ARMSE line, with one row per learner.
        assert_eq!(rows.len(), 3, "{text}");
        assert!(rows[0].starts_with("target vs control · h1: P1 → P9 (S1) · armse"));
        assert!(rows[1].contains("lspi ") && rows[1].contains("unsettled 17 → 19 of 20"));
        assert!(rows[2].contains("lspi-early") && rows[2].contains("p 0.0123"));
        assert!(rows[2].contains("-13569.4, -7424.4"), "{text}");
        for row in text.lines() {
            assert!(row.chars().count() <= 80, "{row}");
        }
    }
}
