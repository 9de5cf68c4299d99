//! A movie of one or more clips side by side: the timeline (which simulated moment each video
//! frame shows), the frame drawing and the encoder, chosen by the output's extension.

use crate::clip::Clip;
use crate::raster::{self, Look};
use std::path::Path;

/// The container and codec of a movie.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// H.264 in MP4.
    Mp4,
    /// Animated GIF.
    Gif,
}

impl Format {
    /// The format an output file's extension names (`.mp4` or `.gif`).
    pub fn of(path: &Path) -> Result<Format, String> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("mp4") => Ok(Format::Mp4),
            Some(e) if e.eq_ignore_ascii_case("gif") => Ok(Format::Gif),
            _ => Err(format!(
                "--out {}: the extension picks the format; allowed: .mp4 (H.264), .gif",
                path.display()
            )),
        }
    }
}

/// How simulated time maps to video time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timeline {
    /// Video frames per second.
    pub fps: u32,
    /// Simulated seconds per video second (playback speed).
    pub speed: f64,
    /// First simulated moment shown (s from each clip's start).
    pub start: f64,
    /// Simulated seconds shown; `None` = to the end of the longest clip.
    pub length: Option<f64>,
}

impl Timeline {
    /// Checks the numbers: a clear error naming the option and its range.
    pub fn check(&self) -> Result<(), String> {
        if !(self.speed.is_finite() && self.speed > 0.0 && self.speed <= 1e4) {
            return Err(format!(
                "--speed {}: allowed (0, 10000] simulated s per video s",
                self.speed
            ));
        }
        if !(self.start.is_finite() && self.start >= 0.0) {
            return Err(format!("--start {}: allowed 0 or more (s)", self.start));
        }
        if let Some(l) = self.length
            && !(l.is_finite() && l > 0.0)
        {
            return Err(format!("--length {l}: allowed more than 0 (s)"));
        }
        Ok(())
    }

    /// The simulated moment (s from the clips' start) of every video frame.
    pub fn moments(&self, clips: &[Clip]) -> Vec<f64> {
        let span = clips.iter().map(Clip::span).fold(0.0, f64::max);
        let end = self.length.map_or(span, |l| (self.start + l).min(span));
        let shown = (end - self.start).max(0.0);
        let frames = (shown / self.speed * self.fps as f64).floor() as usize + 1;
        (0..frames)
            .map(|k| self.start + k as f64 * self.speed / self.fps as f64)
            .collect()
    }
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// Video frames.
    pub frames: usize,
    /// Video duration (s).
    pub duration: f64,
    /// File size (bytes).
    pub bytes: u64,
}

/// Renders the clips side by side and writes the movie to `out` (atomically: `NAME.partial`,
/// then renamed). `progress(done, total)` is called after every frame.
pub fn write(
    clips: &[Clip],
    look: &Look,
    timeline: &Timeline,
    out: &Path,
    mut progress: impl FnMut(usize, usize),
) -> Result<Written, String> {
    let format = Format::of(out)?;
    timeline.check()?;
    if clips.is_empty() {
        return Err("no runs to show".into());
    }
    for c in clips {
        c.check()?;
    }
    let moments = timeline.moments(clips);
    let mut rgb = vec![0u8; look.width as usize * look.height as usize * 3];
    let total = moments.len();
    let bytes = match format {
        Format::Mp4 => {
            // About 0.1 bit per pixel per frame: line drawings on white compress well.
            let rate = (look.width as f64 * look.height as f64 * timeline.fps as f64 * 0.1) as u32;
            let mut m =
                crate::mp4::Mp4::new(look.width, look.height, timeline.fps, rate.max(100_000))?;
            for (k, &t) in moments.iter().enumerate() {
                raster::draw(&mut rgb, clips, t, look)?;
                m.push(&rgb)?;
                progress(k + 1, total);
            }
            m.finish()?
        }
        Format::Gif => {
            let mut g = crate::gif::Gif::new(Vec::new(), look.width, look.height, timeline.fps)?;
            for (k, &t) in moments.iter().enumerate() {
                raster::draw(&mut rgb, clips, t, look)?;
                g.push(&rgb)?;
                progress(k + 1, total);
            }
            g.finish()?
        }
    };
    let partial = out.with_extension(format!(
        "{}.partial",
        out.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    if let Some(dir) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    }
    std::fs::write(&partial, &bytes)
        .map_err(|e| format!("{}: cannot write: {e}", partial.display()))?;
    std::fs::rename(&partial, out).map_err(|e| format!("{}: cannot rename: {e}", out.display()))?;
    Ok(Written {
        frames: total,
        duration: total as f64 / timeline.fps as f64,
        bytes: bytes.len() as u64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::Colour;
    use crate::test_clip::walker;

    #[test]
    fn the_timeline_covers_the_run_at_the_playback_speed() {
        let t = Timeline {
            fps: 10,
            speed: 2.0,
            start: 0.0,
            length: None,
        };
        let m = t.moments(&[walker()]);
        // 5 s of run at 2x is 2.5 s of video: 25 intervals, 26 frames.
        assert_eq!(m.len(), 26);
        assert_eq!(m[1], 0.2);
        assert_eq!(*m.last().expect("frames"), 5.0);
        let part = Timeline {
            start: 1.0,
            length: Some(2.0),
            ..t
        };
        assert_eq!(part.moments(&[walker()]).len(), 11);
    }

    #[test]
    fn bad_options_name_themselves() {
        let t = Timeline {
            fps: 10,
            speed: 0.0,
            start: 0.0,
            length: None,
        };
        assert!(t.check().expect_err("an error").contains("--speed"));
        assert!(
            Format::of(Path::new("a.avi"))
                .expect_err("an error")
                .contains(".mp4")
        );
    }

    #[test]
    fn both_formats_write_every_frame() {
        let dir = std::env::temp_dir().join(format!("linkbots-movie-{}", std::process::id()));
        let look = Look {
            width: 96,
            height: 64,
            trails: true,
            colour: Colour::ByHeading,
            follow: Some(crate::raster::Follow::Auto),
        };
        let t = Timeline {
            fps: 4,
            speed: 1.0,
            start: 0.0,
            length: None,
        };
        for name in ["w.mp4", "w.gif"] {
            let out = dir.join(name);
            let w = write(&[walker()], &look, &t, &out, |_, _| {}).expect("written");
            assert_eq!(w.frames, 21);
            assert_eq!(std::fs::metadata(&out).expect("file").len(), w.bytes);
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
