//! Animated GIF: every frame mapped onto one fixed palette (the 6 x 6 x 6 colour cube, which holds
//! white, black and the greys the frames are drawn with exactly), LZW-compressed by the `gif`
//! crate, looping forever. A fixed palette keeps the file a pure function of the frames (no
//! per-frame quantiser) and encoding fast.

use std::io::Write;

/// Cube levels per channel: 0, 51, ..., 255.
const LEVELS: u8 = 6;

/// The palette, `[r, g, b, ...]`, index = 36 r + 6 g + b.
fn palette() -> Vec<u8> {
    let step = 255 / (LEVELS - 1);
    let mut p = Vec::with_capacity(3 * 216);
    for r in 0..LEVELS {
        for g in 0..LEVELS {
            for b in 0..LEVELS {
                p.extend_from_slice(&[r * step, g * step, b * step]);
            }
        }
    }
    p
}

fn level(v: u8) -> u8 {
    ((v as u16 * (LEVELS as u16 - 1) + 127) / 255) as u8
}

/// Writes GIF frames to `W` as they come.
pub struct Gif<W: Write> {
    encoder: gif::Encoder<W>,
    width: u16,
    height: u16,
    delay_cs: u16,
    frames: usize,
}

impl<W: Write> Gif<W> {
    /// A GIF of `width` x `height` frames shown `fps` times a second (GIF delays are whole
    /// hundredths of a second, so the rate is rounded to one of 100/k).
    pub fn new(out: W, width: u32, height: u32, fps: u32) -> Result<Gif<W>, String> {
        let (Ok(w), Ok(h)) = (u16::try_from(width), u16::try_from(height)) else {
            return Err(format!(
                "frame size {width}x{height}: a GIF allows at most 65535"
            ));
        };
        if !(1..=50).contains(&fps) {
            return Err(format!("--fps {fps}: a GIF allows 1 to 50"));
        }
        let mut encoder =
            gif::Encoder::new(out, w, h, &palette()).map_err(|e| format!("GIF header: {e}"))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| format!("GIF loop: {e}"))?;
        Ok(Gif {
            encoder,
            width: w,
            height: h,
            delay_cs: (100 / fps).max(2) as u16,
            frames: 0,
        })
    }

    /// Encodes one RGB frame (width x height x 3 bytes).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), String> {
        let pixels: Vec<u8> = rgb
            .chunks_exact(3)
            .map(|c| 36 * level(c[0]) + 6 * level(c[1]) + level(c[2]))
            .collect();
        if pixels.len() != self.width as usize * self.height as usize {
            return Err(format!(
                "frame {}: {} pixels for a {}x{} GIF",
                self.frames,
                pixels.len(),
                self.width,
                self.height
            ));
        }
        let mut frame = gif::Frame::from_indexed_pixels(self.width, self.height, pixels, None);
        frame.delay = self.delay_cs;
        self.encoder
            .write_frame(&frame)
            .map_err(|e| format!("GIF frame {}: {e}", self.frames))?;
        self.frames += 1;
        Ok(())
    }

    /// Writes the trailer and returns the writer.
    pub fn finish(self) -> Result<W, String> {
        self.encoder
            .into_inner()
            .map_err(|e| format!("GIF trailer: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_palette_holds_the_drawing_colours_exactly() {
        let p = palette();
        let at = |c: [u8; 3]| {
            let k = 36 * level(c[0]) as usize + 6 * level(c[1]) as usize + level(c[2]) as usize;
            [p[3 * k], p[3 * k + 1], p[3 * k + 2]]
        };
        assert_eq!(at([255, 255, 255]), [255, 255, 255]);
        assert_eq!(at([0, 0, 0]), [0, 0, 0]);
        assert_eq!(at([0, 114, 178]), [0, 102, 153]);
    }

    #[test]
    fn a_gif_has_a_header_frames_and_a_trailer() {
        let mut g = Gif::new(Vec::new(), 8, 4, 10).expect("gif");
        g.push(&[255; 8 * 4 * 3]).expect("frame");
        g.push(&[0; 8 * 4 * 3]).expect("frame");
        assert!(g.push(&[0; 3]).is_err());
        let bytes = g.finish().expect("done");
        assert_eq!(&bytes[..6], b"GIF89a");
        assert_eq!(bytes.last(), Some(&0x3b));
    }
}
