//! Length units a model's numbers are in. Files keep their own unit (no value is
//! rescaled on the way in or out); every figure reported with a model names its unit.

use serde::{Deserialize, Serialize};

/// A length unit: the SI multiples of the metre in use, and the inch-based units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Micrometre.
    Um,
    /// Millimetre.
    Mm,
    /// Centimetre.
    Cm,
    /// Decimetre.
    Dm,
    /// Metre.
    M,
    /// Kilometre.
    Km,
    /// A thousandth of an inch.
    Mil,
    /// The international inch, 25.4 mm.
    Inch,
    /// The international foot, 12 inches.
    Ft,
    /// The international yard, 3 feet.
    Yd,
}

impl Units {
    /// Every unit, smallest first.
    pub const ALL: [Units; 10] = [
        Units::Um,
        Units::Mm,
        Units::Cm,
        Units::Dm,
        Units::M,
        Units::Km,
        Units::Mil,
        Units::Inch,
        Units::Ft,
        Units::Yd,
    ];

    /// The unit in millimetres.
    pub fn mm(self) -> f64 {
        match self {
            Units::Um => 1e-3,
            Units::Mm => 1.0,
            Units::Cm => 10.0,
            Units::Dm => 100.0,
            Units::M => 1e3,
            Units::Km => 1e6,
            Units::Mil => 0.0254,
            Units::Inch => 25.4,
            Units::Ft => 304.8,
            Units::Yd => 914.4,
        }
    }

    /// The name used in documents and reports (`"mm"`, `"inch"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Units::Um => "um",
            Units::Mm => "mm",
            Units::Cm => "cm",
            Units::Dm => "dm",
            Units::M => "m",
            Units::Km => "km",
            Units::Mil => "mil",
            Units::Inch => "inch",
            Units::Ft => "ft",
            Units::Yd => "yd",
        }
    }

    /// The unit of `mm` millimetres, if it is one of these (to 1e-9 relative, the
    /// digits writers give conversion factors with).
    pub fn from_mm(mm: f64) -> Option<Units> {
        Units::ALL
            .into_iter()
            .find(|u| (u.mm() - mm).abs() <= 1e-9 * u.mm())
    }

    /// The SI prefix of the metre for the SI units (`None` for the metre itself), or
    /// `Err` with the factor in mm for the conversion-based ones.
    pub fn si_prefix(self) -> Result<Option<&'static str>, f64> {
        match self {
            Units::Um => Ok(Some("MICRO")),
            Units::Mm => Ok(Some("MILLI")),
            Units::Cm => Ok(Some("CENTI")),
            Units::Dm => Ok(Some("DECI")),
            Units::M => Ok(None),
            Units::Km => Ok(Some("KILO")),
            Units::Mil | Units::Inch | Units::Ft | Units::Yd => Err(self.mm()),
        }
    }
}

impl std::fmt::Display for Units {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_unit_is_found_by_its_size_and_named_as_serde_names_it() {
        for u in Units::ALL {
            assert_eq!(Units::from_mm(u.mm()), Some(u));
            assert_eq!(
                serde_json::to_string(&u).unwrap(),
                format!("\"{}\"", u.name())
            );
        }
        assert_eq!(Units::from_mm(25.400000001), Some(Units::Inch));
        assert_eq!(Units::from_mm(25.41), None);
    }
}
