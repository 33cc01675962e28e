//! Bezier patch files (`.bpt`, the format Newell's teapot is kept in): the patch count,
//! then per patch its degrees `du dv` and `(du + 1) (dv + 1)` control points `x y z`, row
//! by row (u major).

use crate::IoError;
use knotwork::geometry::SurfaceGeom;
use knotwork::math::{DVec3, Tolerance};
use knotwork::nurbs::NurbsSurface3;
use knotwork::topology::faces::add_face_on_natural_boundary;
use knotwork::topology::sew::sew;
use knotwork::topology::{Model, SewReport};

/// Patches more than this are refused before anything is allocated for them.
pub const MAX_PATCHES: usize = 1_000_000;

/// Whitespace-separated tokens with the line each is on.
struct Tokens<'a> {
    path: &'a str,
    inner: Box<dyn Iterator<Item = (usize, &'a str)> + 'a>,
    line: usize,
}

impl<'a> Tokens<'a> {
    fn error(&self, line: usize, message: String) -> IoError {
        IoError::Syntax {
            path: self.path.into(),
            line,
            message,
        }
    }

    fn next(&mut self, what: &str) -> Result<(usize, &'a str), IoError> {
        match self.inner.next() {
            Some((line, t)) => {
                self.line = line;
                Ok((line, t))
            }
            None => Err(self.error(self.line, format!("the file ends where {what} should be"))),
        }
    }

    fn count(&mut self, what: &str, max: usize) -> Result<usize, IoError> {
        let (line, t) = self.next(what)?;
        let n: usize = t
            .parse()
            .map_err(|_| self.error(line, format!("{what} `{t}` is not a count")))?;
        if n > max {
            return Err(self.error(line, format!("{what} {n} is above the limit {max}")));
        }
        Ok(n)
    }

    fn number(&mut self) -> Result<(usize, f64), IoError> {
        let (line, t) = self.next("a coordinate")?;
        let x = t
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| self.error(line, format!("`{t}` is not a finite number")))?;
        Ok((line, x))
    }
}

/// The tolerance a patch file's model is sewn within: Bezier patch files give no
/// tolerance, and the teapot's shared patch edges agree to its printed digits.
pub const SEW_TOLERANCE: f64 = 1e-6;

/// A patch file as a model: one face per patch on its natural boundary, sewn within
/// [`SEW_TOLERANCE`] into shells where patch edges meet; also what the sewing did.
pub fn read_bpt_model(path: &str, text: &str) -> Result<(Model, SewReport), IoError> {
    let field = |n: usize| format!("patch {n}");
    let kernel = |field: String, source: knotwork::Error| IoError::Field {
        path: path.into(),
        field,
        source,
    };
    let patches = read_bpt(path, text)?;
    let tolerance = Tolerance::new(SEW_TOLERANCE).map_err(|e| kernel("tolerance".into(), e))?;
    let mut model = Model::new(tolerance);
    let mut faces = Vec::with_capacity(patches.len());
    for (n, p) in patches.into_iter().enumerate() {
        faces.push(
            add_face_on_natural_boundary(&mut model, SurfaceGeom::Nurbs(p))
                .map_err(|e| kernel(field(n), e))?,
        );
    }
    let report = sew(&mut model, &faces, SEW_TOLERANCE).map_err(|e| kernel("patches".into(), e))?;
    Ok((model, report))
}

/// The patches of a `.bpt` text; errors name `path` and the line.
///
/// ```
/// let text = "1\n1 1\n0 0 0\n0 1 0\n1 0 0\n1 1 1\n";
/// let patches = knotwork_io::bpt::read_bpt("quad.bpt", text)?;
/// assert_eq!(patches[0].point(1.0, 1.0)?.z, 1.0);
/// assert!(knotwork_io::bpt::read_bpt("bad.bpt", "1\n1 1\n0 0").is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read_bpt(path: &str, text: &str) -> Result<Vec<NurbsSurface3>, IoError> {
    let mut tokens = Tokens {
        path,
        inner: Box::new(
            text.lines()
                .enumerate()
                .flat_map(|(n, l)| l.split_whitespace().map(move |t| (n + 1, t))),
        ),
        line: 1,
    };
    let patches = tokens.count("the patch count", MAX_PATCHES)?;
    let mut out = Vec::with_capacity(patches.min(4096));
    for p in 0..patches {
        let du = tokens.count("a u degree", knotwork::nurbs::MAX_DEGREE)?;
        let dv = tokens.count("a v degree", knotwork::nurbs::MAX_DEGREE)?;
        let first_line = tokens.line;
        let mut net = Vec::with_capacity(du + 1);
        for _ in 0..=du {
            let mut row = Vec::with_capacity(dv + 1);
            for _ in 0..=dv {
                let (_, x) = tokens.number()?;
                let (_, y) = tokens.number()?;
                let (_, z) = tokens.number()?;
                row.push(DVec3::new(x, y, z));
            }
            net.push(row);
        }
        let patch = NurbsSurface3::bezier_patch(&net, None)
            .map_err(|e| tokens.error(first_line, format!("patch {p}: {e}")))?;
        out.push(patch);
    }
    Ok(out)
}
