//! Pictures of models, surfaces and curves, so a person can look without a CAD viewer.
//!
//! A [`Scene`] holds what to show (shaded triangles, edges, control nets, curves); a
//! [`Camera`] looks at it orthographically from a [`View`]; [`render`] rasterizes it
//! (z-buffer, two-light shading, lines over the surface where they are not behind it,
//! supersampled), and the [`Image`] is written as PNG. [`svg`] draws a scene's lines as
//! SVG, for curves.
//!
//! ```
//! use knotwork_io::render::{render, Camera, Scene, View};
//! use knotwork::math::{DVec3, Tolerance};
//! use knotwork::tessellate::{mesh_solid, MeshOptions};
//! use knotwork::topology::{primitives, Model};
//! let mut m = Model::new(Tolerance::new(1e-7)?);
//! let cube = primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE)?;
//! let mesh = mesh_solid(&m, cube, &MeshOptions::new(0.01, 0.5)?)?;
//! let mut scene = Scene::new();
//! scene.add_mesh(&mesh);
//! scene.add_edges(&mesh);
//! let camera = Camera::fit(View::Iso, (64, 48), scene.points());
//! let image = render(&scene, &camera)?;
//! assert_eq!((image.width, image.height), (64, 48));
//! assert_ne!(image.pixel(32, 24), [255, 255, 255]); // the cube, not the background
//! assert_eq!(image.pixel(0, 0), [255, 255, 255]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod camera;
mod png;
mod raster;
mod scene;
mod svg;

pub use camera::{Camera, View, VIEW_NAMES};
pub use scene::{Line, Scene, Style, FEATURE_ANGLE};
pub use svg::svg;

use crate::IoError;

/// Largest side of a picture, in pixels.
pub const MAX_SIDE: u32 = 16_384;

/// An 8-bit RGB picture, rows from the top.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Red, green and blue of each pixel, row by row.
    pub rgb: Vec<u8>,
}

/// The background's colour.
pub const BACKGROUND: [u8; 3] = [255, 255, 255];

