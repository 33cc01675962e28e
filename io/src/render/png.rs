//! PNG encoding of a picture (8-bit RGB), written atomically.

use super::Image;
use crate::atomic::write_atomic;
use crate::IoError;
use std::path::Path;

impl Image {
    /// The picture as PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>, IoError> {
        let mut out = Vec::new();
        let fail = |e: ::png::EncodingError| IoError::Unwritable {
            what: "a PNG picture".to_string(),
            message: e.to_string(),
        };
        {
            let mut encoder = ::png::Encoder::new(&mut out, self.width, self.height);
            encoder.set_color(::png::ColorType::Rgb);
            encoder.set_depth(::png::BitDepth::Eight);
            let mut writer = encoder.write_header().map_err(fail)?;
            writer.write_image_data(&self.rgb).map_err(fail)?;
            writer.finish().map_err(fail)?;
        }
        Ok(out)
    }

    /// Writes the picture to `path` as PNG, atomically.
    pub fn write_png(&self, path: &Path) -> Result<(), IoError> {
        write_atomic(path, &self.to_png()?)
    }
}
