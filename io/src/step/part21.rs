//! ISO 10303-21 (STEP Part 21) exchange structure: the clear-text encoding of a file's
//! header and data sections into entity instances, before any meaning is given to them.
//!
//! The parser reads the whole text once, byte by byte, into compact records (one per
//! `#id = ...;` instance) that keep the line they start on, so every later error can name
//! the entity and the line. Accepted: comments `/* */`, simple and complex (multi-part)
//! instances, strings with `''` and the `\X\`, `\X2\`, `\X4\`, `\S\` escapes, enumerations,
//! `$` and `*`, typed parameters such as `LENGTH_MEASURE(1.5)`, binaries, and REALs in every
//! legal form (and the lenient `.5` and `1E3` that some writers emit).

use crate::IoError;

/// One parameter of an entity instance.
#[derive(Debug, Clone, PartialEq)]
pub enum Param {
    /// `#12`
    Ref(u64),
    /// An integer.
    Integer(i64),
    /// A real (always with a '.' in the file).
    Real(f64),
    /// A string, its escapes decoded.
    String(String),
    /// `.NAME.`, without the dots.
    Enum(String),
    /// `"..."` (hexadecimal digits, the first the count of unused bits).
    Binary(String),
    /// `(...)`.
    List(Vec<Param>),
    /// A typed value such as `LENGTH_MEASURE(1.0)`.
    Typed(String, Box<Param>),
    /// `$`: no value.
    Unset,
    /// `*`: the value is derived from other attributes.
    Derived,
}

/// An entity instance: `#id = NAME(...)` or the complex `#id = (A(...) B(...))`, whose
/// partial records come in the file's order (alphabetical, by the standard).
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// Its `#id`.
    pub id: u64,
    /// The line the instance starts on (1-based).
    pub line: usize,
    /// Its records: one for a simple instance, the partial records of a complex one.
    pub records: Vec<(String, Vec<Param>)>,
}

impl Instance {
    /// The record of a simple instance, or the named partial record of a complex one.
    pub fn record(&self, name: &str) -> Option<&[Param]> {
        self.records
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, p)| p.as_slice())
    }

    /// Whether this is a complex (multi-record) instance.
    pub fn is_complex(&self) -> bool {
        self.records.len() > 1
    }
}

/// A parsed exchange structure.
#[derive(Debug, Clone, PartialEq)]
pub struct Exchange {
    /// The header's entities (`FILE_DESCRIPTION`, `FILE_NAME`, `FILE_SCHEMA`, ...).
    pub header: Vec<(String, Vec<Param>)>,
    /// Data instances, sorted by id (ids are unique).
    pub instances: Vec<Instance>,
    /// Departures from Part 21 that were read anyway, as writers make them.
    pub deviations: Vec<Deviation>,
}

/// A kind of departure from Part 21 the parser accepts, how often the file makes it
/// and the line of its first occurrence.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Deviation {
    /// The kind of departure.
    pub what: &'static str,
    /// How often the file makes it.
    pub count: usize,
    /// The line of its first occurrence.
    pub first_line: usize,
}

/// A comma before the `)` that closes a list: the empty parameter it would begin is
/// not there, so the list ends.
pub const TRAILING_COMMA: &str = "a comma before the closing parenthesis of a list";
/// Bytes outside ASCII in a string, which Part 21 spells with escapes: read as UTF-8
/// where they are that, else one ISO 8859-1 character per byte.
pub const RAW_UTF8: &str = "UTF-8 bytes in a string (Part 21 wants \\X2\\ escapes)";
/// Bytes outside ASCII in a string that are not UTF-8: one ISO 8859-1 character per byte.
pub const RAW_LATIN1: &str = "ISO 8859-1 bytes in a string (Part 21 wants \\X\\ or \\S\\ escapes)";

impl Exchange {
    /// The instance `#id`.
    pub fn get(&self, id: u64) -> Option<&Instance> {
        self.instances
            .binary_search_by_key(&id, |i| i.id)
            .ok()
            .map(|k| &self.instances[k])
    }

