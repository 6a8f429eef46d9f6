//! The work-precision plot of `ancf sweep`: a hand-written log-log SVG, titled, each point
//! labelled (its step size), the axes fitted to the data with ticks at 1, 2 and 5 per decade
//! when the data span few decades (every integer multiple within one decade).

use std::fmt::Write as _;

/// One point of a series: x, y and the label written beside it.
pub(crate) struct Point {
    pub x: f64,
    pub y: f64,
    pub label: String,
}

/// One curve of the plot.
pub(crate) struct Series {
    pub label: String,
    pub points: Vec<Point>,
}

/// Text for SVG: `&`, `<`, `>` and quotes escaped (scene names are file names).
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The log10 range [lo, hi] of `values` (positive ones), padded by 8% of the span (at least a
/// tenth of a decade) so no point sits on the frame.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| *v > 0.0 && v.is_finite()) {
        lo = lo.min(v.log10());
        hi = hi.max(v.log10());
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = (0.08 * (hi - lo)).max(0.1);
    (lo - pad, hi + pad)
}

/// Tick values inside the log10 range: every decade, 2 and 5 times it when the range spans
/// less than three decades, every multiple when it spans less than one.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let mults: &[f64] = if hi - lo < 1.0 {
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    } else if hi - lo < 3.0 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    let mut out = Vec::new();
    for k in (lo.floor() as i32)..=(hi.ceil() as i32) {
        for m in mults {
            let v = m * 10f64.powi(k);
            if (lo..=hi).contains(&v.log10()) {
                out.push(v);
            }
        }
    }
    out
}

/// A tick label: plain between 1e-2 and 1e3, else `m e k`.
fn tick_label(v: f64) -> String {
    if (1e-2..1e3).contains(&v) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:e}")
    }
}

/// A log-log plot of the series as SVG, with a title, axis labels, a legend and each point's
/// label.
pub(crate) fn loglog_svg(series: &[Series], title: &str, xlabel: &str, ylabel: &str) -> String {
    let all = || series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = log_range(all().map(|p| p.x));
    let (y0, y1) = log_range(all().map(|p| p.y));
    let (w, h, m, top) = (720.0, 480.0, 80.0, 50.0);
    let px = |x: f64| m + (x.log10() - x0) / (x1 - x0) * (w - 2.0 * m);
    let py = |y: f64| h - m - (y.log10() - y0) / (y1 - y0) * (h - m - top);
    let mut s = format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    let _ = writeln!(
        s,
        "<title>{0}</title>\n<text x=\"{1}\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">{0}</text>",
        esc(title),
        w / 2.0
    );
    let _ = writeln!(
        s,
        "<rect x=\"{m}\" y=\"{top}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
        w - 2.0 * m,
        h - m - top
    );
    for v in ticks(x0, x1) {
        let x = px(v);
        let _ = writeln!(s, "<line x1=\"{x:.1}\" y1=\"{top}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{x:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>", h - m, h - m + 18.0, tick_label(v));
    }
    for v in ticks(y0, y1) {
        let y = py(v);
        let _ = writeln!(s, "<line x1=\"{m}\" y1=\"{y:.1}\" x2=\"{}\" y2=\"{y:.1}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>", w - m, m - 6.0, y + 4.0, tick_label(v));
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        h - 30.0,
        esc(xlabel)
    );
    let _ = writeln!(s, "<text x=\"18\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {0})\">{1}</text>", (top + h - m) / 2.0, esc(ylabel));
    let colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];
    for (i, ser) in series.iter().enumerate() {
        let c = colors[i % colors.len()];
        let pts: Vec<&Point> = ser
            .points
            .iter()
            .filter(|p| p.x > 0.0 && p.y > 0.0 && p.x.is_finite() && p.y.is_finite())
            .collect();
        let path: Vec<String> = pts
            .iter()
            .map(|p| format!("{:.1},{:.1}", px(p.x), py(p.y)))
            .collect();
        let _ = writeln!(
            s,
            "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"2\" points=\"{}\"/>",
            path.join(" ")
        );
        for p in pts {
            let (x, y) = (px(p.x), py(p.y));
            let _ = writeln!(s, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4\" fill=\"{c}\"/><text x=\"{:.1}\" y=\"{:.1}\" fill=\"{c}\" font-size=\"10\">{}</text>", x + 6.0, y - 6.0, esc(&p.label));
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" fill=\"{c}\">{}</text>",
            w - m - 150.0,
            top + 18.0 + 16.0 * i as f64,
            esc(&ser.label)
        );
    }
    s + "</svg>\n"
}
