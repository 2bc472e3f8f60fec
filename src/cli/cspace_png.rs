//! The picture `armviz cspace --out` writes: the slice's cells, and over them what a plan
//! shows in that plane. Joint I runs to the right, joint J up.

use image::{Rgba, RgbaImage};

use crate::render::{Rgba as Colour, palette, tree_colour};
use crate::view::{CSpaceSlice, SliceOverlay, UnitPoint};

/// The smallest side the picture is drawn at, pixels: a small slice is scaled up by whole
/// pixels per cell so that the plan's lines stay readable.
const MIN_SIDE_PX: usize = 512;

const FREE: Rgba<u8> = Rgba([46, 50, 56, 255]);
const COLLIDING: Rgba<u8> = Rgba([150, 72, 70, 255]);

fn rgba(c: Colour) -> Rgba<u8> {
    Rgba(c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8))
}

/// A picture of `slice`, with `overlay` (in the slice's unit coordinates) drawn over it.
pub fn picture(slice: &CSpaceSlice, overlay: Option<&SliceOverlay>) -> RgbaImage {
    let scale = MIN_SIDE_PX.div_ceil(slice.size).max(1);
    let side = (slice.size * scale) as u32;
    let n = slice.size;
    let mut image = RgbaImage::from_fn(side, side, |x, y| {
        let column = x as usize / scale;
        // Row 0 (lo_J) at the bottom.
        let row = n - 1 - y as usize / scale;
        if slice.is_free(row, column) {
            FREE
        } else {
            COLLIDING
        }
    });
    if let Some(overlay) = overlay {
        let mut canvas = Canvas {
            image: &mut image,
            side: f64::from(side),
        };
        for edge in &overlay.tree {
            let colour = rgba(tree_colour(edge.age));
            canvas.line(edge.from, edge.to, colour, 1);
        }
        for pair in overlay.path.windows(2) {
            canvas.line(pair[0], pair[1], rgba(palette::PATH), 3);
        }
        for pair in overlay.trajectory.windows(2) {
            canvas.line(pair[0], pair[1], rgba(palette::START), 2);
        }
        if let Some(start) = overlay.start {
            canvas.dot(start, rgba(palette::START), 6);
        }
        if let Some(goal) = overlay.goal {
            canvas.dot(goal, rgba(palette::GOAL), 6);
        }
    }
    image
}

/// Draws in unit coordinates on a square image.
struct Canvas<'a> {
    image: &'a mut RgbaImage,
    side: f64,
}

impl Canvas<'_> {
    fn pixel(&self, u: UnitPoint) -> (f64, f64) {
        (u[0] * self.side, (1.0 - u[1]) * self.side)
    }

    /// A filled square of `width` pixels centred at pixel (x, y), clipped to the image.
    fn stamp(&mut self, x: f64, y: f64, width: i64, colour: Rgba<u8>) {
        let half = width / 2;
        let (cx, cy) = (x.floor() as i64, y.floor() as i64);
        for py in cy - half..cy - half + width {
            for px in cx - half..cx - half + width {
                if (0..self.image.width() as i64).contains(&px)
                    && (0..self.image.height() as i64).contains(&py)
                {
                    self.image.put_pixel(px as u32, py as u32, colour);
                }
            }
        }
    }

    fn line(&mut self, a: UnitPoint, b: UnitPoint, colour: Rgba<u8>, width: i64) {
        let (ax, ay) = self.pixel(a);
        let (bx, by) = self.pixel(b);
        // Half-pixel steps leave no gaps; an off-image end (a point outside the limits) is
        // clipped pixel by pixel.
        let steps = (2.0 * (bx - ax).abs().max((by - ay).abs())).ceil().min(1e5) as usize + 1;
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            self.stamp(ax + t * (bx - ax), ay + t * (by - ay), width, colour);
        }
    }

    fn dot(&mut self, u: UnitPoint, colour: Rgba<u8>, radius: i64) {
        let (x, y) = self.pixel(u);
        for dy in -radius..=radius {
            for dx in -radius..=radius {
                if dx * dx + dy * dy <= radius * radius {
                    self.stamp(x + dx as f64, y + dy as f64, 1, colour);
                }
            }
        }
    }
}
