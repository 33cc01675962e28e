//! Mesh export: binary STL, OBJ, binary PLY and glTF binary (`.glb`), chosen by the file
//! extension and written atomically.
//!
//! - STL: one facet per triangle with its geometric normal (STL has no shared vertices).
//! - OBJ: the shared positions once each (`v`, full f64 precision), the exact surface
//!   normal per face corner (`vn`), faces `f v//vn`: watertight and exactly shaded.
//! - PLY: the shared positions once each, per vertex the average of the normals of the
//!   faces meeting there, triangles as index lists: watertight.
//! - glb: one primitive whose vertices are per group (per B-rep face: a vertex on an edge
//!   between two faces appears once per face, with that face's normal), for rendering
//!   sharp edges.
//!
//! Any mesh exports, a B-rep face mesh or an implicit surface's.

use crate::atomic::write_atomic;
use crate::IoError;
use knotwork::math::DVec3;
use knotwork::mesh::{Group, Mesh};
use std::fmt::Write as _;
use std::path::Path;

/// A mesh file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Binary STL.
    Stl,
    /// Wavefront OBJ with normals.
    Obj,
    /// Binary little-endian PLY with normals.
    Ply,
    /// Binary glTF 2.0.
    Glb,
}

impl MeshFormat {
    /// The extensions that name a format.
    pub const EXTENSIONS: [&'static str; 4] = ["stl", "obj", "ply", "glb"];

    /// The format a file's extension names.
    pub fn from_path(path: &Path) -> Option<Self> {
        Self::from_extension(path.extension()?.to_str()?)
    }

    /// The format an extension names (`stl`, `obj`, `ply`, `glb`, any case).
    pub fn from_extension(ext: &str) -> Option<Self> {
        match ext.to_ascii_lowercase().as_str() {
            "stl" => Some(MeshFormat::Stl),
            "obj" => Some(MeshFormat::Obj),
            "ply" => Some(MeshFormat::Ply),
            "glb" => Some(MeshFormat::Glb),
            _ => None,
        }
    }
}

/// Writes `mesh` to `path` in the format its extension names, atomically.
pub fn write_mesh<G: Group>(path: &Path, mesh: &Mesh<G>) -> Result<(), IoError> {
    let format = MeshFormat::from_path(path).ok_or_else(|| IoError::Shape {
        path: path.display().to_string(),
        field: "extension".into(),
        message: "a mesh file must end in .stl, .obj, .ply or .glb".into(),
    })?;
    write_atomic(path, &encode(mesh, format))
}

/// The bytes of `mesh` in `format`.
///
/// ```
/// use knotwork_io::mesh::{encode, MeshFormat};
/// use knotwork::math::{DVec3, Tolerance};
/// use knotwork::tessellate::{mesh_solid, MeshOptions};
/// use knotwork::topology::{primitives, Model};
/// let mut m = Model::new(Tolerance::new(1e-7)?);
/// let cube = primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE)?;
/// let mesh = mesh_solid(&m, cube, &MeshOptions::new(0.01, 0.5)?)?;
/// let stl = encode(&mesh, MeshFormat::Stl);
/// // binary STL: an 80-byte header, the triangle count, 50 bytes per triangle
/// assert_eq!(u32::from_le_bytes(stl[80..84].try_into()?), 12);
/// assert_eq!(stl.len(), 84 + 12 * 50);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn encode<G: Group>(mesh: &Mesh<G>, format: MeshFormat) -> Vec<u8> {
    match format {
        MeshFormat::Stl => stl(mesh),
        MeshFormat::Obj => obj(mesh).into_bytes(),
        MeshFormat::Ply => ply(mesh),
        MeshFormat::Glb => glb(mesh),
    }
}

fn push_f32(out: &mut Vec<u8>, v: DVec3) {
    for c in v.to_array() {
        out.extend_from_slice(&(c as f32).to_le_bytes());
    }
}

