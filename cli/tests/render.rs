//! `knotwork render`: every example becomes a picture of the asked size with the model
//! in it; silhouettes fall where the geometry says; curves draw as SVG; bad requests
//! exit 2 and leave no file.

mod common;

use common::knotwork;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    common::scratch(&format!("render-{name}"))
}

const NAMES: [&str; 8] = [
    "bracket", "teapot", "revolved", "ruled", "loft", "pipe", "drilled", "csg",
];

/// A decoded PNG: width, height and RGB rows.
struct Picture {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Picture {
    fn read(path: &Path) -> Picture {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut rgb).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        rgb.truncate(info.buffer_size());
        Picture {
            width: info.width,
            height: info.height,
            rgb,
        }
    }

    fn is_background(&self, x: u32, y: u32) -> bool {
        let i = ((y * self.width + x) * 3) as usize;
        self.rgb[i..i + 3] == [255, 255, 255]
    }

    fn covered(&self) -> usize {
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .filter(|&(x, y)| !self.is_background(x, y))
            .count()
    }

    /// The smallest box of pixels that holds every non-background pixel.
    fn extent(&self) -> (u32, u32, u32, u32) {
        let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
        for y in 0..self.height {
            for x in 0..self.width {
                if !self.is_background(x, y) {
                    (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
                }
            }
        }
        (x0, y0, x1, y1)
    }
}

fn render(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["render"];
    all.extend_from_slice(args);
    all.push("--json");
    let (code, out, err) = knotwork(&all);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn every_example_renders_with_the_model_in_the_picture() {
    let d = scratch("examples");
    for name in NAMES {
        let out = d.join(format!("{name}.png"));
        let r = render(&[
            "--example",
            name,
            "-o",
            out.to_str().unwrap(),
            "--size",
            "160x120",
            "--edges",
            "--control",
        ]);
        assert!(r["triangles"].as_u64().unwrap() > 0, "{name}");
        let p = Picture::read(&out);
        assert_eq!((p.width, p.height), (160, 120), "{name}");
        // the model fills a good part of the picture but not all of it, and it is
        // fitted: it reaches within a few pixels of the margin on one axis
        let share = p.covered() as f64 / (160.0 * 120.0);
        assert!(share > 0.05 && share < 0.9, "{name}: {share}");
        let (x0, y0, x1, y1) = p.extent();
        let touches = x0 <= 10 || y0 <= 10 || x1 >= 150 || y1 >= 110;
        assert!(touches, "{name}: {:?}", p.extent());
        // the corners stay background
        assert!(p.is_background(0, 0) && p.is_background(159, 119), "{name}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_sphere_from_above_is_a_disc_where_the_camera_puts_it() {
    let d = scratch("sphere");
    let model = d.join("sphere.json");
    std::fs::write(
        &model,
        r#"{"type":"model","version":1,"units":"mm","tolerance":1e-7,
 "features":[{"type":"sphere_solid","frame":{"origin":[5,-3,2],"z":[0,0,1],"x":[1,0,0]},"radius":4}]}"#,
    )
    .unwrap();
    let out = d.join("sphere.png");
    let r = render(&[
        model.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--view",
        "top",
        "--size",
        "200x200",
    ]);
    assert_eq!(r["view"], "top");
    let p = Picture::read(&out);
    // the margin is 6% of the picture: the disc's radius is 88 pixels about the centre
    let radius = 88.0;
    for y in 0..200 {
        for x in 0..200 {
            let r = ((x as f64 + 0.5 - 100.0).powi(2) + (y as f64 + 0.5 - 100.0).powi(2)).sqrt();
            if r < radius - 1.5 {
                assert!(!p.is_background(x, y), "({x}, {y}) at {r}");
            } else if r > radius + 1.5 {
                assert!(p.is_background(x, y), "({x}, {y}) at {r}");
            }
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_implicit_scene_renders_as_its_field_meshed() {
    let d = scratch("implicit");
    let scene = d.join("blobs.json");
    // two blobs side by side along x: from the front, wider than tall
    std::fs::write(
        &scene,
        r#"{"type": "implicit", "version": 1,
 "bounds": {"min": [-2, -2, -2], "max": [3, 2, 2]},
 "shape": {"type": "blobby", "iso": 0.5, "blobs": [
   {"centre": [0, 0, 0], "falloff": {"type": "blinn", "a": 1, "b": 1}},
   {"centre": [1.2, 0, 0], "falloff": {"type": "wyvill", "radius": 1.2}}]}}"#,
    )
    .unwrap();
    let out = d.join("blobs.png");
    let r = render(&[
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--view",
        "front",
        "--size",
        "300x200",
    ]);
    assert!(r["triangles"].as_u64().unwrap() > 100);
    let p = Picture::read(&out);
    let (x0, y0, x1, y1) = p.extent();
    assert!(x1 - x0 > y1 - y0, "{:?}", p.extent());
    assert!(!p.is_background(150, 100));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn views_put_a_box_sides_where_they_belong() {
    let d = scratch("box");
    let model = d.join("box.json");
    std::fs::write(
        &model,
        r#"{"type":"model","version":1,"units":"mm","tolerance":1e-7,
 "features":[{"type":"box","min":[0,0,0],"max":[40,10,20]}]}"#,
    )
    .unwrap();
    let out = d.join("box.png");
    let o = out.to_str().unwrap();
    // (view, width over height of the box's picture)
    for (view, aspect) in [("front", 2.0), ("top", 4.0), ("right", 0.5)] {
        render(&[
            model.to_str().unwrap(),
            "-o",
            o,
            "--view",
            view,
            "--size",
            "400x300",
        ]);
        let p = Picture::read(&out);
        let (x0, y0, x1, y1) = p.extent();
        let seen = (x1 - x0 + 1) as f64 / (y1 - y0 + 1) as f64;
        assert!(
            (seen - aspect).abs() < 0.03 * aspect,
            "{view}: {seen} {:?}",
            p.extent()
        );
    }
    // iso sees three sides, each one flat shade: the top brightest
    render(&[model.to_str().unwrap(), "-o", o, "--size", "400x300"]);
    let p = Picture::read(&out);
    let mut shades: Vec<[u8; 3]> = p
        .rgb
        .chunks(3)
        .map(|c| [c[0], c[1], c[2]])
        .filter(|c| *c != [255, 255, 255])
        .collect();
    shades.sort_unstable();
    let mut counts: Vec<(usize, [u8; 3])> = Vec::new();
    for s in shades {
        match counts.last_mut() {
            Some((n, c)) if *c == s => *n += 1,
            _ => counts.push((1, s)),
        }
    }
    counts.sort_unstable_by(|a, b| b.cmp(a));
    // three shades cover nearly all of the box (the rest are antialiased borders)
    let covered: usize = counts.iter().map(|c| c.0).sum();
    let three: usize = counts.iter().take(3).map(|c| c.0).sum();
    assert!(three as f64 > 0.9 * covered as f64, "{:?}", &counts[..4]);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_curve_draws_as_svg_and_png_seen_from_above() {
    let d = scratch("curve");
    let curve = concat!(env!("CARGO_MANIFEST_DIR"), "/src/defaults/curve.json");
    let svg = d.join("circle.svg");
    let r = render(&[curve, "-o", svg.to_str().unwrap(), "--control"]);
    assert_eq!(r["view"], "top");
    assert!(r["curve_points"].as_u64().unwrap() > 50);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{text}");
    assert_eq!(text.matches("<polyline").count(), 2);
    let png = d.join("circle.png");
    render(&[curve, "-o", png.to_str().unwrap(), "--size", "200x200"]);
    let p = Picture::read(&png);
    // a circle's ring: its centre is empty, its top point inked
    assert!(p.is_background(100, 100));
    assert!(!p.is_background(100, 12) || !p.is_background(100, 11));
    // a feature that builds a curve draws too, and a helix is not flat: seen from iso
    let helix = d.join("helix.json");
    std::fs::write(
        &helix,
        r#"{"type": "parametric_curve", "tolerance": 1e-6,
 "curve": {"kind": "helix", "radius": 2, "pitch": 1, "turns": 3}}"#,
    )
    .unwrap();
    let out = d.join("helix.png");
    let r = render(&[helix.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(r["view"], "iso");
    assert!(r["curve_points"].as_u64().unwrap() > 100);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_requests_exit_2_and_write_nothing() {
    let d = scratch("bad");
    let out = d.join("x.png");
    let o = out.to_str().unwrap();
    let svg = d.join("x.svg");
    let cases: [(&[&str], &str); 6] = [
        (&["render", "-o", o, "--size", "0x10"], "--size"),
        (&["render", "-o", o, "--size", "big"], "--size"),
        (&["render", "-o", o, "--view", "sideways"], "iso, top"),
        (&["render", "-o", o, "--tolerance", "-1"], "--tolerance"),
        (&["render", "-o", svg.to_str().unwrap()], "SVG"),
        (
            &["render", "-o", &d.join("x.jpg").display().to_string()],
            ".png",
        ),
    ];
    for (args, says) in cases {
        let (code, _, err) = knotwork(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(says),
            "{args:?}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0);
    std::fs::remove_dir_all(&d).unwrap();
}
