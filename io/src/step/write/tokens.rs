//! Part 21 tokens: REALs in their shortest round-tripping form, strings escaped, entity
//! instances numbered as they are written, points, directions and placements.

use super::*;

/// The scratch buffer [`push_real`] formats into.
pub type RealBuffer = zmij::Buffer;

/// Appends `x` as a Part 21 REAL: the shortest digits that read back to the same f64,
/// with the '.' the grammar requires (`1.`, `0.5`, `1.E-07`).
pub fn push_real(out: &mut String, buf: &mut RealBuffer, x: f64) {
    // the model is validated finite; a non-finite value would be a kernel bug, and
    // writing 0. keeps the file parseable rather than silently corrupt: refuse instead
    let s = buf.format_finite(if x.is_finite() { x } else { 0.0 });
    match s.find('e') {
        Some(k) => {
            let (m, e) = (&s[..k], &s[k + 1..]);
            out.push_str(m);
            if !m.contains('.') {
                out.push('.');
            }
            out.push('E');
            out.push_str(e);
        }
        None => match s.strip_suffix(".0") {
            Some(int) => {
                out.push_str(int);
                out.push('.');
            }
            None => {
                out.push_str(s);
                if !s.contains('.') {
                    out.push('.');
                }
            }
        },
    }
}

/// Appends `s` as a Part 21 string: quotes and backslashes doubled, characters outside
/// printable ASCII as `\X2\` UTF-16 hex.
pub fn push_string(out: &mut String, s: &str) {
    out.push('\'');
    for c in s.chars() {
        match c {
            '\'' => out.push_str("''"),
            '\\' => out.push_str("\\\\"),
            ' '..='~' => out.push(c),
            _ => {
                let mut units = [0u16; 2];
                out.push_str("\\X2\\");
                for u in c.encode_utf16(&mut units) {
                    let _ = write!(out, "{u:04X}");
                }
                out.push_str("\\X0\\");
            }
        }
    }
    out.push('\'');
}

impl<'m> Writer<'m> {
    /// Starts instance `#n=`; the caller writes its body and calls [`Writer::end`].
    pub(super) fn begin(&mut self) -> u64 {
        let id = self.next;
        self.next += 1;
        let _ = write!(self.out, "#{id}=");
        id
    }

    pub(super) fn end(&mut self) {
        self.out.push_str(";\n");
    }

    /// A whole instance from a body string.
    pub(super) fn entity(&mut self, body: &str) -> u64 {
        let id = self.begin();
        self.out.push_str(body);
        self.end();
        id
    }

    pub(super) fn real(&mut self, x: f64) {
        push_real(&mut self.out, &mut self.real_buf, x);
    }

    pub(super) fn reals(&mut self, xs: impl IntoIterator<Item = f64>) {
        self.out.push('(');
        for (k, x) in xs.into_iter().enumerate() {
            if k > 0 {
                self.out.push(',');
            }
            self.real(x);
        }
        self.out.push(')');
    }

    pub(super) fn refs(&mut self, ids: &[u64]) {
        self.out.push('(');
        for (k, id) in ids.iter().enumerate() {
            if k > 0 {
                self.out.push(',');
            }
            let _ = write!(self.out, "#{id}");
        }
        self.out.push(')');
    }

    pub(super) fn ints(&mut self, xs: &[usize]) {
        self.out.push('(');
        for (k, x) in xs.iter().enumerate() {
            if k > 0 {
                self.out.push(',');
            }
            let _ = write!(self.out, "{x}");
        }
        self.out.push(')');
    }

    pub(super) fn point3(&mut self, p: DVec3) -> u64 {
        let id = self.begin();
        self.out.push_str("CARTESIAN_POINT('',");
        self.reals([p.x, p.y, p.z]);
        self.out.push(')');
        self.end();
        id
    }

    pub(super) fn point2(&mut self, p: DVec2) -> u64 {
        let id = self.begin();
        self.out.push_str("CARTESIAN_POINT('',");
        self.reals([p.x, p.y]);
        self.out.push(')');
        self.end();
        id
    }

    pub(super) fn direction3(&mut self, d: DVec3) -> u64 {
        let id = self.begin();
        self.out.push_str("DIRECTION('',");
        self.reals([d.x, d.y, d.z]);
        self.out.push(')');
        self.end();
        id
    }

    pub(super) fn direction2(&mut self, d: DVec2) -> u64 {
        let id = self.begin();
        self.out.push_str("DIRECTION('',");
        self.reals([d.x, d.y]);
        self.out.push(')');
        self.end();
        id
    }

    pub(super) fn placement3(&mut self, origin: DVec3, z: DVec3, x: DVec3) -> u64 {
        let (p, dz, dx) = (self.point3(origin), self.direction3(z), self.direction3(x));
        self.entity(&format!("AXIS2_PLACEMENT_3D('',#{p},#{dz},#{dx})"))
    }

    pub(super) fn frame(&mut self, f: &Frame) -> u64 {
        self.placement3(f.origin(), f.z(), f.x())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_have_a_point_and_read_back_exactly() {
        let mut out = String::new();
        let mut buf = zmij_buffer();
        for x in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            100.0,
            1e-7,
            1.5e-300,
            6.02e23,
            std::f64::consts::PI,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ] {
            out.clear();
            push_real(&mut out, &mut buf, x);
            assert!(out.contains('.'), "{out}");
            assert!(!out.contains('e'), "{out}: exponents are written E");
            let body = format!("#1=CARTESIAN_POINT('',({out},0.,0.));");
            let text = format!(
                "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('','',(''),(''),'','','');\nFILE_SCHEMA(('X'));\nENDSEC;\nDATA;\n{body}\nENDSEC;\nEND-ISO-10303-21;\n"
            );
            let x2 = crate::step::part21::parse("r.step", &text).unwrap();
            let p = &x2.instances[0].records[0].1[1];
            let crate::step::part21::Param::List(l) = p else {
                panic!("{p:?}")
            };
            let crate::step::part21::Param::Real(r) = l[0] else {
                panic!("{:?}", l[0])
            };
            assert_eq!(r.to_bits(), x.to_bits(), "{out}");
        }
    }

    fn zmij_buffer() -> RealBuffer {
        RealBuffer::new()
    }
}