fn stl<G: Group>(mesh: &Mesh<G>) -> Vec<u8> {
    let n = mesh.triangle_count();
    let mut out = Vec::with_capacity(84 + 50 * n);
    let mut header = [0u8; 80];
    let title = b"knotwork binary STL";
    header[..title.len()].copy_from_slice(title);
    out.extend_from_slice(&header);
    out.extend_from_slice(&(n as u32).to_le_bytes());
    for t in mesh.triangles() {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        push_f32(&mut out, (b - a).cross(c - a).normalize_or_zero());
        for p in [a, b, c] {
            push_f32(&mut out, p);
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    out
}

fn obj<G: Group>(mesh: &Mesh<G>) -> String {
    let mut s = String::new();
    s.push_str("# knotwork mesh\n");
    for p in &mesh.positions {
        // Debug formatting of f64 is the shortest text that reads back exactly
        let _ = writeln!(s, "v {:?} {:?} {:?}", p.x, p.y, p.z);
    }
    let mut base = 1usize;
    for f in &mesh.groups {
        for n in f.normals() {
            let _ = writeln!(s, "vn {:?} {:?} {:?}", n.x, n.y, n.z);
        }
        let _ = writeln!(s, "g {}", f.name());
        for t in f.triangles() {
            s.push('f');
            for &i in t {
                let _ = write!(
                    s,
                    " {}//{}",
                    f.vertices()[i as usize] + 1,
                    base + i as usize
                );
            }
            s.push('\n');
        }
        base += f.normals().len();
    }
    s
}

fn ply<G: Group>(mesh: &Mesh<G>) -> Vec<u8> {
    let mut normals = vec![DVec3::ZERO; mesh.positions.len()];
    for f in &mesh.groups {
        for (k, &g) in f.vertices().iter().enumerate() {
            normals[g as usize] += f.normals()[k];
        }
    }
    let n = mesh.triangle_count();
    let mut out = format!(
        "ply\nformat binary_little_endian 1.0\ncomment knotwork mesh\nelement vertex {}\n\
         property double x\nproperty double y\nproperty double z\n\
         property float nx\nproperty float ny\nproperty float nz\n\
         element face {n}\nproperty list uchar uint vertex_indices\nend_header\n",
        mesh.positions.len()
    )
    .into_bytes();
    for (p, nrm) in mesh.positions.iter().zip(&normals) {
        for c in p.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
        push_f32(&mut out, nrm.normalize_or_zero());
    }
    for t in mesh.triangles() {
        out.push(3);
        for i in t {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    out
}

fn glb<G: Group>(mesh: &Mesh<G>) -> Vec<u8> {
    let mut positions: Vec<u8> = Vec::new();
    let mut normals: Vec<u8> = Vec::new();
    let mut indices: Vec<u8> = Vec::new();
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    let mut count = 0u32;
    let mut index_count = 0usize;
    for f in &mesh.groups {
        let base = count;
        for (k, &g) in f.vertices().iter().enumerate() {
            let p = mesh.positions[g as usize];
            let q = p.as_vec3().as_dvec3();
            lo = lo.min(q);
            hi = hi.max(q);
            push_f32(&mut positions, p);
            push_f32(&mut normals, f.normals()[k]);
            count += 1;
        }
        for t in f.triangles() {
            for &i in t {
                indices.extend_from_slice(&(base + i).to_le_bytes());
                index_count += 1;
            }
        }
    }
    if count == 0 {
        lo = DVec3::ZERO;
        hi = DVec3::ZERO;
    }
    let (np, nn, ni) = (positions.len(), normals.len(), indices.len());
    let mut bin = positions;
    bin.extend_from_slice(&normals);
    bin.extend_from_slice(&indices);
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let json = format!(
        concat!(
            "{{\"asset\":{{\"version\":\"2.0\",\"generator\":\"knotwork\"}},",
            "\"scene\":0,\"scenes\":[{{\"nodes\":[0]}}],\"nodes\":[{{\"mesh\":0}}],",
            "\"meshes\":[{{\"primitives\":[{{\"attributes\":{{\"POSITION\":0,\"NORMAL\":1}},\"indices\":2,\"mode\":4}}]}}],",
            "\"buffers\":[{{\"byteLength\":{bl}}}],",
            "\"bufferViews\":[{{\"buffer\":0,\"byteOffset\":0,\"byteLength\":{np},\"target\":34962}},",
            "{{\"buffer\":0,\"byteOffset\":{np},\"byteLength\":{nn},\"target\":34962}},",
            "{{\"buffer\":0,\"byteOffset\":{oi},\"byteLength\":{ni},\"target\":34963}}],",
            "\"accessors\":[{{\"bufferView\":0,\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\",",
            "\"min\":[{lx},{ly},{lz}],\"max\":[{hx},{hy},{hz}]}},",
            "{{\"bufferView\":1,\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\"}},",
            "{{\"bufferView\":2,\"componentType\":5125,\"count\":{ic},\"type\":\"SCALAR\"}}]}}"
        ),
        bl = bin.len(),
        np = np,
        nn = nn,
        oi = np + nn,
        ni = ni,
        count = count,
        ic = index_count,
        lx = lo.x as f32,
        ly = lo.y as f32,
        lz = lo.z as f32,
        hx = hi.x as f32,
        hy = hi.y as f32,
        hz = hi.z as f32,
    );
    let mut json = json.into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
