//! Pixel comparison for snapshot tests.

use image::{Rgba, RgbaImage};

/// The two images have different dimensions.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("images differ in size: {a_width}x{a_height} vs {b_width}x{b_height}")]
pub struct ImageSizeMismatch {
    pub a_width: u32,
    pub a_height: u32,
    pub b_width: u32,
    pub b_height: u32,
}

#[derive(Debug, Clone)]
pub struct DiffReport {
    /// Pixels where some channel differs by more than the threshold.
    pub differing: u64,
    /// Largest channel difference anywhere (0 when identical).
    pub max_channel_delta: u8,
    /// Differing pixels in red over a dimmed copy of the first image.
    pub image: RgbaImage,
}

impl DiffReport {
    pub fn is_match(&self) -> bool {
        self.differing == 0
    }
}

/// Compares `a` and `b`: a pixel differs when any channel (alpha included) differs by more
/// than `threshold`.
pub fn diff_images(
    a: &RgbaImage,
    b: &RgbaImage,
    threshold: u8,
) -> Result<DiffReport, ImageSizeMismatch> {
    if a.dimensions() != b.dimensions() {
        return Err(ImageSizeMismatch {
            a_width: a.width(),
            a_height: a.height(),
            b_width: b.width(),
            b_height: b.height(),
        });
    }
    let mut image = RgbaImage::new(a.width(), a.height());
    let mut differing = 0;
    let mut max_channel_delta = 0;
    for ((pa, pb), out) in a.pixels().zip(b.pixels()).zip(image.pixels_mut()) {
        let delta = (0..4).map(|k| pa[k].abs_diff(pb[k])).max().unwrap_or(0);
        max_channel_delta = max_channel_delta.max(delta);
        *out = if delta > threshold {
            differing += 1;
            Rgba([255, 0, 0, 255])
        } else {
            // Dimmed so the red stands out while the scene stays recognisable.
            Rgba([pa[0] / 3, pa[1] / 3, pa[2] / 3, 255])
        };
    }
    Ok(DiffReport {
        differing,
        max_channel_delta,
        image,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gradient(w: u32, h: u32) -> RgbaImage {
        RgbaImage::from_fn(w, h, |x, y| Rgba([(x * 7) as u8, (y * 5) as u8, 128, 255]))
    }

    #[test]
    fn identical_images_match() {
        let a = gradient(31, 17);
        let report = diff_images(&a, &a.clone(), 0).unwrap();
        assert!(report.is_match());
        assert_eq!(report.max_channel_delta, 0);
    }

    #[test]
    fn counts_exactly_the_edited_pixels() {
        let a = gradient(40, 30);
        let mut b = a.clone();
        // 37 pixels changed beyond the threshold, in different channels.
        for i in 0..37u32 {
            let px = b.get_pixel_mut(i, 1);
            px[(i % 4) as usize] ^= 0x80;
        }
        // 5 pixels changed by exactly the threshold: not counted.
        for i in 0..5u32 {
            let px = b.get_pixel_mut(i, 29);
            px[2] += 3;
        }
        let report = diff_images(&a, &b, 3).unwrap();
        assert_eq!(report.differing, 37);
        assert_eq!(report.max_channel_delta, 128);
        assert_eq!(*report.image.get_pixel(0, 1), Rgba([255, 0, 0, 255]));
        assert_ne!(*report.image.get_pixel(0, 29), Rgba([255, 0, 0, 255]));
        assert_eq!(
            report
                .image
                .pixels()
                .filter(|p| p[0] == 255 && p[1] == 0)
                .count(),
            37
        );
        // With threshold 2 the 5 small edits count too.
        assert_eq!(diff_images(&a, &b, 2).unwrap().differing, 42);
    }

    #[test]
    fn different_sizes_are_an_error() {
        let err = diff_images(&gradient(10, 10), &gradient(10, 11), 0).unwrap_err();
        assert_eq!(err.to_string(), "images differ in size: 10x10 vs 10x11");
    }
}
