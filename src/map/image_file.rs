//! Plain images (PNG, JPEG, PGM): a pixel is an obstacle when its grey value is below the
//! threshold (design.md §1).

use std::io::Cursor;
use std::path::Path;

use image::{GrayImage, ImageFormat, ImageReader};

use super::{MapError, OccupancyMap};
use crate::geometry::Point;

/// Decodes an image (format from its content, not its name) to 8-bit grey.
pub(crate) fn decode_grey(path: &Path, bytes: &[u8]) -> Result<GrayImage, MapError> {
    let bad = |reason: String| MapError::Image {
        path: path.to_path_buf(),
        reason,
    };
    let reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| bad(e.to_string()))?;
    match reader.format() {
        Some(ImageFormat::Png | ImageFormat::Jpeg | ImageFormat::Pnm) => {}
        Some(other) => return Err(bad(format!("{other:?} images are not supported"))),
        None => return Err(bad("the content is not an image".into())),
    }
    let img = reader.decode().map_err(|e| bad(e.to_string()))?;
    Ok(img.to_luma8())
}

/// An occupancy map from encoded image bytes: grey < `threshold` is an obstacle.
/// `path` names the source in errors (the built-in map has no file).
pub fn image_map_from_bytes(
    path: &Path,
    bytes: &[u8],
    resolution: f64,
    origin: Point,
    threshold: u8,
) -> Result<OccupancyMap, MapError> {
    let grey = decode_grey(path, bytes)?;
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
        assert_eq!(m.occupancy(), &[true, true, false, false]);
        let m = image_map_from_bytes(Path::new("t.png"), &bytes, 0.1, Point::ZERO, 100).unwrap();
        assert_eq!(m.occupancy(), &[true, false, false, false]);
    }

    #[test]
    fn text_is_not_an_image() {
        let e = image_map_from_bytes(Path::new("t.png"), b"hello", 0.1, Point::ZERO, 128);
        assert!(matches!(e, Err(MapError::Image { .. })), "{e:?}");
    }

    #[test]
    fn pgm_is_read() {
        let bytes = b"P5\n2 2\n255\n\x00\xff\xff\x00".to_vec();
        let m = image_map_from_bytes(Path::new("t.pgm"), &bytes, 0.1, Point::ZERO, 128).unwrap();
        assert_eq!(m.occupancy(), &[true, false, false, true]);
    }
}
