//! Where a picture is looked at from: a named view or a direction, and the orthographic
//! camera that fits a scene's points into the picture.

use glam::DVec3;
use std::fmt;
use std::str::FromStr;

/// The direction a model is looked at from, with +Z up (CAD's convention: `front` looks
/// along +Y, `top` down -Z, `right` along -X; `iso` from the front, right and top).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// From (1, -1, 1): the front, right and top faces of a box.
    Iso,
    /// From +Z, +X to the right.
    Top,
    /// From -Z, +X to the right.
    Bottom,
    /// From -Y, +X to the right.
    Front,
    /// From +Y, -X to the right.
    Back,
    /// From -X, -Y to the right.
    Left,
    /// From +X, +Y to the right.
    Right,
    /// From a direction of the caller's (towards the viewer, not zero), +Z up where it
    /// can be.
    From(DVec3),
}

/// The names [`View`] parses, as a help text lists them.
pub const VIEW_NAMES: &str = "iso, top, bottom, front, back, left, right, or a direction x,y,z";

impl FromStr for View {
    type Err = String;
    fn from_str(s: &str) -> Result<View, String> {
        Ok(match s.trim().to_ascii_lowercase().as_str() {
            "iso" | "isometric" => View::Iso,
            "top" => View::Top,
            "bottom" => View::Bottom,
            "front" => View::Front,
            "back" => View::Back,
            "left" => View::Left,
            "right" => View::Right,
            other => {
                let parts: Vec<&str> = other.split(',').collect();
                let numbers: Option<Vec<f64>> =
                    parts.iter().map(|p| p.trim().parse::<f64>().ok()).collect();
                match numbers.as_deref() {
                    Some(&[x, y, z]) => {
                        let d = DVec3::new(x, y, z);
                        if !d.is_finite() || d.length() == 0.0 {
                            return Err(format!(
                                "view direction {s}: it must be finite and not zero"
                            ));
                        }
                        View::From(d)
                    }
                    _ => return Err(format!("unknown view `{s}`; the views are {VIEW_NAMES}")),
                }
            }
        })
    }
}

impl fmt::Display for View {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            View::Iso => f.write_str("iso"),
            View::Top => f.write_str("top"),
            View::Bottom => f.write_str("bottom"),
            View::Front => f.write_str("front"),
            View::Back => f.write_str("back"),
            View::Left => f.write_str("left"),
            View::Right => f.write_str("right"),
            View::From(d) => write!(f, "{},{},{}", d.x, d.y, d.z),
        }
    }
}

impl View {
    /// The camera's right, up and towards-the-viewer axes (orthonormal, right-handed).
    pub fn axes(&self) -> [DVec3; 3] {
        let (right, up, toward) = match *self {
            View::Top => (DVec3::X, DVec3::Y, DVec3::Z),
            View::Bottom => (DVec3::X, DVec3::NEG_Y, DVec3::NEG_Z),
            View::Front => (DVec3::X, DVec3::Z, DVec3::NEG_Y),
            View::Back => (DVec3::NEG_X, DVec3::Z, DVec3::Y),
            View::Left => (DVec3::NEG_Y, DVec3::Z, DVec3::NEG_X),
            View::Right => (DVec3::Y, DVec3::Z, DVec3::X),
            View::Iso => return up_from(DVec3::new(1.0, -1.0, 1.0)),
            View::From(d) => return up_from(d),
        };
        [right, up, toward]
    }
}

/// Axes looking from `toward`, with +Z up, or +Y where `toward` is along Z.
fn up_from(toward: DVec3) -> [DVec3; 3] {
    let t = toward.normalize();
    let z_up = DVec3::Z - t * t.z;
    let up = if z_up.length() > 1e-9 {
        z_up.normalize()
    } else {
        (DVec3::Y - t * t.y).normalize()
    };
    [up.cross(t), up, t]
}

/// An orthographic camera fitted to a picture: a scene point's pixel position (x right,
/// y down, from the picture's top left corner) and its depth (larger is nearer).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The view's right, up and towards-the-viewer axes.
    pub axes: [DVec3; 3],
    /// The picture's width and height in pixels.
    pub size: (u32, u32),
    /// Pixels per model unit.
    pub scale: f64,
    /// The model point at the picture's centre.
    pub center: DVec3,
}

