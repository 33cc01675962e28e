//! A scene's lines and markers as an SVG drawing (for curves: the surface's triangles
//! are not drawn).

use super::camera::Camera;
use super::scene::{Scene, Style};
use std::fmt::Write;

/// A style's SVG stroke: colour, width in pixels and dash pattern.
fn stroke(style: Style) -> (&'static str, f64, Option<&'static str>) {
    match style {
        Style::Feature => ("#1a1f29", 1.3, None),
        Style::Smooth => ("#5c6b80", 0.8, None),
        Style::Control => ("#db5719", 1.0, Some("4 3")),
        Style::Curve => ("#14388a", 2.0, None),
    }
}

/// Side of a control point's square, in pixels.
const MARKER: f64 = 4.0;

/// The SVG drawing of `scene`'s lines and markers through `camera`.
pub fn svg(scene: &Scene, camera: &Camera) -> String {
    let (w, h) = camera.size;
    let mut out = String::new();
    // writing to a String cannot fail
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">"
    );
    let _ = writeln!(
        out,
        "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>"
    );
    for line in &scene.lines {
        let (color, width, dash) = stroke(line.style);
        let mut points = String::new();
        for &p in &line.points {
            let q = camera.project(p);
            let _ = write!(points, "{:.2},{:.2} ", q.x, q.y);
        }
        let dash = dash
            .map(|d| format!(" stroke-dasharray=\"{d}\""))
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"{width}\" stroke-linejoin=\"round\" stroke-linecap=\"round\"{dash}/>",
            points.trim_end()
        );
    }
    for &(p, style) in &scene.markers {
        let (color, _, _) = stroke(style);
        let q = camera.project(p);
        let _ = writeln!(
            out,
            "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{MARKER}\" height=\"{MARKER}\" fill=\"{color}\"/>",
            q.x - MARKER * 0.5,
            q.y - MARKER * 0.5
        );
    }
    out.push_str("</svg>\n");
    out
}
