//! Frames as pixels: one or more clips, tiled in a grid, drawn at one moment of simulated time
//! into an RGB buffer (plotters' bitmap backend, the embedded DejaVu Sans for text).
//!
//! Each tile shows its clip's box ([`Clip::bounds`], grown to the tile's aspect ratio) with the
//! walls, the objects (outline and a line from the centroid along the object's angle), the
//! centre bot's trail, the links as bars, the bots as discs with a heading tick, the tile's label,
//! the time and a scale bar.

use crate::clip::{Bounds, Clip};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// How bots are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colour {
    /// One colour per chain (Okabe-Ito palette, colour-blind safe).
    ByChain,
    /// Hue from the bot's heading (red = +x, then round the colour wheel counter-clockwise).
    ByHeading,
}

/// What a frame shows besides the bots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Picture width (pixels).
    pub width: u32,
    /// Picture height (pixels).
    pub height: u32,
    /// Draw each chain's centre-bot trail from the clip's start.
    pub trails: bool,
    /// Bot colours.
    pub colour: Colour,
    /// Camera: `None` shows each clip's whole run; `Some(Follow::Auto)` follows a clip whose run
    /// wanders ([`Clip::auto_follow`]); `Some(Follow::Width(w))` follows with a `w` cm window.
    pub follow: Option<Follow>,
}

/// A camera that follows the chains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Follow {
    /// Follow the clips whose runs wander, with [`Clip::auto_follow`]'s window.
    Auto,
    /// Follow every clip with a window this wide (cm).
    Width(f64),
}

impl Look {
    /// The window width (cm) the camera follows `clip` with, if it follows.
    pub fn window(&self, clip: &Clip) -> Option<f64> {
        match self.follow {
            None => None,
            Some(Follow::Auto) => clip.auto_follow(),
            Some(Follow::Width(w)) => Some(w),
        }
    }
}

/// Height of a tile's header (label and time), pixels.
pub const HEADER: u32 = 22;

/// The grid a number of tiles is laid out in: (rows, columns), as square as it goes.
pub fn grid(tiles: usize) -> (u32, u32) {
    let cols = (tiles.max(1) as f64).sqrt().ceil() as u32;
    let rows = (tiles.max(1) as u32).div_ceil(cols);
    (rows, cols)
}

/// Pixels between tiles.
const GUTTER: u32 = 6;

/// Where tile `i` of `n` sits in a picture, and the plane's box it shows at frame `f`: (left,
/// top, width, height) of its plot area in pixels (below its header), and the box.
pub fn tile_geometry(
    clip: &Clip,
    i: usize,
    n: usize,
    f: usize,
    look: &Look,
) -> ((u32, u32, u32, u32), Bounds) {
    let (rows, cols) = grid(n);
    let (tw, th) = (look.width / cols, look.height / rows);
    let (r, c) = (i as u32 / cols, i as u32 % cols);
    let gutter = if cols > 1 { GUTTER } else { 0 };
    let plot_h = th.saturating_sub(HEADER).max(1);
    let rect = (
        c * tw,
        r * th + HEADER,
        tw.saturating_sub(gutter).max(1),
        plot_h,
    );
    let b = clip.view(f, look.window(clip), rect.2 as f64, rect.3 as f64);
    (rect, b)
}

/// The colour of chain `i`: the figures' Okabe-Ito palette (colour-blind safe), without its
/// black, which the walls use.
pub fn chain_colour(i: usize) -> RGBColor {
    let palette: Vec<RGBColor> = linkbots_report::OKABE_ITO
        .into_iter()
        .filter(|c| *c != BLACK)
        .collect();
    palette[i % palette.len()]
}

fn heading_colour(phi: f64) -> RGBColor {
    let h = phi.rem_euclid(std::f64::consts::TAU) / std::f64::consts::TAU * 6.0;
    let x = 1.0 - (h % 2.0 - 1.0).abs();
    let (r, g, b) = match h as u32 {
        0 => (1.0, x, 0.0),
        1 => (x, 1.0, 0.0),
        2 => (0.0, 1.0, x),
        3 => (0.0, x, 1.0),
        4 => (x, 0.0, 1.0),
        _ => (1.0, 0.0, x),
    };
    let c = |v: f64| (40.0 + 180.0 * v) as u8;
    RGBColor(c(r), c(g), c(b))
}

