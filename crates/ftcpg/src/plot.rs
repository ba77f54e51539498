//! A figure like the paper's Fig. 4 as plain SVG: the command and each leg state's measured
//! v_x, v_y and ω_z over the protocol's 15 s.

use std::fmt::Write;

use ftcpg_eval::TracePoint;

const WIDTH: f32 = 900.0;
const PANEL: f32 = 190.0;
const LEFT: f32 = 70.0;
const RIGHT: f32 = 170.0;
const TOP: f32 = 40.0;
const GAP: f32 = 30.0;
const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
];

/// (axis label, lower, upper) of the three panels.
const AXES: [(&str, f32, f32); 3] = [
    ("v_x (m/s)", -0.8, 0.8),
    ("v_y (m/s)", -0.8, 0.8),
    ("ω_z (rad/s)", -1.2, 1.2),
];

fn polyline(out: &mut String, points: impl Iterator<Item = (f32, f32)>, style: &str) {
    let mut d = String::new();
    for (x, y) in points {
        let _ = write!(d, "{x:.1},{y:.1} ");
    }
    let _ = writeln!(
        out,
        r#"<polyline fill="none" {style} points="{}"/>"#,
        d.trim_end()
    );
}

/// The SVG text; `traces` are (label, points), the command is drawn from the first trace.
pub fn velocity_figure(title: &str, traces: &[(String, Vec<TracePoint>)], seconds: f32) -> String {
    let plot_w = WIDTH - LEFT - RIGHT;
    let height = TOP + 3.0 * (PANEL + GAP) + 20.0;
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="sans-serif" font-size="12">
<rect width="100%" height="100%" fill="white"/>
<text x="{}" y="22" font-size="15" text-anchor="middle">{}</text>
"#,
        LEFT + plot_w / 2.0,
        escape(title)
    );
    for (panel, (label, lo, hi)) in AXES.iter().enumerate() {
        let top = TOP + panel as f32 * (PANEL + GAP);
        let x = |t: f32| LEFT + t / seconds * plot_w;
        let y = |v: f32| top + (hi - v.clamp(*lo, *hi)) / (hi - lo) * PANEL;
        let _ = writeln!(
            s,
            r##"<rect x="{LEFT}" y="{top}" width="{plot_w}" height="{PANEL}" fill="none" stroke="#444"/>"##
        );
        for k in 0..=4 {
            let v = lo + (hi - lo) * k as f32 / 4.0;
            let _ = writeln!(
                s,
                r##"<line x1="{LEFT}" x2="{right}" y1="{level:.1}" y2="{level:.1}" stroke="#ddd"/><text x="{tick}" y="{label:.1}" text-anchor="end">{v:.1}</text>"##,
                right = LEFT + plot_w,
                level = y(v),
                tick = LEFT - 6.0,
                label = y(v) + 4.0
            );
        }
        for t in (0..=seconds as u32).step_by(5) {
            let _ = writeln!(
                s,
                r##"<line x1="{at:.1}" x2="{at:.1}" y1="{top}" y2="{bottom}" stroke="#ddd"/><text x="{at:.1}" y="{label}" text-anchor="middle">{t} s</text>"##,
                at = x(t as f32),
                bottom = top + PANEL,
                label = top + PANEL + 14.0
            );
        }
        let _ = writeln!(
            s,
            r#"<text transform="translate(18,{:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
            top + PANEL / 2.0,
            escape(label)
        );
        for (k, (_, points)) in traces.iter().enumerate() {
            let style = format!(
                r#"stroke="{}" stroke-width="1.3" stroke-opacity="0.85""#,
                COLORS[k % COLORS.len()]
            );
            polyline(
                &mut s,
                points.iter().map(|p| (x(p.t), y(p.measured[panel]))),
                &style,
            );
        }
        if let Some((_, points)) = traces.first() {
            let style = r##"stroke="#000" stroke-width="1.6" stroke-dasharray="6 4""##;
            polyline(
                &mut s,
                points.iter().map(|p| (x(p.t), y(p.command[panel]))),
                style,
            );
        }
    }
    let legend_x = WIDTH - RIGHT + 15.0;
    let mut entries: Vec<(String, String)> = vec![("command".into(), "#000".into())];
    entries.extend(traces.iter().enumerate().map(|(k, (label, points))| {
        let fell = points.last().is_some_and(|p| p.t < seconds - 0.05);
        let label = if fell {
            format!("{label} (fell)")
        } else {
            label.clone()
        };
        (label, COLORS[k % COLORS.len()].to_owned())
    }));
    for (k, (label, color)) in entries.iter().enumerate() {
        let y = TOP + 10.0 + 18.0 * k as f32;
        let _ = writeln!(
            s,
            r#"<line x1="{legend_x}" x2="{}" y1="{y}" y2="{y}" stroke="{color}" stroke-width="2"/><text x="{}" y="{}">{}</text>"#,
            legend_x + 22.0,
            legend_x + 28.0,
            y + 4.0,
            escape(label)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_figure_draws_every_trace_and_marks_falls() {
        let point = |t: f32| TracePoint {
            t,
            command: [0.5, 0.0, 0.0],
            measured: [0.4, 0.1, -0.2],
        };
        let traces = vec![
            (
                "000".to_owned(),
                (1..750).map(|k| point(k as f32 * 0.02)).collect(),
            ),
            (
                "222 <b>".to_owned(),
                (1..100).map(|k| point(k as f32 * 0.02)).collect(),
            ),
        ];
        let svg = velocity_figure("FL", &traces, 15.0);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        // Two traces and the command in each of three panels.
        assert_eq!(svg.matches("<polyline").count(), 9);
        assert!(svg.contains("222 &lt;b&gt; (fell)"));
        assert!(!svg.contains("000 (fell)"));
    }
}
