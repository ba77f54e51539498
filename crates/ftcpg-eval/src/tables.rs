//! Tables I and II (and the falls and recovery tables) of an [`EvalReport`] in Markdown.

use crate::protocol::{EvalReport, Fall, GroupResult};
use ftcpg_control::RECOVERY_ERROR;

/// "lo–hi" of a 95 % interval, or "–" for a report from before intervals were recorded.
fn ci_text(ci: Option<[f64; 2]>) -> String {
    ci.map_or("–".to_owned(), |[lo, hi]| format!("{lo:.1}–{hi:.1}"))
}

/// Falls counted by what the robot was told: standing, or the command's largest component
/// (in its own unit) and its sign: v_x +, v_x −, v_y +, v_y −, ω_z +, ω_z −.
pub fn falls_by_command(falls: &[Fall]) -> [usize; 7] {
    let mut counts = [0; 7];
    for f in falls {
        if f.command.iter().all(|c| *c == 0.0) {
            counts[0] += 1;
            continue;
        }
        let mut axis = 0;
        for a in 1..3 {
            if f.command[a].abs() > f.command[axis].abs() {
                axis = a;
            }
        }
        counts[1 + 2 * axis + usize::from(f.command[axis] < 0.0)] += 1;
    }
    counts
}

/// Tables I and II of `report` in Markdown: one row per group of faulty joints, then per
/// state, then its falls and recoveries.
pub fn markdown(report: &EvalReport) -> String {
    let mut t = format!(
        "{} — leg {}, {} robots per state, terrain {}, seed {}{}\n\n| faulty joints | states | survival % | 95 % CI | RMSE v_x | RMSE v_y | RMSE ω_z | RMSE avg |\n|---|---|---|---|---|---|---|---|\n",
        report.controller,
        report.leg,
        report.robots_per_state,
        report.terrain,
        report.seed,
        report
            .onset
            .as_ref()
            .map_or(String::new(), |o| format!(", sudden faults {o}"))
    );
    let row = |label: String, g: &GroupResult| {
        let ci = ci_text(g.survival_ci95_pct);
        format!(
            "| {label} | {} | {:.2} | {ci} | {:.4} | {:.4} | {:.4} | {:.4} |\n",
            g.states, g.survival_pct, g.rmse[0], g.rmse[1], g.rmse[2], g.rmse_avg
        )
    };
    for g in &report.groups {
        t += &row(g.faulty_joints.map_or("all".into(), |k| k.to_string()), g);
    }
    t += &row("all".into(), &report.total);
    if report.states.len() > 1 {
        t += "\n| leg state | survival % | 95 % CI | RMSE v_x | RMSE v_y | RMSE ω_z | RMSE avg |\n|---|---|---|---|---|---|---|\n";
        for s in &report.states {
            let f = &s.figures;
            let ci = ci_text(f.survival_ci95_pct);
            t += &format!(
                "| {} | {:.2} | {ci} | {:.4} | {:.4} | {:.4} | {:.4} |\n",
                s.state, f.survival_pct, f.rmse[0], f.rmse[1], f.rmse[2], f.rmse_avg
            );
        }
    }
    if report.states.iter().any(|s| !s.falls.is_empty()) {
        t += "\n| leg state | falls | while standing | v_x + | v_x − | v_y + | v_y − | ω_z + | ω_z − | median s |\n|---|---|---|---|---|---|---|---|---|---|\n";
        for s in report.states.iter().filter(|s| !s.falls.is_empty()) {
            let counts = falls_by_command(&s.falls);
            let mut times: Vec<f32> = s.falls.iter().map(|f| f.at_s).collect();
            times.sort_by(f32::total_cmp);
            t += &format!("| {} | {} |", s.state, s.falls.len());
            for c in counts {
                t += &format!(" {c} |");
            }
            t += &format!(" {:.2} |\n", times[times.len() / 2]);
        }
    }
    if report.states.iter().any(|s| s.recovery.is_some()) {
        t += &format!(
            "\n| leg state | recovered (error < {RECOVERY_ERROR} m/s) | mean s | median s | 95th pct s | max s |\n|---|---|---|---|---|---|\n"
        );
        let secs = |v: Option<f64>| v.map_or("–".to_owned(), |v| format!("{v:.2}"));
        for s in &report.states {
            if let Some(r) = &s.recovery {
                t += &format!(
                    "| {} | {}/{} | {} | {} | {} | {} |\n",
                    s.state,
                    r.recovered,
                    r.robots,
                    secs(r.mean_seconds),
                    secs(r.median_seconds),
                    secs(r.p95_seconds),
                    secs(r.max_seconds)
                );
            }
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falls_are_counted_by_what_the_robot_was_told() {
        let fall = |command| Fall {
            robot: 0,
            at_s: 1.0,
            command,
        };
        let falls = [
            fall([0.5, 0.0, 0.0]),
            fall([0.0, -0.4, 0.0]),
            fall([0.0, 0.0, -0.6]),
            fall([0.0, 0.0, -0.6]),
            fall([0.0, 0.0, 0.0]),
        ];
        assert_eq!(falls_by_command(&falls), [1, 1, 0, 0, 1, 0, 2]);
    }
}