impl Image {
    /// The colour of pixel (x, y), x from the left and y from the top (both in range).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// The picture of `scene` through `camera`; refuses a size with a side of 0 or above
/// [`MAX_SIDE`].
pub fn render(scene: &Scene, camera: &Camera) -> Result<Image, IoError> {
    check_size(camera.size)?;
    Ok(raster::rasterize(scene, camera))
}

/// Refuses a picture size with a side of 0 or above [`MAX_SIDE`].
pub fn check_size(size: (u32, u32)) -> Result<(), IoError> {
    if size.0 == 0 || size.1 == 0 || size.0 > MAX_SIDE || size.1 > MAX_SIDE {
        return Err(IoError::Unwritable {
            what: format!("a picture of {}x{} pixels", size.0, size.1),
            message: format!("each side must be 1 to {MAX_SIDE} pixels"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use knotwork::mesh::{Mesh, TriangleGroup};

    /// The square [0, 1]^2 in the plane z = `z`, two triangles facing +Z.
    fn square(z: f64) -> Mesh {
        Mesh {
            positions: vec![
                DVec3::new(0.0, 0.0, z),
                DVec3::new(1.0, 0.0, z),
                DVec3::new(1.0, 1.0, z),
                DVec3::new(0.0, 1.0, z),
            ],
            groups: vec![TriangleGroup {
                vertices: vec![0, 1, 2, 3],
                normals: vec![DVec3::Z; 4],
                triangles: vec![[0, 1, 2], [0, 2, 3]],
            }],
        }
    }

    fn covered(image: &Image) -> usize {
        image.rgb.chunks(3).filter(|p| *p != BACKGROUND).count()
    }

    #[test]
    fn a_square_from_above_fills_its_pixels_and_nothing_else() {
        let mut scene = Scene::new();
        scene.add_mesh(&square(0.0));
        let camera = Camera::fit(View::Top, (100, 100), scene.points());
        let image = render(&scene, &camera).unwrap();
        // the margin is 6 pixels: the square spans pixels 6..94 on both axes
        assert_ne!(image.pixel(6, 6), BACKGROUND);
        assert_ne!(image.pixel(93, 93), BACKGROUND);
        assert_eq!(image.pixel(5, 50), BACKGROUND);
        assert_eq!(image.pixel(50, 94), BACKGROUND);
        assert_eq!(covered(&image), 88 * 88);
        // a plane facing the viewer shades evenly
        assert_eq!(image.pixel(10, 10), image.pixel(80, 70));
        // and a picture is the same every time
        assert_eq!(render(&scene, &camera).unwrap(), image);
    }

    #[test]
    fn the_nearer_surface_hides_the_farther_one() {
        // the near square's pixels take the near normal's shade, whichever comes first
        let tilted = |z: f64, n: DVec3| {
            let mut m = square(z);
            m.groups[0].normals = vec![n; 4];
            m
        };
        let a = tilted(0.0, DVec3::new(0.6, 0.0, 0.8));
        let b = tilted(1.0, DVec3::Z);
        for order in [[&a, &b], [&b, &a]] {
            let mut scene = Scene::new();
            scene.add_mesh(order[0]);
            scene.add_mesh(order[1]);
            let camera = Camera::fit(View::Top, (50, 50), scene.points());
            let image = render(&scene, &camera).unwrap();
            let mut only_b = Scene::new();
            only_b.add_mesh(&b);
            let reference = render(&only_b, &camera).unwrap();
            assert_eq!(image.pixel(25, 25), reference.pixel(25, 25));
        }
    }

    #[test]
    fn lines_show_in_front_and_hide_behind_the_surface() {
        let line = |z: f64, style: Style| Line {
            points: vec![DVec3::new(0.2, 0.5, z), DVec3::new(0.8, 0.5, z)],
            style,
        };
        let mut plain = Scene::new();
        plain.add_mesh(&square(0.0));
        let camera = Camera::fit(View::Top, (100, 100), plain.points());
        let surface = render(&plain, &camera).unwrap().pixel(50, 50);
        let draw = |l: Line| {
            let mut s = plain.clone();
            s.lines.push(l);
            render(&s, &camera).unwrap().pixel(50, 50)
        };
        // on the surface and above it the line shows; below it, it is hidden
        assert_ne!(draw(line(0.0, Style::Feature)), surface);
        assert_ne!(draw(line(0.5, Style::Feature)), surface);
        assert_eq!(draw(line(-0.5, Style::Feature)), surface);
        // a hidden control net shows faintly: between the surface and its own ink
        let faint = draw(line(-0.5, Style::Control));
        let full = draw(line(0.5, Style::Control));
        assert_ne!(faint, surface);
        assert_ne!(faint, full);
        for k in 0..3 {
            let (lo, hi) = (surface[k].min(full[k]), surface[k].max(full[k]));
            assert!(
                faint[k] >= lo && faint[k] <= hi,
                "{faint:?} {surface:?} {full:?}"
            );
        }
    }

    #[test]
    fn edges_of_a_box_are_sharp_and_a_seam_is_smooth() {
        use knotwork::math::Tolerance;
        use knotwork::tessellate::{mesh_solid, MeshOptions};
        use knotwork::topology::{primitives, Model};
        let options = MeshOptions::new(0.01, 0.5).unwrap();
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let cube = primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE).unwrap();
        let mesh = mesh_solid(&m, cube, &options).unwrap();
        let mut scene = Scene::new();
        // every box edge is one segment, seen from its two faces
        assert_eq!(scene.add_edges(&mesh), (12, 0));
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let frame = knotwork::geometry::Frame::WORLD;
        let cyl = primitives::add_cylinder(&mut m, frame, 1.0, 2.0).unwrap();
        let mesh = mesh_solid(&m, cyl, &options).unwrap();
        let mut scene = Scene::new();
        let (sharp, smooth) = scene.add_edges(&mesh);
        // the two rims are sharp; the seam is smooth, its segments drawn first
        assert!(sharp > 0 && smooth > 0, "{sharp} {smooth}");
        assert_eq!(scene.lines[0].style, Style::Smooth);
        assert_eq!(scene.lines.last().map(|l| l.style), Some(Style::Feature));
    }

    #[test]
    fn sizes_out_of_range_are_refused() {
        let scene = Scene::new();
        for size in [(0, 10), (10, 0), (MAX_SIDE + 1, 10)] {
            let camera = Camera::fit(View::Iso, size, scene.points());
            assert!(render(&scene, &camera).is_err(), "{size:?}");
        }
    }

    #[test]
    fn png_and_svg_carry_the_picture() {
        let mut scene = Scene::new();
        let c = knotwork::geometry::circle(&knotwork::geometry::Frame::WORLD, 1.0).unwrap();
        let points = scene.add_curve(&c, true).unwrap();
        assert!(points > 100);
        let camera = Camera::fit(View::Top, (40, 30), scene.points());
        let png = render(&scene, &camera).unwrap().to_png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
        // IHDR: width and height, big-endian, after the signature and chunk header
        assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 40);
        assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 30);
        let drawing = svg(&scene, &camera);
        assert!(drawing.starts_with("<svg") && drawing.trim_end().ends_with("</svg>"));
        // the curve, its control polygon, and one square per control point
        assert_eq!(drawing.matches("<polyline").count(), 2);
        assert_eq!(
            drawing.matches("<rect x=").count(),
            c.control_points().len()
        );
    }
}
