//! The viewer: one self-contained HTML file (no network, data embedded as JSON, works from
//! `file://`) that plays clips side by side in a browser, with play/pause, speed, a time slider,
//! trails on/off and colour by chain or by heading. The page draws with the same plane-to-pixel
//! formula as the movies ([`crate::Bounds::to_pixel`]).
//!
//! Large inputs stay responsive by decimation on export: at most `max_frames` frames per clip
//! (every k-th, the last finite frame kept), and the page says what was dropped.

use crate::clip::Clip;
use std::fmt::Write;

/// The page template; `__TITLE__` and `__DATA__` are filled in.
const TEMPLATE: &str = include_str!("viewer.html");

/// What the page holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Page {
    /// Title shown on the page.
    pub title: String,
    /// Canvas size of each clip (pixels).
    pub width: u32,
    /// Canvas height (pixels).
    pub height: u32,
    /// Most frames kept per clip.
    pub max_frames: usize,
    /// What was left out before the clips reached the page (seeds not shown, ...), said on the
    /// page next to what decimation drops.
    pub note: String,
}

/// The page, and a sentence saying what decimation dropped.
pub fn html(clips: &[Clip], page: &Page) -> Result<(String, String), String> {
    if clips.is_empty() {
        return Err("no runs to show".into());
    }
    if page.max_frames < 2 {
        return Err(format!(
            "--max-frames {}: allowed 2 or more",
            page.max_frames
        ));
    }
    let mut json = String::new();
    let _ = write!(
        json,
        "{{\"width\":{},\"height\":{},\"clips\":[",
        page.width, page.height
    );
    let mut dropped = Vec::new();
    for (i, c) in clips.iter().enumerate() {
        c.check()?;
        let kept = kept_frames(c.finite_frames(), page.max_frames);
        if kept.len() < c.frames() {
            dropped.push(format!(
                "{}: {} of {} frames kept (one in {}{})",
                c.label,
                kept.len(),
                c.frames(),
                kept.get(1).copied().unwrap_or(1),
                if c.finite_frames() < c.frames() {
                    ", the run failed: frames after its last finite one left out"
                } else {
                    ""
                }
            ));
        }
        if i > 0 {
            json.push(',');
        }
        clip_json(&mut json, c, &kept, page);
    }
    let decimation = if dropped.is_empty() {
        "every recorded frame kept".to_string()
    } else {
        dropped.join("; ")
    };
    let note = [page.note.as_str(), decimation.as_str()]
        .iter()
        .filter(|s| !s.is_empty())
        .cloned()
        .collect::<Vec<_>>()
        .join(". ");
    let _ = write!(json, "],\"note\":{}}}", string(&note));
    // `</` cannot appear inside a script element; JSON allows `<\/` for it.
    let json = json.replace("</", "<\\/");
    let title = escape_html(&page.title);
    Ok((
        TEMPLATE
            .replace("__TITLE__", &title)
            .replace("__DATA__", &json),
        decimation,
    ))
}

/// Indices of the frames kept: every k-th of the first `finite`, with the last one, at most
/// `max` in all.
fn kept_frames(finite: usize, max: usize) -> Vec<usize> {
    if finite <= max {
        return (0..finite).collect();
    }
    let step = (finite - 1).div_ceil(max - 1);
    let mut k: Vec<usize> = (0..finite).step_by(step).collect();
    if k.last() != Some(&(finite - 1)) {
        k.push(finite - 1);
    }
    k
}

fn clip_json(out: &mut String, c: &Clip, kept: &[usize], page: &Page) {
    let b = c
        .bounds()
        .with_aspect(page.width as f64, page.height as f64);
    let _ = write!(
        out,
        "{{\"label\":{},\"d\":{},\"follow\":{},\"bounds\":[{},{},{},{}],\"chains\":[",
        string(&c.label),
        num(c.d, 4),
        num(c.auto_follow().unwrap_or(0.0), 3),
        num(b.x0, 4),
        num(b.x1, 4),
        num(b.y0, 4),
        num(b.y1, 4)
    );
    let chains: Vec<String> = c
        .chains
        .iter()
        .map(|ch| format!("[{},{},{}]", ch.first, ch.n, ch.centre))
        .collect();
    out.push_str(&chains.join(","));
    out.push_str("],\"walls\":");
    flat_list(out, c.walls.iter().map(|w| w.iter().flatten().copied()), 3);
    out.push_str(",\"objects\":");
    flat_list(
        out,
        c.objects
            .iter()
            .map(|o| o.outline.iter().flatten().copied()),
        3,
    );
    out.push_str(",\"time\":[");
    let times: Vec<String> = kept.iter().map(|&f| num(c.time[f], 4)).collect();
    out.push_str(&times.join(","));
    out.push_str("],\"bots\":");
    flat_list(
        out,
        kept.iter().map(|&f| c.bots[f].iter().flatten().copied()),
        3,
    );
    out.push_str(",\"heading\":");
    flat_list(out, kept.iter().map(|&f| c.heading[f].iter().copied()), 3);
    out.push_str(",\"poses\":");
    flat_list(
        out,
        kept.iter().map(|&f| {
            c.objects
                .iter()
                .flat_map(move |o| o.pose[f].iter().copied())
        }),
        3,
    );
    out.push('}');
}

/// A list of flat number lists, `[[a, b, ...], ...]`.
fn flat_list<I, J>(out: &mut String, rows: I, digits: usize)
where
    I: Iterator<Item = J>,
    J: Iterator<Item = f64>,
{
    out.push('[');
    for (i, row) in rows.enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push('[');
        for (j, v) in row.enumerate() {
            if j > 0 {
                out.push(',');
            }
            out.push_str(&num(v, digits));
        }
        out.push(']');
    }
    out.push(']');
}

/// A number with at most `digits` decimals (trailing zeros dropped); a non-finite value, which a
/// checked clip's kept frames do not hold, becomes 0 rather than invalid JSON.
fn num(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "0".into();
    }
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// A JSON string.
fn string(s: &str) -> String {
    let mut out = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_clip::walker;

    fn page() -> Page {
        Page {
            title: "a <test>".into(),
            width: 400,
            height: 300,
            max_frames: 4,
            note: String::new(),
        }
    }

    #[test]
    fn decimation_keeps_the_ends_and_says_so() {
        assert_eq!(kept_frames(11, 4), vec![0, 4, 8, 10]);
        assert_eq!(kept_frames(3, 4), vec![0, 1, 2]);
        let (html, said) = html(&[walker()], &page()).expect("page");
        assert!(said.contains("4 of 11 frames"), "{said}");
        assert!(html.contains("a &lt;test&gt;"));
        assert!(!html.contains("__DATA__"));
    }

    #[test]
    fn numbers_are_short_and_valid_json() {
        assert_eq!(num(1.5000, 3), "1.5");
        assert_eq!(num(-0.0001, 3), "0");
        assert_eq!(num(2.0, 3), "2");
        assert_eq!(num(f64::NAN, 3), "0");
        assert_eq!(string("a\"b</c"), "\"a\\\"b</c\"");
    }

    #[test]
    fn the_embedded_data_cannot_close_its_script() {
        let mut c = walker();
        c.label = "</script><b>".into();
        let (html, _) = html(&[c], &page()).expect("page");
        assert_eq!(html.matches("</script>").count(), 2);
    }
}
