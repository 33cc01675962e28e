//! The rasterizer: triangles into a supersampled depth and colour buffer, each sample
//! shaded by two lights, then lines stamped over it where they are not behind the
//! surface, then averaged down to pixels.

use super::camera::Camera;
use super::scene::{Scene, Style};
use super::Image;
use glam::DVec3;

/// The surface's colour (linear 0..1).
const SURFACE: DVec3 = DVec3::new(0.56, 0.66, 0.78);
/// Ambient share of the surface colour.
const AMBIENT: f64 = 0.32;
/// The key light, upper left and in front (camera axes), and its strength.
const KEY: (DVec3, f64) = (DVec3::new(-0.45, 0.55, 0.70), 0.62);
/// The fill light, right and a little below, and its strength.
const FILL: (DVec3, f64) = (DVec3::new(0.60, -0.20, 0.75), 0.22);
/// The key light's highlight: strength and Phong exponent.
const SPECULAR: (f64, i32) = (0.22, 48);
/// Cosine of the largest angle between a triangle's corner normals for which its
/// corner colours are interpolated instead of shading each sample (2 degrees).
const GOURAUD_COS: f64 = 0.999_390_827;
/// Brightest a shaded sample gets, so that no surface sample is background white.
const BRIGHTEST: f64 = 0.97;
/// Share of the scene's depth range by which a line may lie behind the surface and still
/// show (it lies on the surface, which the samples only approximate).
const LINE_DEPTH_SHARE: f64 = 2e-3;
/// Samples of depth by which a line may lie behind the surface and still show.
const LINE_DEPTH_SAMPLES: f64 = 2.0;
/// Opacity of the hidden parts of a control net (they show through the surface).
const HIDDEN_CONTROL: f64 = 0.35;

/// A line style's colour, width in pixels, and whether its hidden parts show faintly.
fn ink(style: Style) -> (DVec3, f64, bool) {
    match style {
        Style::Feature => (DVec3::new(0.10, 0.12, 0.16), 1.3, false),
        Style::Smooth => (DVec3::new(0.36, 0.42, 0.50), 0.8, false),
        Style::Control => (DVec3::new(0.86, 0.34, 0.10), 1.0, true),
        Style::Curve => (DVec3::new(0.08, 0.22, 0.52), 2.0, false),
    }
}

/// Side of a control point's square, in pixels.
const MARKER: f64 = 4.0;

/// Samples per pixel side for a picture of `pixels` pixels: fewer for large pictures,
/// to bound memory.
pub(crate) fn samples_per_side(pixels: u64) -> usize {
    match pixels {
        0..=4_000_000 => 3,
        4_000_001..=16_000_000 => 2,
        _ => 1,
    }
}

struct Buffers {
    width: usize,
    height: usize,
    /// Samples per pixel side.
    s: usize,
    depth: Vec<f32>,
    color: Vec<[f32; 3]>,
    /// The last line that painted each sample, so a line's own overlaps blend once.
    stamp: Vec<u32>,
}

impl Buffers {
    fn sample_width(&self) -> usize {
        self.width * self.s
    }
    fn sample_height(&self) -> usize {
        self.height * self.s
    }
}

