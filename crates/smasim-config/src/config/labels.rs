//! How keys read to a person: their words on an axis or in a column ([`KeyDoc::label`]) and the
//! engineering unit their values are shown in ([`DisplayUnit`]).

use super::keydoc::{KeyDoc, KeyKind::Quantity};
use crate::config::key;
use crate::units::Dimension;

use Dimension as D;

/// How a value is shown to a reader (plot axes, terminal tables): `shown = si × scale + offset`,
/// in `unit` ("mm", "ms", "°C", "%"; "" for a pure number).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    pub unit: &'static str,
    pub scale: f64,
    pub offset: f64,
}

impl DisplayUnit {
    /// Shown as it is, in `unit`.
    pub const fn plain(unit: &'static str) -> DisplayUnit {
        DisplayUnit {
            unit,
            scale: 1.0,
            offset: 0.0,
        }
    }

    /// `unit` = SI × `scale`.
    pub const fn scaled(unit: &'static str, scale: f64) -> DisplayUnit {
        DisplayUnit {
            unit,
            scale,
            offset: 0.0,
        }
    }

    /// The engineering unit of a dimension: mm, ms, N, °C, MPa, g, N/mm, degrees; SI otherwise.
    pub const fn of(d: Dimension) -> DisplayUnit {
        match d {
            D::Dimensionless => DisplayUnit::plain(""),
            D::Length => DisplayUnit::scaled("mm", 1e3),
            D::Angle => DisplayUnit::scaled("°", 180.0 / std::f64::consts::PI),
            D::Time => DisplayUnit::scaled("ms", 1e3),
            D::Current => DisplayUnit::plain("A"),
            D::Temperature => DisplayUnit {
                unit: "°C",
                scale: 1.0,
                offset: -crate::model::thermal::ZERO_CELSIUS,
            },
            D::TemperatureDifference => DisplayUnit::plain("K"),
            D::Force => DisplayUnit::plain("N"),
            D::Stiffness => DisplayUnit::scaled("N/mm", 1e-3),
            D::Pressure => DisplayUnit::scaled("MPa", 1e-6),
            D::StressSlope => DisplayUnit::scaled("MPa/K", 1e-6),
            D::Density => DisplayUnit::plain("kg/m³"),
            D::SpecificHeat => DisplayUnit::plain("J/(kg·K)"),
            D::SpecificEnergy => DisplayUnit::scaled("kJ/kg", 1e-3),
            D::Resistivity => DisplayUnit::scaled("µΩ·cm", 1e8),
            D::TemperatureCoefficient => DisplayUnit::plain("1/K"),
            D::ThermalConductivity => DisplayUnit::plain("W/(m·K)"),
            D::HeatTransfer => DisplayUnit::plain("W/(m²·K)"),
            D::HeatTransferQuadratic => DisplayUnit::plain("W/(m²·K³)"),
            D::ThermalC => DisplayUnit::plain("K/(A²·s)"),
            D::Rate => DisplayUnit::plain("1/s"),
            D::Mass => DisplayUnit::scaled("g", 1e3),
            D::Damping => DisplayUnit::plain("N·s/m"),
            D::Voltage => DisplayUnit::plain("V"),
            D::Resistance => DisplayUnit::plain("Ω"),
            D::Power => DisplayUnit::plain("W"),
            D::Speed => DisplayUnit::plain("m/s"),
        }
    }

    /// The SI value as shown.
    pub fn show(&self, si: f64) -> f64 {
        si * self.scale + self.offset
    }

    /// `label (unit)`, or the label alone for a pure number.
    pub fn label(&self, label: &str) -> String {
        if self.unit.is_empty() {
            label.to_string()
        } else {
            format!("{label} ({})", self.unit)
        }
    }
}

impl KeyDoc {
    /// The key in words for an axis or a column: "fibre diameter", "actuator length", "the
    /// antagonist's fibre diameter" (never the snake_case name).
    pub fn label(&self) -> String {
        let (own, base) = base_key(self.key);
        let words = super::key_doc(&base)
            .and_then(|d| d.label)
            .map(str::to_string)
            .unwrap_or_else(|| {
                let name = base.rsplit('.').next().unwrap_or(&base);
                name.replace('_', " ").replace("fiber", "fibre")
            });
        match own {
            Some(who) => format!("{who} {words}"),
            None => words,
        }
    }

    /// The unit the key's values are shown in (see [`DisplayUnit::of`]; strains and the duty cycle
    /// in %, an integer key as a count).
    pub fn display_unit(&self) -> DisplayUnit {
        let (_, base) = base_key(self.key);
        match self.kind {
            Quantity(D::Dimensionless) if super::key_doc(&base).is_some_and(|d| d.percent) => {
                DisplayUnit::scaled("%", 100.0)
            }
            Quantity(d) => DisplayUnit::of(d),
            _ => DisplayUnit::plain(""),
        }
    }
}

/// For an antagonist key, ("the antagonist's", the main key it copies); else (None, the key).
fn base_key(key: &str) -> (Option<&'static str>, String) {
    match key::ALL
        .iter()
        .find(|k| k.antagonist().is_some_and(|c| c == key))
    {
        Some(main) => (Some("the antagonist's"), main.to_string()),
        None => (None, key.to_string()),
    }
}

#[cfg(test)]
mod label_tests {
    use crate::config::{key_doc, schema};

    #[test]
    fn keys_read_as_words_in_engineering_units() {
        let d = |k: &str| key_doc(k).unwrap();
        assert_eq!(d("actuator.fiber_diameter").label(), "fibre diameter");
        assert_eq!(d("actuator.length").label(), "actuator length");
        assert_eq!(
            d("antagonist.fiber_diameter").label(),
            "the antagonist's fibre diameter"
        );
        assert_eq!(
            d("antagonist_drive.width").label(),
            "the antagonist's pulse width"
        );
        let mm = d("actuator.gap").display_unit();
        assert_eq!((mm.unit, mm.show(2.5e-3)), ("mm", 2.5));
        let c = d("environment.ambient").display_unit();
        assert_eq!(c.unit, "°C");
        assert!((c.show(293.15) - 20.0).abs() < 1e-12);
        assert_eq!(d("actuator.prestrain").display_unit().show(0.03), 3.0);
        assert_eq!(d("actuator.disks").display_unit().unit, "");
        assert_eq!(
            d("drive.width").display_unit().label("pulse width"),
            "pulse width (ms)"
        );
        for k in schema() {
            assert!(!k.label().contains('_'), "{}: {}", k.key, k.label());
        }
    }
}