/// Share of the picture's smaller side left empty around the model on each side.
const MARGIN: f64 = 0.06;

impl Camera {
    /// The camera of `view` that fits `points` into a picture of `size` pixels, with a
    /// margin, keeping the aspect ratio; a lone point (or none) gets unit scale.
    pub fn fit(view: View, size: (u32, u32), points: impl IntoIterator<Item = DVec3>) -> Camera {
        let axes = view.axes();
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in points {
            let q = DVec3::new(p.dot(axes[0]), p.dot(axes[1]), p.dot(axes[2]));
            lo = lo.min(q);
            hi = hi.max(q);
        }
        if !lo.is_finite() || !hi.is_finite() {
            lo = DVec3::ZERO;
            hi = DVec3::ZERO;
        }
        let (w, h) = (size.0 as f64, size.1 as f64);
        let margin = MARGIN * w.min(h);
        let extent = hi - lo;
        let sx = (w - 2.0 * margin) / extent.x;
        let sy = (h - 2.0 * margin) / extent.y;
        let scale = match (extent.x > 0.0, extent.y > 0.0) {
            (true, true) => sx.min(sy),
            (true, false) => sx,
            (false, true) => sy,
            (false, false) => 1.0,
        };
        let mid = (lo + hi) * 0.5;
        Camera {
            axes,
            size,
            scale,
            center: axes[0] * mid.x + axes[1] * mid.y + axes[2] * mid.z,
        }
    }

    /// The pixel position (x right, y down) and depth (larger is nearer) of `p`.
    pub fn project(&self, p: DVec3) -> DVec3 {
        let d = p - self.center;
        DVec3::new(
            self.size.0 as f64 * 0.5 + d.dot(self.axes[0]) * self.scale,
            self.size.1 as f64 * 0.5 - d.dot(self.axes[1]) * self.scale,
            d.dot(self.axes[2]) * self.scale,
        )
    }

    /// A world normal in camera axes (z towards the viewer).
    pub fn normal(&self, n: DVec3) -> DVec3 {
        DVec3::new(
            n.dot(self.axes[0]),
            n.dot(self.axes[1]),
            n.dot(self.axes[2]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_views_are_right_handed() {
        for name in [
            "iso", "top", "bottom", "front", "back", "left", "right", "1,2,3",
        ] {
            let v: View = name.parse().unwrap();
            let [r, u, t] = v.axes();
            assert!((r.cross(u) - t).length() < 1e-12, "{name}");
            assert!((r.length() - 1.0).abs() < 1e-12 && (u.length() - 1.0).abs() < 1e-12);
            assert_eq!(v.to_string().parse::<View>().unwrap().axes(), v.axes());
        }
        // from above, straight down: up falls back to +Y
        let [_, u, _] = View::From(DVec3::new(0.0, 0.0, 2.0)).axes();
        assert!((u - DVec3::Y).length() < 1e-12);
        // iso shows the front (-Y), right (+X) and top (+Z) sides
        let [_, _, t] = View::Iso.axes();
        assert!(t.x > 0.0 && t.y < 0.0 && t.z > 0.0);
    }

    #[test]
    fn bad_views_are_refused() {
        assert!("diagonal".parse::<View>().unwrap_err().contains("iso, top"));
        assert!("0,0,0".parse::<View>().is_err());
        assert!("1,2".parse::<View>().is_err());
        assert!("nan,1,1".parse::<View>().is_err());
    }

    #[test]
    fn fit_centres_and_keeps_the_margin() {
        let pts = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(10.0, 0.0, 5.0)];
        let c = Camera::fit(View::Front, (200, 100), pts);
        // front: x right, z up; 10 x 5 fits the height: (100 - 12) / 5
        assert!((c.scale - 88.0 / 5.0).abs() < 1e-12);
        let a = c.project(pts[0]);
        let b = c.project(pts[1]);
        assert!((a.y - 94.0).abs() < 1e-9 && (b.y - 6.0).abs() < 1e-9);
        assert!(((a.x + b.x) * 0.5 - 100.0).abs() < 1e-9);
        // a lone point sits at the centre
        let c = Camera::fit(View::Iso, (64, 64), [DVec3::ONE]);
        let p = c.project(DVec3::ONE);
        assert!((p.x - 32.0).abs() < 1e-12 && (p.y - 32.0).abs() < 1e-12);
    }
}
