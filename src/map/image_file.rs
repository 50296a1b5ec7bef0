//! Plain images (PNG, JPEG, PGM): a pixel is an obstacle when its grey value is below the
//! threshold (design.md §1).

use std::io::Cursor;
use std::path::Path;

use image::{GrayImage, ImageFormat, ImageReader};

use super::{InputLimits, MapError, OccupancyMap};
use crate::geometry::Point;

/// Decodes an image (format from its content, not its name) to 8-bit grey. The size is read
/// from the header first: more than `limits.max_pixels` pixels is an error before anything is
/// decoded (a 439 KB PNG can claim 20000² pixels).
pub(crate) fn decode_grey(
    path: &Path,
    bytes: &[u8],
    limits: &InputLimits,
) -> Result<GrayImage, MapError> {
    let bad = |reason: String| MapError::Image {
        path: path.to_path_buf(),
        reason,
    };
    let reader = || {
        let reader = ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| bad(e.to_string()))?;
        match reader.format() {
            Some(ImageFormat::Png | ImageFormat::Jpeg | ImageFormat::Pnm) => Ok(reader),
            Some(other) => Err(bad(format!("{other:?} images are not supported"))),
            None => Err(bad("the content is not an image".into())),
        }
    };
    let (width, height) = reader()?
        .into_dimensions()
        .map_err(|e| bad(e.to_string()))?;
    if u64::from(width) * u64::from(height) > limits.max_pixels {
        return Err(MapError::TooManyPixels {
            path: path.to_path_buf(),
            width,
            height,
            max: limits.max_pixels,
        });
    }
    // The decoder's own allocation cap: room for 16-bit RGBA at the pixel cap.
    let mut decode_limits = image::Limits::default();
    decode_limits.max_alloc = Some(
        limits
            .max_pixels
            .saturating_mul(8)
            .max(decode_limits.max_alloc.unwrap_or(0)),
    );
    let mut reader = reader()?;
    reader.limits(decode_limits);
    let img = reader.decode().map_err(|e| bad(e.to_string()))?;
    Ok(img.to_luma8())
}

/// An occupancy map from encoded image bytes: grey < `threshold` is an obstacle.
/// `path` names the source in errors (the built-in map has no file). Default [`InputLimits`].
pub fn image_map_from_bytes(
    path: &Path,
    bytes: &[u8],
    resolution: f64,
    origin: Point,
    threshold: u8,
) -> Result<OccupancyMap, MapError> {
    image_map_from_bytes_with(
        path,
        bytes,
        resolution,
        origin,
        threshold,
        &InputLimits::default(),
    )
}

/// [`image_map_from_bytes`] with an explicit pixel cap.
pub fn image_map_from_bytes_with(
    path: &Path,
    bytes: &[u8],
    resolution: f64,
    origin: Point,
    threshold: u8,
    limits: &InputLimits,
) -> Result<OccupancyMap, MapError> {
    let grey = decode_grey(path, bytes, limits)?;
    let (w, h) = (grey.width() as usize, grey.height() as usize);
    let occupied = grey.as_raw().iter().map(|&v| v < threshold).collect();
    OccupancyMap::new(path, w, h, resolution, origin, occupied)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(w: u32, h: u32, px: &[u8]) -> Vec<u8> {
        let img = GrayImage::from_raw(w, h, px.to_vec()).unwrap();
        let mut out = Cursor::new(Vec::new());
        img.write_to(&mut out, ImageFormat::Png).unwrap();
        out.into_inner()
    }

    #[test]
    fn threshold_splits_grey_values() {
        let bytes = png(2, 2, &[0, 127, 128, 255]);
        let m = image_map_from_bytes(Path::new("t.png"), &bytes, 0.1, Point::ZERO, 128).unwrap();
        assert_eq!(m.occupancy().to_vec(), &[true, true, false, false]);
        let m = image_map_from_bytes(Path::new("t.png"), &bytes, 0.1, Point::ZERO, 100).unwrap();
        assert_eq!(m.occupancy().to_vec(), &[true, false, false, false]);
    }

    #[test]
    fn text_is_not_an_image() {
        let e = image_map_from_bytes(Path::new("t.png"), b"hello", 0.1, Point::ZERO, 128);
        assert!(matches!(e, Err(MapError::Image { .. })), "{e:?}");
    }

    #[test]
    fn the_pixel_cap_is_checked_from_the_header() {
        // A PGM header claiming 20000 × 20000 pixels with no data: refused before decoding.
        let bytes = b"P5\n20000 20000\n255\n\x00".to_vec();
        let e = image_map_from_bytes(Path::new("t.pgm"), &bytes, 0.1, Point::ZERO, 128);
        let e = e.unwrap_err().to_string();
        assert!(e.contains("20000×20000 = 400000000 pixels"), "{e}");
        let small = InputLimits {
            max_pixels: 3,
            ..InputLimits::default()
        };
        let bytes = png(2, 2, &[0, 127, 128, 255]);
        let e =
            image_map_from_bytes_with(Path::new("t.png"), &bytes, 0.1, Point::ZERO, 128, &small);
        assert!(
            matches!(e, Err(MapError::TooManyPixels { max: 3, .. })),
            "{e:?}"
        );
    }

    #[test]
    fn pgm_is_read() {
        let bytes = b"P5\n2 2\n255\n\x00\xff\xff\x00".to_vec();
        let m = image_map_from_bytes(Path::new("t.pgm"), &bytes, 0.1, Point::ZERO, 128).unwrap();
        assert_eq!(m.occupancy().to_vec(), &[true, false, false, true]);
    }
}