/// The picture of `scene` through `camera`.
pub(crate) fn rasterize(scene: &Scene, camera: &Camera) -> Image {
    let (width, height) = (camera.size.0 as usize, camera.size.1 as usize);
    let s = samples_per_side(width as u64 * height as u64);
    let n = width * height * s * s;
    let mut b = Buffers {
        width,
        height,
        s,
        depth: vec![f32::NEG_INFINITY; n],
        color: vec![[1.0; 3]; n],
        stamp: vec![u32::MAX; n],
    };
    let sf = s as f64;
    let to_samples = |p: DVec3| camera.project(p) * sf;
    let lights = Lights::new();
    // each vertex in sample coordinates and camera axes once: triangles share them
    let corners: Vec<(DVec3, DVec3)> = scene
        .vertices
        .iter()
        .map(|&(p, n)| (to_samples(p), camera.normal(n)))
        .collect();
    let (mut z_lo, mut z_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(q, _) in &corners {
        z_lo = z_lo.min(q.z);
        z_hi = z_hi.max(q.z);
    }
    for t in &scene.triangles {
        let c = t.map(|v| corners[v as usize]);
        fill_triangle(&mut b, &lights, &c);
    }
    let bias = LINE_DEPTH_SAMPLES + LINE_DEPTH_SHARE * (z_hi - z_lo).max(0.0);
    for (id, line) in scene.lines.iter().enumerate() {
        let (color, width, faint) = ink(line.style);
        let hidden = faint.then_some(HIDDEN_CONTROL);
        let pts: Vec<DVec3> = line.points.iter().map(|&p| to_samples(p)).collect();
        for w in pts.windows(2) {
            stroke(
                &mut b,
                w[0],
                w[1],
                width * sf * 0.5,
                color,
                hidden,
                bias,
                id as u32,
            );
        }
    }
    let marker_id = scene.lines.len() as u32;
    for (k, &(p, style)) in scene.markers.iter().enumerate() {
        let (color, _, faint) = ink(style);
        let hidden = faint.then_some(HIDDEN_CONTROL);
        let q = to_samples(p);
        if let Some(alpha) = opacity(&b, q, hidden, bias) {
            let id = marker_id + k as u32;
            stamp(&mut b, q, MARKER * sf * 0.5, false, color, alpha, id);
        }
    }
    downsample(&b)
}

/// Fills one triangle (sample coordinates, depth; camera-space normals), both windings,
/// shading each sample that comes nearest so far. Each row visits only the samples
/// between the triangle's edges there, so slivers cost their area, not their box.
fn fill_triangle(b: &mut Buffers, lights: &Lights, c: &[(DVec3, DVec3); 3]) {
    let (p0, p1, p2) = (c[0].0, c[1].0, c[2].0);
    let area = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    let (sw, sh) = (b.sample_width() as f64, b.sample_height() as f64);
    let y0 = p0.y.min(p1.y).min(p2.y).floor().max(0.0);
    let y1 = p0.y.max(p1.y).max(p2.y).ceil().min(sh);
    let bx0 = p0.x.min(p1.x).min(p2.x).floor().max(0.0);
    let bx1 = p0.x.max(p1.x).max(p2.x).ceil().min(sw);
    if bx0 >= bx1 || y0 >= y1 {
        return;
    }
    let inv = 1.0 / area;
    // each barycentric weight is linear in x along a row: slope and value at x = 0
    let slopes = [
        (p1.y - p2.y) * inv,
        (p2.y - p0.y) * inv,
        (p0.y - p1.y) * inv,
    ];
    let row = b.sample_width();
    // where the corners' normals nearly agree, the corners' colours interpolate to
    // what each sample's own normal would give
    let (n0, n1, n2) = (c[0].1, c[1].1, c[2].1);
    let gouraud = n0.dot(n1).min(n1.dot(n2)).min(n2.dot(n0)) >= GOURAUD_COS;
    let corner = [lights.lit(n0), lights.lit(n1), lights.lit(n2)];
    for y in y0 as usize..y1 as usize {
        let py = y as f64 + 0.5;
        let weights = |px: f64| {
            let w0 = ((p1.x - px) * (p2.y - py) - (p2.x - px) * (p1.y - py)) * inv;
            let w1 = ((p2.x - px) * (p0.y - py) - (p0.x - px) * (p2.y - py)) * inv;
            [w0, w1, 1.0 - w0 - w1]
        };
        let at0 = weights(0.0);
        let (mut lo, mut hi) = (bx0, bx1);
        for k in 0..3 {
            if slopes[k] > 0.0 {
                lo = lo.max((-at0[k] / slopes[k] - 0.5).floor());
            } else if slopes[k] < 0.0 {
                hi = hi.min((-at0[k] / slopes[k] - 0.5).ceil() + 1.0);
            } else if at0[k] < 0.0 {
                hi = lo;
            }
        }
        if lo >= hi {
            continue;
        }
        for x in lo as usize..hi as usize {
            let w = weights(x as f64 + 0.5);
            if w[0] < 0.0 || w[1] < 0.0 || w[2] < 0.0 {
                continue;
            }
            let z = w[0] * p0.z + w[1] * p1.z + w[2] * p2.z;
            let i = y * row + x;
            if (z as f32) > b.depth[i] {
                b.depth[i] = z as f32;
                let c = if gouraud {
                    corner[0] * w[0] + corner[1] * w[1] + corner[2] * w[2]
                } else {
                    lights.lit(n0 * w[0] + n1 * w[1] + n2 * w[2])
                };
                b.color[i] = [c.x as f32, c.y as f32, c.z as f32];
            }
        }
    }
}

/// The lights' unit directions in camera axes, and the key light's half vector.
struct Lights {
    key: DVec3,
    fill: DVec3,
    half: DVec3,
}

impl Lights {
    fn new() -> Lights {
        let key = KEY.0.normalize();
        Lights {
            key,
            fill: FILL.0.normalize(),
            half: (key + DVec3::Z).normalize(),
        }
    }

    /// The colour of a surface sample of camera-space normal `n`, lit from both sides.
    fn lit(&self, n: DVec3) -> DVec3 {
        let n = n.normalize_or_zero();
        let n = if n.z < 0.0 { -n } else { n };
        let diffuse =
            AMBIENT + KEY.1 * n.dot(self.key).max(0.0) + FILL.1 * n.dot(self.fill).max(0.0);
        let highlight = SPECULAR.0 * n.dot(self.half).max(0.0).powi(SPECULAR.1);
        (SURFACE * diffuse + DVec3::splat(highlight)).min(DVec3::splat(BRIGHTEST))
    }
}

/// Paints sample `i` with `color` at `alpha`, once per line `id`.
fn paint(b: &mut Buffers, i: usize, color: DVec3, alpha: f64, id: u32) {
    if b.stamp[i] == id {
        return;
    }
    b.stamp[i] = id;
    let c = &mut b.color[i];
    let a = alpha as f32;
    c[0] += (color.x as f32 - c[0]) * a;
    c[1] += (color.y as f32 - c[1]) * a;
    c[2] += (color.z as f32 - c[2]) * a;
}

/// The opacity of ink at sample point `p` (sample coordinates and depth): 1 in front of
/// the surface, `hidden` behind it (None: not drawn), and None off the picture.
fn opacity(b: &Buffers, p: DVec3, hidden: Option<f64>, bias: f64) -> Option<f64> {
    let (x, y) = (p.x.floor(), p.y.floor());
    if x < 0.0 || y < 0.0 || x >= b.sample_width() as f64 || y >= b.sample_height() as f64 {
        return None;
    }
    let surface = b.depth[y as usize * b.sample_width() + x as usize] as f64;
    if p.z + bias >= surface {
        Some(1.0)
    } else {
        hidden
    }
}

/// A segment of half-width `r` samples, its visibility tested along its centre line.
fn stroke(
    b: &mut Buffers,
    p: DVec3,
    q: DVec3,
    r: f64,
    color: DVec3,
    hidden: Option<f64>,
    bias: f64,
    id: u32,
) {
    let len = (q - p).truncate().length();
    if !len.is_finite() {
        return;
    }
    let steps = (len * 2.0).ceil().max(1.0) as usize;
    for k in 0..=steps {
        let c = p.lerp(q, k as f64 / steps as f64);
        if let Some(alpha) = opacity(b, c, hidden, bias) {
            stamp(b, c, r, true, color, alpha, id);
        }
    }
}

/// Paints the samples within `r` of `c`: in a disc if `round`, else in a square.
fn stamp(b: &mut Buffers, c: DVec3, r: f64, round: bool, color: DVec3, alpha: f64, id: u32) {
    let r = r.max(0.5);
    let (sw, sh) = (b.sample_width() as f64, b.sample_height() as f64);
    let x0 = (c.x - r).floor().max(0.0) as usize;
    let x1 = (c.x + r).ceil().min(sw) as usize;
    let y0 = (c.y - r).floor().max(0.0) as usize;
    let y1 = (c.y + r).ceil().min(sh) as usize;
    for y in y0..y1 {
        for x in x0..x1 {
            let dx = x as f64 + 0.5 - c.x;
            let dy = y as f64 + 0.5 - c.y;
            let inside = if round {
                dx * dx + dy * dy <= r * r
            } else {
                dx.abs() <= r && dy.abs() <= r
            };
            if inside {
                let i = y * b.sample_width() + x;
                paint(b, i, color, alpha, id);
            }
        }
    }
}

/// Each pixel the mean of its samples, as 8-bit RGB.
fn downsample(b: &Buffers) -> Image {
    let mut rgb = Vec::with_capacity(b.width * b.height * 3);
    let row = b.sample_width();
    let norm = 1.0 / (b.s * b.s) as f32;
    for y in 0..b.height {
        for x in 0..b.width {
            let mut sum = [0.0f32; 3];
            for sy in 0..b.s {
                for sx in 0..b.s {
                    let c = b.color[(y * b.s + sy) * row + x * b.s + sx];
                    sum[0] += c[0];
                    sum[1] += c[1];
                    sum[2] += c[2];
                }
            }
            for v in sum {
                rgb.push((v * norm * 255.0).round().clamp(0.0, 255.0) as u8);
            }
        }
    }
    Image {
        width: b.width as u32,
        height: b.height as u32,
        rgb,
    }
}