/// A round scale-bar length (cm) about a fifth of a box `width` cm wide.
fn scale_length(width: f64) -> f64 {
    let target = width / 5.0;
    let p = 10f64.powf(target.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .rfind(|&l| l <= target)
        .unwrap_or(p)
}

type Fail = String;

fn fail<E: std::fmt::Debug>(e: E) -> Fail {
    format!("drawing a frame: {e:?}")
}

/// Draws the tiles at simulated time `t` (s from each clip's start) into `rgb` (width x height
/// x 3 bytes, row-major, top row first). Each tile is drawn into its own buffer and copied in,
/// so nothing of one run spills into its neighbour.
pub fn draw(rgb: &mut [u8], clips: &[Clip], t: f64, look: &Look) -> Result<(), Fail> {
    linkbots_report::ensure_font().map_err(|e| e.to_string())?;
    rgb.fill(255);
    let stride = look.width as usize * 3;
    for (i, clip) in clips.iter().enumerate() {
        let f = clip.frame_at(clip.time[0] + t);
        let ((left, top, w, h), b) = tile_geometry(clip, i, clips.len(), f, look);
        let th = h + HEADER;
        let mut tile = vec![255u8; (w * th * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut tile, (w, th)).into_drawing_area();
            draw_tile(&root, clip, f, (w, h), b, look)?;
            root.present().map_err(fail)?;
        }
        let y0 = (top - HEADER) as usize;
        for row in 0..th as usize {
            let at = (y0 + row) * stride + left as usize * 3;
            if at + w as usize * 3 <= rgb.len() {
                rgb[at..at + w as usize * 3]
                    .copy_from_slice(&tile[row * w as usize * 3..(row + 1) * w as usize * 3]);
            }
        }
    }
    Ok(())
}

fn draw_tile<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    clip: &Clip,
    f: usize,
    (w, h): (u32, u32),
    b: Bounds,
    look: &Look,
) -> Result<(), Fail> {
    // The plot sits below the header, in the tile's own pixels.
    let (left, top) = (0u32, HEADER);
    let px = |p: [f64; 2]| -> (i32, i32) {
        let (x, y) = b.to_pixel(p, w as f64, h as f64);
        (
            (left as f64 + x).round() as i32,
            (top as f64 + y).round() as i32,
        )
    };
    let scale = w as f64 / (b.x1 - b.x0);
    let thin = |c: RGBColor, px: u32| ShapeStyle::from(c).stroke_width(px);
    // The tile's own buffer clips whatever reaches beyond it.
    for wall in &clip.walls {
        let pts: Vec<(i32, i32)> = wall.iter().map(|&p| px(p)).collect();
        root.draw(&PathElement::new(pts, thin(BLACK, 3)))
            .map_err(fail)?;
    }
    for o in &clip.objects {
        let [x, y, a] = o.pose[f];
        if !(x.is_finite() && y.is_finite() && a.is_finite()) {
            continue;
        }
        let (s, c) = a.sin_cos();
        let world: Vec<[f64; 2]> = o
            .outline
            .iter()
            .map(|v| [x + c * v[0] - s * v[1], y + s * v[0] + c * v[1]])
            .collect();
        let pts: Vec<(i32, i32)> = world.iter().map(|&p| px(p)).collect();
        if pts.is_empty() {
            continue;
        }
        root.draw(&Polygon::new(pts.clone(), RGBColor(215, 215, 215).filled()))
            .map_err(fail)?;
        let mut ring = pts.clone();
        ring.push(pts[0]);
        root.draw(&PathElement::new(ring, thin(RGBColor(90, 90, 90), 2)))
            .map_err(fail)?;
        let r = o
            .outline
            .iter()
            .map(|v| v[0].hypot(v[1]))
            .fold(0.0, f64::max);
        root.draw(&PathElement::new(
            vec![px([x, y]), px([x + c * r, y + s * r])],
            thin(RGBColor(90, 90, 90), 2),
        ))
        .map_err(fail)?;
    }
    if look.trails {
        for (ci, ch) in clip.chains.iter().enumerate() {
            let b = ch.first + ch.centre;
            // At most about 400 points of trail: every frame's picture redraws it.
            let step = (f / 400).max(1);
            let mut pts: Vec<(i32, i32)> = clip.bots[..=f]
                .iter()
                .step_by(step)
                .map(|fr| px(fr[b]))
                .collect();
            pts.push(px(clip.bots[f][b]));
            let RGBColor(r, g, bl) = chain_colour(ci);
            let light = RGBColor(
                ((r as u16 + 2 * 255) / 3) as u8,
                ((g as u16 + 2 * 255) / 3) as u8,
                ((bl as u16 + 2 * 255) / 3) as u8,
            );
            root.draw(&PathElement::new(pts, thin(light, 2)))
                .map_err(fail)?;
        }
    }
    let bots = &clip.bots[f];
    for (a, c) in clip.links() {
        root.draw(&PathElement::new(
            vec![px(bots[a]), px(bots[c])],
            thin(
                RGBColor(60, 60, 60),
                (0.3 * clip.d * scale).clamp(2.0, 8.0) as u32,
            ),
        ))
        .map_err(fail)?;
    }
    let radius = (0.5 * clip.d * scale).max(2.0);
    for (ci, ch) in clip.chains.iter().enumerate() {
        let range = ch.first..ch.first + ch.n;
        for (&bot, &phi) in bots[range.clone()].iter().zip(&clip.heading[f][range]) {
            let colour = match look.colour {
                Colour::ByChain => chain_colour(ci),
                Colour::ByHeading => heading_colour(phi),
            };
            let p = px(bot);
            root.draw(&Circle::new(p, radius.round() as i32, colour.filled()))
                .map_err(fail)?;
            let tip = [
                bot[0] + 0.5 * clip.d * phi.cos(),
                bot[1] + 0.5 * clip.d * phi.sin(),
            ];
            root.draw(&PathElement::new(vec![p, px(tip)], thin(WHITE, 2)))
                .map_err(fail)?;
        }
    }
    let font = TextStyle::from((linkbots_report::FONT_FAMILY, 14).into_font());
    let head_top = top.saturating_sub(HEADER) as i32 + 4;
    root.draw(&Text::new(
        clip.label.clone(),
        (left as i32 + 6, head_top),
        font.clone(),
    ))
    .map_err(fail)?;
    let stamp = format!("t = {:.1} s", clip.time[f] - clip.time[0]);
    root.draw(&Text::new(
        stamp,
        ((left + w) as i32 - 6, head_top),
        font.clone().pos(Pos::new(HPos::Right, VPos::Top)),
    ))
    .map_err(fail)?;
    let len = scale_length(b.x1 - b.x0);
    let (x0, y0) = (left as i32 + 10, (top + h) as i32 - 12);
    let x1 = x0 + (len * scale).round() as i32;
    root.draw(&PathElement::new(vec![(x0, y0), (x1, y0)], thin(BLACK, 3)))
        .map_err(fail)?;
    root.draw(&Text::new(
        format!("{len} cm"),
        (x1 + 6, y0),
        font.pos(Pos::new(HPos::Left, VPos::Center)),
    ))
    .map_err(fail)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_clip::walker;

    fn look() -> Look {
        Look {
            width: 320,
            height: 240,
            trails: true,
            colour: Colour::ByChain,
            follow: None,
        }
    }

    fn pixel(rgb: &[u8], w: u32, (x, y): (f64, f64)) -> [u8; 3] {
        let k = (y.round() as usize * w as usize + x.round() as usize) * 3;
        [rgb[k], rgb[k + 1], rgb[k + 2]]
    }

    #[test]
    fn a_bot_is_drawn_where_the_plane_maps_it_and_moves_with_time() {
        let clip = walker();
        let l = look();
        let ((left, top, w, h), b) = tile_geometry(&clip, 0, 1, 0, &l);
        let mut rgb = vec![0; (l.width * l.height * 3) as usize];
        draw(&mut rgb, std::slice::from_ref(&clip), 0.0, &l).expect("draws");
        let at = |p: [f64; 2]| {
            let (x, y) = b.to_pixel(p, w as f64, h as f64);
            (x + left as f64, y + top as f64)
        };
        // The top bot (y = 2) is away from the link's bar at its far side.
        let colour = [0, 114, 178];
        assert_eq!(pixel(&rgb, l.width, at([-0.3, 2.0])), colour);
        assert_eq!(pixel(&rgb, l.width, at([4.0, 2.0])), [255, 255, 255]);
        draw(&mut rgb, std::slice::from_ref(&clip), 4.0, &l).expect("draws");
        // Left of the centre: the heading tick points along +x.
        assert_eq!(pixel(&rgb, l.width, at([3.7, 2.0])), colour);
        assert_ne!(pixel(&rgb, l.width, at([-0.3, 2.0])), colour);
    }

    #[test]
    fn tiles_fill_a_square_grid() {
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(2), (1, 2));
        assert_eq!(grid(3), (2, 2));
        assert_eq!(grid(5), (2, 3));
    }

    #[test]
    fn scale_bars_are_round() {
        assert_eq!(scale_length(45.0), 5.0);
        assert_eq!(scale_length(12.0), 2.0);
        assert_eq!(scale_length(200.0), 20.0);
    }
}