    /// The schema names of `FILE_SCHEMA`.
    pub fn schemas(&self) -> Vec<String> {
        self.header
            .iter()
            .filter(|(n, _)| n == "FILE_SCHEMA")
            .flat_map(|(_, p)| p.iter())
            .flat_map(|p| match p {
                Param::List(l) => l.clone(),
                other => vec![other.clone()],
            })
            .filter_map(|p| match p {
                Param::String(s) => Some(s),
                _ => None,
            })
            .collect()
    }
}

/// Lists nested deeper than this are refused (a malicious file could exhaust the stack).
pub const MAX_NESTING: usize = 64;

struct Lexer<'a> {
    path: &'a str,
    s: &'a [u8],
    i: usize,
    line: usize,
    deviations: Vec<Deviation>,
}

impl<'a> Lexer<'a> {
    fn deviate(&mut self, what: &'static str) {
        match self.deviations.iter_mut().find(|d| d.what == what) {
            Some(d) => d.count += 1,
            None => self.deviations.push(Deviation {
                what,
                count: 1,
                first_line: self.line,
            }),
        }
    }

    fn error(&self, message: impl Into<String>) -> IoError {
        IoError::Syntax {
            path: self.path.to_string(),
            line: self.line,
            message: message.into(),
        }
    }

    /// Skips whitespace and comments.
    fn skip(&mut self) -> Result<(), IoError> {
        loop {
            match self.s.get(self.i) {
                Some(b'\n') => {
                    self.line += 1;
                    self.i += 1;
                }
                Some(c) if c.is_ascii_whitespace() => self.i += 1,
                Some(b'/') if self.s.get(self.i + 1) == Some(&b'*') => {
                    let start = self.line;
                    self.i += 2;
                    loop {
                        match self.s.get(self.i) {
                            None => {
                                self.line = start;
                                return Err(self.error("a comment is not closed"));
                            }
                            Some(b'*') if self.s.get(self.i + 1) == Some(&b'/') => {
                                self.i += 2;
                                break;
                            }
                            Some(b'\n') => {
                                self.line += 1;
                                self.i += 1;
                            }
                            Some(_) => self.i += 1,
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    fn peek(&mut self) -> Result<Option<u8>, IoError> {
        self.skip()?;
        Ok(self.s.get(self.i).copied())
    }

    fn require(&mut self, c: u8) -> Result<(), IoError> {
        match self.peek()? {
            Some(x) if x == c => {
                self.i += 1;
                Ok(())
            }
            Some(x) => Err(self.error(format!(
                "expected `{}` but found `{}`",
                c as char, x as char
            ))),
            None => Err(self.error(format!("the file ends where `{}` should be", c as char))),
        }
    }

    /// A keyword (entity or section name): letters, digits, `_` and `-`.
    fn keyword(&mut self) -> Result<String, IoError> {
        self.skip()?;
        let start = self.i;
        while let Some(&c) = self.s.get(self.i) {
            if c.is_ascii_alphanumeric() || c == b'_' || c == b'-' {
                self.i += 1;
            } else {
                break;
            }
        }
        if start == self.i {
            return Err(match self.s.get(self.i) {
                Some(&c) => self.error(format!("expected a name but found `{}`", c as char)),
                None => self.error("the file ends where a name should be"),
            });
        }
        Ok(String::from_utf8_lossy(&self.s[start..self.i]).to_ascii_uppercase())
    }

    fn number(&mut self) -> Result<Param, IoError> {
        let start = self.i;
        if matches!(self.s.get(self.i), Some(b'+') | Some(b'-')) {
            self.i += 1;
        }
        let mut real = false;
        while let Some(&c) = self.s.get(self.i) {
            match c {
                b'0'..=b'9' => self.i += 1,
                b'.' => {
                    real = true;
                    self.i += 1;
                }
                b'E' | b'e' => {
                    real = true;
                    self.i += 1;
                    if matches!(self.s.get(self.i), Some(b'+') | Some(b'-')) {
                        self.i += 1;
                    }
                }
                _ => break,
            }
        }
        let text = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
        if real {
            // Rust's parser wants a digit after the point before an exponent ("1.E5")
            let fixed = text.replace(".E", ".0E").replace(".e", ".0e");
            let fixed = if fixed.ends_with('.') {
                format!("{fixed}0")
            } else {
                fixed
            };
            match fixed.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(Param::Real(x)),
                Ok(_) => Err(self.error(format!("`{text}` is out of the range of a REAL"))),
                Err(_) => Err(self.error(format!("`{text}` is not a number"))),
            }
        } else {
            text.parse::<i64>()
                .map(Param::Integer)
                .map_err(|_| self.error(format!("`{text}` is not an INTEGER")))
        }
    }

    /// A string after its opening quote: `''` is a quote; `\X\hh`, `\X2\hhhh...\X0\`,
    /// `\X4\hhhhhhhh...\X0\` and `\S\c` are decoded; `\\` is a backslash.
    fn string(&mut self) -> Result<String, IoError> {
        let start_line = self.line;
        let mut bytes: Vec<u8> = Vec::new();
        let mut out = String::new();
        let mut raw: Option<&'static str> = None;
        let mut flush = |bytes: &mut Vec<u8>, out: &mut String| {
            if bytes.is_ascii() {
                out.push_str(std::str::from_utf8(bytes).unwrap_or_default());
            } else if let Ok(t) = std::str::from_utf8(bytes) {
                out.push_str(t);
                raw = raw.or(Some(RAW_UTF8));
            } else {
                out.extend(bytes.iter().map(|&b| b as char));
                raw = Some(RAW_LATIN1);
            }
            bytes.clear();
        };
        loop {
            let Some(&c) = self.s.get(self.i) else {
                self.line = start_line;
                return Err(self.error("a string is not closed"));
            };
            self.i += 1;
            match c {
                b'\'' => {
                    if self.s.get(self.i) == Some(&b'\'') {
                        bytes.push(b'\'');
                        self.i += 1;
                    } else {
                        flush(&mut bytes, &mut out);
                        if let Some(what) = raw {
                            self.deviate(what);
                        }
                        return Ok(out);
                    }
                }
                b'\n' => {
                    // line breaks inside strings carry no meaning in Part 21
                    self.line += 1;
                }
                b'\r' => {}
                b'\\' => {
                    let rest = &self.s[self.i..];
                    let hex = |b: &[u8]| -> Option<u32> {
                        u32::from_str_radix(std::str::from_utf8(b).ok()?, 16).ok()
                    };
                    if rest.starts_with(b"\\") {
                        bytes.push(b'\\');
                        self.i += 1;
                    } else if rest.starts_with(b"X\\") && rest.len() >= 4 {
                        let v = hex(&rest[2..4]).ok_or_else(|| self.error("bad \\X\\ escape"))?;
                        flush(&mut bytes, &mut out);
                        out.push(char::from_u32(v).unwrap_or('\u{fffd}'));
                        self.i += 4;
                    } else if rest.starts_with(b"X2\\") || rest.starts_with(b"X4\\") {
                        let width = if rest[1] == b'2' { 4 } else { 8 };
                        let mut k = 3;
                        flush(&mut bytes, &mut out);
                        loop {
                            if rest[k..].starts_with(b"\\X0\\") {
                                k += 4;
                                break;
                            }
                            let chunk = rest.get(k..k + width).ok_or_else(|| {
                                self.error("an \\X2\\ or \\X4\\ escape is not closed")
                            })?;
                            let v = hex(chunk).ok_or_else(|| {
                                self.error("bad hex in an \\X2\\ or \\X4\\ escape")
                            })?;
                            out.push(char::from_u32(v).unwrap_or('\u{fffd}'));
                            k += width;
                        }
                        self.i += k;
                    } else if rest.starts_with(b"S\\") && rest.len() >= 3 {
                        flush(&mut bytes, &mut out);
                        out.push(char::from_u32(rest[2] as u32 + 128).unwrap_or('\u{fffd}'));
                        self.i += 3;
                    } else if rest.len() >= 2 && rest[0].is_ascii_uppercase() && rest[1] == b'\\' {
                        // \P?\ code page switches: no characters of their own
                        self.i += 2;
                    } else {
                        bytes.push(b'\\');
                    }
                }
                c => bytes.push(c),
            }
        }
    }

    fn param(&mut self, depth: usize) -> Result<Param, IoError> {
        if depth > MAX_NESTING {
            return Err(self.error(format!("lists are nested more than {MAX_NESTING} deep")));
        }
        match self.peek()? {
            None => Err(self.error("the file ends inside a parameter list")),
            Some(b'#') => {
                self.i += 1;
                let start = self.i;
                while self.s.get(self.i).is_some_and(u8::is_ascii_digit) {
                    self.i += 1;
                }
                std::str::from_utf8(&self.s[start..self.i])
                    .ok()
                    .and_then(|t| t.parse::<u64>().ok())
                    .map(Param::Ref)
                    .ok_or_else(|| self.error("`#` without an instance number"))
            }
            Some(b'$') => {
                self.i += 1;
                Ok(Param::Unset)
            }
            Some(b'*') => {
                self.i += 1;
                Ok(Param::Derived)
            }
            Some(b'\'') => {
                self.i += 1;
                Ok(Param::String(self.string()?))
            }
            Some(b'"') => {
                self.i += 1;
                let start = self.i;
                while self.s.get(self.i).is_some_and(|&c| c != b'"') {
                    self.i += 1;
                }
                if self.s.get(self.i).is_none() {
                    return Err(self.error("a binary is not closed"));
                }
                let b = String::from_utf8_lossy(&self.s[start..self.i]).into_owned();
                self.i += 1;
                Ok(Param::Binary(b))
            }
            Some(b'(') => {
                self.i += 1;
                Ok(Param::List(self.list_rest(depth + 1)?))
            }
            Some(b'.') => {
                // an enumeration .NAME. or a lenient real .5
                if self.s.get(self.i + 1).is_some_and(u8::is_ascii_digit) {
                    return self.number();
                }
                self.i += 1;
                let start = self.i;
                while self
                    .s
                    .get(self.i)
                    .is_some_and(|&c| c.is_ascii_alphanumeric() || c == b'_')
                {
                    self.i += 1;
                }
                let name = String::from_utf8_lossy(&self.s[start..self.i]).to_ascii_uppercase();
                if self.s.get(self.i) != Some(&b'.') || name.is_empty() {
                    return Err(self.error("an enumeration must be written .NAME."));
                }
                self.i += 1;
                Ok(Param::Enum(name))
            }
            Some(c) if c == b'+' || c == b'-' || c.is_ascii_digit() => self.number(),
            Some(c) if c.is_ascii_alphabetic() => {
                let name = self.keyword()?;
                self.require(b'(')?;
                let inner = self.param(depth + 1)?;
                self.require(b')')?;
                Ok(Param::Typed(name, Box::new(inner)))
            }
            Some(c) => Err(self.error(format!("unexpected `{}` in a parameter list", c as char))),
        }
    }

    /// Parameters up to the closing `)` (the opening one already read).
    fn list_rest(&mut self, depth: usize) -> Result<Vec<Param>, IoError> {
        let mut out = Vec::new();
        if self.peek()? == Some(b')') {
            self.i += 1;
            return Ok(out);
        }
        loop {
            out.push(self.param(depth)?);
            match self.peek()? {
                Some(b',') => {
                    self.i += 1;
                    if self.peek()? == Some(b')') {
                        self.i += 1;
                        self.deviate(TRAILING_COMMA);
                        return Ok(out);
                    }
                }
                Some(b')') => {
                    self.i += 1;
                    return Ok(out);
                }
                Some(c) => {
                    return Err(self.error(format!(
                        "expected `,` or `)` after a parameter but found `{}`",
                        c as char
                    )))
                }
                None => return Err(self.error("the file ends inside a parameter list")),
            }
        }
    }

    /// `NAME(params)`.
    fn record(&mut self) -> Result<(String, Vec<Param>), IoError> {
        let name = self.keyword()?;
        self.require(b'(')?;
        Ok((name, self.list_rest(1)?))
    }
}

/// Parses an exchange structure; errors name `path` and the line (and the instance once
/// inside one).
///
/// ```
/// use knotwork_io::step::part21::{parse, Param};
/// let text = "ISO-10303-21;\nHEADER;\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\nDATA;\n\
///             #1=CARTESIAN_POINT('',(0.,1.5E1,-2.));\nENDSEC;\nEND-ISO-10303-21;\n";
/// let x = parse("p.stp", text)?;
/// assert_eq!(x.schemas(), vec!["AUTOMOTIVE_DESIGN".to_string()]);
/// let p = x.get(1).unwrap();
/// assert_eq!(p.records[0].1[1], Param::List(vec![Param::Real(0.0), Param::Real(15.0), Param::Real(-2.0)]));
/// # Ok::<(), knotwork_io::IoError>(())
/// ```
pub fn parse(path: &str, text: impl AsRef<[u8]>) -> Result<Exchange, IoError> {
    let mut lx = Lexer {
        path,
        s: text.as_ref(),
        i: 0,
        line: 1,
        deviations: Vec::new(),
    };
    let magic = lx.keyword()?;
    if magic != "ISO-10303-21" {
        return Err(lx.error(format!(
            "a STEP file starts with ISO-10303-21; this one with `{magic}`"
        )));
    }
    lx.require(b';')?;
    if lx.keyword()? != "HEADER" {
        return Err(lx.error("expected the HEADER section"));
    }
    lx.require(b';')?;
    let mut header = Vec::new();
    loop {
        let save = (lx.i, lx.line);
        let k = lx.keyword()?;
        if k == "ENDSEC" {
            lx.require(b';')?;
            break;
        }
        (lx.i, lx.line) = save;
        header.push(lx.record()?);
        lx.require(b';')?;
    }
    let mut instances: Vec<Instance> = Vec::new();
    loop {
        let k = lx.keyword()?;
        match k.as_str() {
            "END-ISO-10303-21" => {
                lx.require(b';')?;
                break;
            }
            "DATA" => {
                // DATA; or DATA(name, schemas);
                if lx.peek()? == Some(b'(') {
                    lx.i += 1;
                    lx.list_rest(1)?;
                }
                lx.require(b';')?;
                data_section(&mut lx, &mut instances)?;
            }
            other => {
                return Err(lx.error(format!(
                    "expected DATA or END-ISO-10303-21, found `{other}`"
                )))
            }
        }
    }
    instances.sort_by_key(|i| i.id);
    for w in instances.windows(2) {
        if w[0].id == w[1].id {
            return Err(IoError::Syntax {
                path: path.to_string(),
                line: w[1].line,
                message: format!(
                    "#{} is defined twice (first on line {})",
                    w[1].id, w[0].line
                ),
            });
        }
    }
    Ok(Exchange {
        header,
        instances,
        deviations: lx.deviations,
    })
}

fn data_section(lx: &mut Lexer, out: &mut Vec<Instance>) -> Result<(), IoError> {
    loop {
        match lx.peek()? {
            Some(b'#') => {}
            Some(_) => {
                let k = lx.keyword()?;
                if k == "ENDSEC" {
                    lx.require(b';')?;
                    return Ok(());
                }
                return Err(lx.error(format!(
                    "expected an instance `#n = ...` or ENDSEC, found `{k}`"
                )));
            }
            None => return Err(lx.error("the file ends inside the DATA section")),
        }
        lx.i += 1;
        let line = lx.line;
        let start = lx.i;
        while lx.s.get(lx.i).is_some_and(u8::is_ascii_digit) {
            lx.i += 1;
        }
        let id: u64 = std::str::from_utf8(&lx.s[start..lx.i])
            .ok()
            .and_then(|t| t.parse().ok())
            .ok_or_else(|| lx.error("`#` without an instance number"))?;
        let in_instance = |e: IoError| match e {
            IoError::Syntax {
                path,
                line: l,
                message,
            } => IoError::Syntax {
                path,
                line: l,
                message: format!("#{id}: {message}"),
            },
            other => other,
        };
        lx.require(b'=').map_err(in_instance)?;
        let records = if lx.peek()? == Some(b'(') {
            lx.i += 1;
            let mut rs = Vec::new();
            while lx.peek()? != Some(b')') {
                if lx.peek()?.is_none() {
                    return Err(in_instance(
                        lx.error("the file ends inside a complex instance"),
                    ));
                }
                rs.push(lx.record().map_err(in_instance)?);
            }
            lx.i += 1;
            if rs.is_empty() {
                return Err(in_instance(lx.error("a complex instance has no records")));
            }
            rs
        } else {
            vec![lx.record().map_err(in_instance)?]
        };
        lx.require(b';').map_err(in_instance)?;
        out.push(Instance { id, line, records });
    }
}
