//! A hand-written SVG of convergence histories: measured cycle time t_c [s] per evaluation
//! (top panel) and the hottest predicted stabilized temperature [°C] per evaluation with the
//! limit line (bottom panel), one polyline per session.

use std::fmt::Write as _;

use super::{SessionOutcome, hottest};

const WIDTH: f64 = 720.0;
const PANEL_HEIGHT: f64 = 220.0;
const MARGIN_LEFT: f64 = 70.0;
const MARGIN_RIGHT: f64 = 190.0;
const MARGIN_TOP: f64 = 40.0;
const PANEL_GAP: f64 = 50.0;
const COLOURS: [&str; 5] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];
/// Most labelled ticks along the evaluation axis.
const MAX_X_TICKS: usize = 8;

/// Spacing of the evaluation ticks: the smallest 1, 2 or 5 × 10^k that puts at most
/// [`MAX_X_TICKS`] intervals on `span` evaluations.
fn tick_step(span: usize) -> usize {
    let mut decade = 1;
    loop {
        for factor in [1, 2, 5] {
            if span <= MAX_X_TICKS * factor * decade {
                return factor * decade;
            }
        }
        decade *= 10;
    }
}

struct Panel {
    top: f64,
    min: f64,
    max: f64,
}

impl Panel {
    fn y(&self, value: f64) -> f64 {
        let span = (self.max - self.min).max(1e-9);
        self.top + PANEL_HEIGHT * (1.0 - (value - self.min) / span)
    }
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (min, max) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let pad = 0.05 * (max - min).max(1e-3);
    (min - pad, max + pad)
}

/// The SVG document of one scenario's sessions.
pub fn write_svg(title: &str, sessions: &[SessionOutcome]) -> String {
    let evaluations = sessions
        .iter()
        .map(|s| s.history.len())
        .max()
        .unwrap_or(1)
        .max(2);
    let plot_width = WIDTH - MARGIN_LEFT - MARGIN_RIGHT;
    let x =
        |evaluation: usize| MARGIN_LEFT + plot_width * evaluation as f64 / (evaluations - 1) as f64;
    let times = sessions
        .iter()
        .flat_map(|s| s.history.iter().filter_map(|r| r.cycle_time_s));
    let (tmin, tmax) = range(times);
    let temps = sessions.iter().flat_map(|s| {
        s.history
            .iter()
            .filter_map(hottest)
            .chain(s.max_temperature_c.iter().copied())
    });
    let (cmin, cmax) = range(temps);
    let time_panel = Panel {
        top: MARGIN_TOP,
        min: tmin,
        max: tmax,
    };
    let temp_panel = Panel {
        top: MARGIN_TOP + PANEL_HEIGHT + PANEL_GAP,
        min: cmin,
        max: cmax,
    };
    let height = temp_panel.top + PANEL_HEIGHT + 40.0;
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        svg,
        r#"<rect width="{WIDTH}" height="{height}" fill="white"/><text x="{MARGIN_LEFT}" y="22" font-size="15">{}</text>"#,
        escape(title)
    );
    for (panel, label) in [
        (&time_panel, "cycle time [s]"),
        (&temp_panel, "hottest predicted temperature [°C]"),
    ] {
        let _ = writeln!(
            svg,
            r##"<rect x="{MARGIN_LEFT}" y="{}" width="{plot_width}" height="{PANEL_HEIGHT}" fill="none" stroke="#444"/>"##,
            panel.top
        );
        let _ = writeln!(
            svg,
            r#"<text x="{MARGIN_LEFT}" y="{}">{label}</text>"#,
            panel.top - 6.0
        );
        for fraction in [0.0, 0.5, 1.0] {
            let value = panel.min + fraction * (panel.max - panel.min);
            let _ = writeln!(
                svg,
                r#"<text x="{}" y="{:.1}" text-anchor="end">{value:.3}</text>"#,
                MARGIN_LEFT - 6.0,
                panel.y(value) + 4.0
            );
        }
    }
    let step = tick_step(evaluations - 1);
    for evaluation in (0..evaluations).step_by(step) {
        for panel in [&time_panel, &temp_panel] {
            let bottom = panel.top + PANEL_HEIGHT;
            let _ = writeln!(
                svg,
                r##"<line class="tick" x1="{x:.2}" x2="{x:.2}" y1="{bottom}" y2="{:.1}" stroke="#444"/><text x="{x:.2}" y="{:.1}" text-anchor="middle">{evaluation}</text>"##,
                bottom + 4.0,
                bottom + 15.0,
                x = x(evaluation)
            );
        }
    }
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{:.1}" text-anchor="middle">evaluation (one measured cycle each)</text>"#,
        MARGIN_LEFT + plot_width / 2.0,
        temp_panel.top + PANEL_HEIGHT + 30.0
    );
    for (index, session) in sessions.iter().enumerate() {
        let colour = COLOURS[index % COLOURS.len()];
        let time_points: Vec<String> = session
            .history
            .iter()
            .enumerate()
            .filter_map(|(i, r)| {
                r.cycle_time_s
                    .map(|t| format!("{:.2},{:.2}", x(i), time_panel.y(t)))
            })
            .collect();
        let temp_points: Vec<String> = session
            .history
            .iter()
            .enumerate()
            .filter_map(|(i, r)| hottest(r).map(|t| format!("{:.2},{:.2}", x(i), temp_panel.y(t))))
            .collect();
        for points in [time_points, temp_points] {
            let _ = writeln!(
                svg,
                r#"<polyline class="data" fill="none" stroke="{colour}" stroke-width="1.2" points="{}"/>"#,
                points.join(" ")
            );
        }
        let limit = session
            .max_temperature_c
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let _ = writeln!(
            svg,
            r#"<line class="limit" x1="{MARGIN_LEFT}" x2="{:.2}" y1="{y:.2}" y2="{y:.2}" stroke="black" stroke-dasharray="6 3"/>"#,
            MARGIN_LEFT + plot_width,
            y = temp_panel.y(limit)
        );
        let legend_y = MARGIN_TOP + 16.0 * index as f64 + 10.0;
        let _ = writeln!(
            svg,
            r#"<line x1="{lx}" x2="{:.1}" y1="{legend_y}" y2="{legend_y}" stroke="{colour}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            WIDTH - MARGIN_RIGHT + 38.0,
            WIDTH - MARGIN_RIGHT + 44.0,
            legend_y + 4.0,
            session.role.name(),
            lx = WIDTH - MARGIN_RIGHT + 14.0
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}">- - - temperature limit</text>"#,
        WIDTH - MARGIN_RIGHT + 14.0,
        temp_panel.top + 14.0
    );
    svg.push_str("</svg>\n");
    svg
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
    fn ticks_are_round_and_few() {
        for (span, step) in [
            (1, 1),
            (8, 1),
            (9, 2),
            (16, 2),
            (17, 5),
            (40, 5),
            (41, 10),
            (84, 20),
            (600, 100),
        ] {
            assert_eq!(tick_step(span), step, "span {span}");
            assert!(span.div_ceil(step) <= MAX_X_TICKS);
        }
    }
}
