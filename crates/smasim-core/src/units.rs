//! Quantity strings into SI: `"100 um"`, `"20 degC"`, `"10.3 MPa/K"`, `"150 W/(m^2*K)"`, `"3 %"`.
//!
//! A small dimensional parser. A value is a number followed by an optional unit expression built
//! from units with SI prefixes (`p n u µ μ m c k M G`), multiplied by `*`, `·` or a space, divided
//! by `/` (which takes everything up to the next `*` or `/`, so `J/kg K` is J/(kg·K)), raised by
//! `^n` (or `²`, `³`), grouped by parentheses. The result is checked against the [`Dimension`] the
//! caller expects.
//!
//! Absolute temperatures are kept apart from temperature differences (as in Modelica): for a key
//! that expects an absolute temperature, `degC`, `degF` and `K` must be the whole unit and carry
//! their offset (`"20 degC"` is 293.15 K); inside a compound unit (`"10.3 MPa/degC"`, `"W/m^2/K"`)
//! they are differences (1 degC = 1 K, 1 degF = 5/9 K). A plain number is SI: a plain temperature
//! is kelvin, with a warning when it is below 150 K (it looks like °C).

use crate::constants::ZERO_CELSIUS;
use std::f64::consts::PI;
use std::fmt;

/// Exponents of the SI base dimensions m, kg, s, A, K, plus the plane angle (rad) kept apart from
/// pure numbers so that an angle cannot be given as a percentage or a strain as degrees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Dims(pub [i8; 6]);

const M: usize = 0;
const KG: usize = 1;
const S: usize = 2;
const AMP: usize = 3;
const KEL: usize = 4;
const RAD: usize = 5;

impl Dims {
    /// m^m kg^kg s^s A^a K^k rad^r.
    pub const fn new(m: i8, kg: i8, s: i8, a: i8, k: i8, rad: i8) -> Self {
        Dims([m, kg, s, a, k, rad])
    }

    /// No dimension at all.
    pub const NONE: Dims = Dims::new(0, 0, 0, 0, 0, 0);

    /// The product's dimensions; None when an exponent would leave ±[`MAX_EXPONENT`] (exponents
    /// are checked, never saturated: `m^100 m^100/m^100/m^26` is m^74, not a length).
    fn mul(self, o: Dims) -> Option<Dims> {
        let mut d = self.0;
        for (x, y) in d.iter_mut().zip(o.0) {
            *x = bounded(*x as i32 + y as i32)?;
        }
        Some(Dims(d))
    }

    /// The dimensions raised to `n`; None when an exponent would leave ±[`MAX_EXPONENT`].
    fn powi(self, n: i32) -> Option<Dims> {
        let mut d = self.0;
        for x in d.iter_mut() {
            *x = bounded((*x as i32).checked_mul(n)?)?;
        }
        Some(Dims(d))
    }
}

/// Largest magnitude of a dimension exponent inside a unit (m^12 is already far beyond any
/// quantity of this tool; the bound keeps the exponent arithmetic exact).
pub const MAX_EXPONENT: i32 = 12;
/// Deepest nesting of parentheses in a unit (the parser recurses once per level).
pub const MAX_NESTING: usize = 8;
/// Longest unit expression, in characters (the longest real one, `W/(m^2*K)`, has 9).
pub const MAX_UNIT_CHARS: usize = 100;

fn bounded(e: i32) -> Option<i8> {
    (e.abs() <= MAX_EXPONENT).then_some(e as i8)
}

impl fmt::Display for Dims {
    /// SI base form, e.g. `kg·m^2·s^-3·A^-2`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const NAMES: [&str; 6] = ["m", "kg", "s", "A", "K", "rad"];
        // kg first, then m, s, A, K, rad: the usual order of SI base forms.
        let order = [KG, M, S, AMP, KEL, RAD];
        let mut first = true;
        for i in order {
            let e = self.0[i];
            if e == 0 {
                continue;
            }
            if !first {
                f.write_str("·")?;
            }
            first = false;
            if e == 1 {
                write!(f, "{}", NAMES[i])?;
            } else {
                write!(f, "{}^{}", NAMES[i], e)?;
            }
        }
        if first {
            f.write_str("1")?;
        }
        Ok(())
    }
}

/// What a configuration key measures. Each has SI dimensions, a name for messages and an example.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// A pure number (strain, fraction, emissivity, tolerance); accepts `%`.
    Dimensionless,
    /// m.
    Length,
    /// rad (plain numbers are radians; `"60 deg"`).
    Angle,
    /// s.
    Time,
    /// A.
    Current,
    /// An absolute temperature, K (`"20 degC"`, `"293.15 K"`, `"68 degF"`).
    Temperature,
    /// A temperature difference, K (`"5 K"`, `"5 degC"` both 5 K).
    TemperatureDifference,
    /// N.
    Force,
    /// N/m.
    Stiffness,
    /// Pa (stress, modulus, pressure).
    Pressure,
    /// Pa/K (Clausius–Clapeyron stress slope).
    StressSlope,
    /// kg/m³.
    Density,
    /// J/(kg·K).
    SpecificHeat,
    /// J/kg.
    SpecificEnergy,
    /// Ω·m.
    Resistivity,
    /// 1/K.
    TemperatureCoefficient,
    /// W/(m·K).
    ThermalConductivity,
    /// W/(m²·K).
    HeatTransfer,
    /// W/(m²·K³) (the h2 of h = h0 + h2 T_C²).
    HeatTransferQuadratic,
    /// K/(A²·s) (LGH97's thermal constant C).
    ThermalC,
    /// 1/s.
    Rate,
    /// kg (a moving mass on the output).
    Mass,
    /// N·s/m (a viscous damper on the output).
    Damping,
    /// V.
    Voltage,
    /// Ω.
    Resistance,
    /// W.
    Power,
    /// m/s (a fluid's flow speed).
    Speed,
}

/// Every dimension, for looking up the name of what a user wrote.
const ALL: [Dimension; 27] = [
    Dimension::Dimensionless,
    Dimension::Length,
    Dimension::Angle,
    Dimension::Time,
    Dimension::Current,
    Dimension::Temperature,
    Dimension::TemperatureDifference,
    Dimension::Force,
    Dimension::Stiffness,
    Dimension::Pressure,
    Dimension::StressSlope,
    Dimension::Density,
    Dimension::SpecificHeat,
    Dimension::SpecificEnergy,
    Dimension::Resistivity,
    Dimension::TemperatureCoefficient,
    Dimension::ThermalConductivity,
    Dimension::HeatTransfer,
    Dimension::HeatTransferQuadratic,
    Dimension::ThermalC,
    Dimension::Rate,
    Dimension::Mass,
    Dimension::Damping,
    Dimension::Voltage,
    Dimension::Resistance,
    Dimension::Power,
    Dimension::Speed,
];

impl Dimension {
    /// SI dimensions.
    pub const fn dims(self) -> Dims {
        use Dimension::*;
        match self {
            Dimensionless => Dims::new(0, 0, 0, 0, 0, 0),
            Length => Dims::new(1, 0, 0, 0, 0, 0),
            Angle => Dims::new(0, 0, 0, 0, 0, 1),
            Time => Dims::new(0, 0, 1, 0, 0, 0),
            Current => Dims::new(0, 0, 0, 1, 0, 0),
            Temperature | TemperatureDifference => Dims::new(0, 0, 0, 0, 1, 0),
            Force => Dims::new(1, 1, -2, 0, 0, 0),
            Stiffness => Dims::new(0, 1, -2, 0, 0, 0),
            Pressure => Dims::new(-1, 1, -2, 0, 0, 0),
            StressSlope => Dims::new(-1, 1, -2, 0, -1, 0),
            Density => Dims::new(-3, 1, 0, 0, 0, 0),
            SpecificHeat => Dims::new(2, 0, -2, 0, -1, 0),
            SpecificEnergy => Dims::new(2, 0, -2, 0, 0, 0),
            Resistivity => Dims::new(3, 1, -3, -2, 0, 0),
            TemperatureCoefficient => Dims::new(0, 0, 0, 0, -1, 0),
            ThermalConductivity => Dims::new(1, 1, -3, 0, -1, 0),
            HeatTransfer => Dims::new(0, 1, -3, 0, -1, 0),
            HeatTransferQuadratic => Dims::new(0, 1, -3, 0, -3, 0),
            ThermalC => Dims::new(0, 0, -1, -2, 1, 0),
            Rate => Dims::new(0, 0, -1, 0, 0, 0),
            Mass => Dims::new(0, 1, 0, 0, 0, 0),
            Damping => Dims::new(0, 1, -1, 0, 0, 0),
            Voltage => Dims::new(2, 1, -3, -1, 0, 0),
            Resistance => Dims::new(2, 1, -3, -2, 0, 0),
            Power => Dims::new(2, 1, -3, 0, 0, 0),
            Speed => Dims::new(1, 0, -1, 0, 0, 0),
        }
    }

    /// Name with article, for messages: "a length".
    pub const fn name(self) -> &'static str {
        use Dimension::*;
        match self {
            Dimensionless => "a plain number",
            Length => "a length",
            Angle => "an angle",
            Time => "a time",
            Current => "a current",
            Temperature => "a temperature",
            TemperatureDifference => "a temperature difference",
            Force => "a force",
            Stiffness => "a stiffness",
            Pressure => "a stress (pressure)",
            StressSlope => "a stress per temperature",
            Density => "a density",
            SpecificHeat => "a specific heat",
            SpecificEnergy => "an energy per mass",
            Resistivity => "a resistivity",
            TemperatureCoefficient => "a temperature coefficient",
            ThermalConductivity => "a thermal conductivity",
            HeatTransfer => "a heat-transfer coefficient",
            HeatTransferQuadratic => "a heat-transfer coefficient per K²",
            ThermalC => "a heating constant",
            Rate => "a rate",
            Mass => "a mass",
            Damping => "a damping coefficient",
            Voltage => "a voltage",
            Resistance => "a resistance",
            Power => "a power",
            Speed => "a speed",
        }
    }

    /// The SI unit that a plain number is taken in.
    pub const fn si_unit(self) -> &'static str {
        use Dimension::*;
        match self {
            Dimensionless => "1",
            Length => "m",
            Angle => "rad",
            Time => "s",
            Current => "A",
            Temperature | TemperatureDifference => "K",
            Force => "N",
            Stiffness => "N/m",
            Pressure => "Pa",
            StressSlope => "Pa/K",
            Density => "kg/m^3",
            SpecificHeat => "J/kg/K",
            SpecificEnergy => "J/kg",
            Resistivity => "ohm*m",
            TemperatureCoefficient => "1/K",
            ThermalConductivity => "W/m/K",
            HeatTransfer => "W/m^2/K",
            HeatTransferQuadratic => "W/m^2/K^3",
            ThermalC => "K/A^2/s",
            Rate => "1/s",
            Mass => "kg",
            Damping => "N*s/m",
            Voltage => "V",
            Resistance => "ohm",
            Power => "W",
            Speed => "m/s",
        }
    }

    /// A typical value with a unit, for messages: "100 um".
    pub const fn example(self) -> &'static str {
        use Dimension::*;
        match self {
            Dimensionless => "3 %",
            Length => "100 um",
            Angle => "60 deg",
            Time => "50 ms",
            Current => "500 mA",
            Temperature => "20 degC",
            TemperatureDifference => "10 K",
            Force => "4 N",
            Stiffness => "200 N/m",
            Pressure => "35.9 GPa",
            StressSlope => "10.3 MPa/K",
            Density => "6450 kg/m^3",
            SpecificHeat => "837 J/kg/K",
            SpecificEnergy => "24.2 kJ/kg",
            Resistivity => "80 uohm cm",
            TemperatureCoefficient => "0.001 1/K",
            ThermalConductivity => "18 W/m/K",
            HeatTransfer => "150 W/m^2/K",
            HeatTransferQuadratic => "0.01 W/m^2/K^3",
            ThermalC => "3000 K/A^2/s",
            Rate => "1.1 1/s",
            Mass => "20 g",
            Damping => "0.5 N*s/m",
            Voltage => "5 V",
            Resistance => "0.5 ohm",
            Power => "2 W",
            Speed => "2 m/s",
        }
    }
}

/// Why a quantity string was rejected; the message is meant for the user.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct UnitError(pub String);

fn err<T>(msg: impl Into<String>) -> Result<T, UnitError> {
    Err(UnitError(msg.into()))
}

/// A value converted to SI, with an optional warning about a doubtful form.
#[derive(Debug, Clone, PartialEq)]
pub struct Parsed {
    pub value: f64,
    pub warning: Option<String>,
}

/// A parsed but not yet checked quantity: number × unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    /// The number as written.
    pub number: f64,
    /// Factor from the unit to SI is coeff × 10^exp10 (1 × 10^0 for none).
    pub coeff: f64,
    pub exp10: i32,
    pub dims: Dims,
    /// Offset to kelvin when the whole unit is an absolute-temperature unit (0 for K, 273.15 for degC).
    pub temperature_offset: Option<f64>,
    /// Whether a unit was written at all.
    pub has_unit: bool,
}

impl Quantity {
    /// The number in SI (without any absolute-temperature offset).
    pub fn si(&self) -> f64 {
        scale(self.number, self.coeff, self.exp10)
    }
}

/// Parses `text` and converts it to SI, checking that it measures `expected`.
pub fn parse(text: &str, expected: Dimension) -> Result<Parsed, UnitError> {
    let q = parse_quantity(text).map_err(|e| {
        if e.0.starts_with(NO_NUMBER) {
            UnitError(format!(
                "expected {} (e.g. \"{}\"), found \"{}\"",
                expected.name(),
                expected.example(),
                text.trim()
            ))
        } else {
            e
        }
    })?;
    if !q.has_unit {
        return from_number(q.number, expected);
    }
    if q.dims != expected.dims() {
        return err(format!(
            "expected {} (e.g. \"{}\"), found {} (\"{}\")",
            expected.name(),
            expected.example(),
            describe(q.dims),
            text.trim()
        ));
    }
    let value = if expected == Dimension::Temperature {
        match q.temperature_offset {
            Some(off) => q.si() + off,
            None => {
                return err(format!(
                    "an absolute temperature takes a single unit (K, degC or degF), found \"{}\"",
                    text.trim()
                ))
            }
        }
    } else {
        q.si()
    };
    if !value.is_finite() {
        return err(format!("\"{}\" is too large to represent", text.trim()));
    }
    if expected == Dimension::Temperature && value < 0.0 {
        return err(format!(
            "\"{}\" is below absolute zero ({} K)",
            text.trim(),
            fmt_num(value)
        ));
    }
    Ok(Parsed {
        value,
        warning: None,
    })
}

/// Checks a plain number (SI) for `expected`: finite; a plain temperature below 150 K gets a warning.
pub fn from_number(value: f64, expected: Dimension) -> Result<Parsed, UnitError> {
    if value.is_nan() {
        return err("expected a finite number, found NaN");
    }
    if value.is_infinite() {
        return err(format!(
            "expected a finite number, found {}infinity",
            if value < 0.0 { "-" } else { "" }
        ));
    }
    let mut warning = None;
    if expected == Dimension::Temperature {
        if value < 0.0 {
            return err(format!(
                "{} K is below absolute zero (plain numbers are kelvin; write \"{} degC\" for Celsius)",
                fmt_num(value),
                fmt_num(value)
            ));
        }
        if value < 150.0 {
            warning = Some(format!(
                "{} K looks like °C (plain numbers are kelvin; write \"{} degC\" if you meant Celsius)",
                fmt_num(value),
                fmt_num(value)
            ));
        }
    }
    Ok(Parsed { value, warning })
}

/// The name of what dimensions `d` measure ("a current"), or their SI base form.
pub fn describe(d: Dims) -> String {
    if d == Dims::NONE {
        return "a dimensionless number".to_string();
    }
    for dim in ALL {
        if dim.dims() == d && dim != Dimension::TemperatureDifference {
            return dim.name().to_string();
        }
    }
    format!("a quantity in {d}")
}

const NO_NUMBER: &str = "expected a number with an optional unit";

/// Splits the leading number off `text` and parses the rest as a unit expression.
pub fn parse_quantity(text: &str) -> Result<Quantity, UnitError> {
    let t = text.trim();
    if t.is_empty() {
        return err(
            "expected a number with an optional unit (e.g. \"100 um\"), found an empty string",
        );
    }
    let (number, rest) = split_number(t)?;
    let rest = rest.trim();
    if rest.is_empty() {
        return Ok(Quantity {
            number,
            coeff: 1.0,
            exp10: 0,
            dims: Dims::NONE,
            temperature_offset: None,
            has_unit: false,
        });
    }
    let toks = lex(rest)?;
    let mut p = Parser {
        toks: &toks,
        pos: 0,
        depth: 0,
    };
    let u = p.expr()?;
    if p.pos < toks.len() {
        return err(format!(
            "cannot read the unit \"{rest}\" (unexpected {})",
            toks[p.pos].describe()
        ));
    }
    let temperature_offset = match toks.as_slice() {
        [Tok::Ident(name)] => lookup(name).ok().and_then(|(_, _, _, off)| off),
        _ => None,
    };
    Ok(Quantity {
        number,
        coeff: u.coeff,
        exp10: u.exp10,
        dims: u.dims,
        temperature_offset,
        has_unit: true,
    })
}

/// Leading number of `t` (which is trimmed and non-empty) and the rest.
fn split_number(t: &str) -> Result<(f64, &str), UnitError> {
    let b = t.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let digits_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut ndigits = i - digits_start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let f = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        ndigits += i - f;
    }
    if ndigits == 0 {
        // no digits: maybe a spelled non-finite number
        let word: String = t[digits_start..]
            .chars()
            .take_while(|c| c.is_ascii_alphabetic())
            .collect::<String>()
            .to_ascii_lowercase();
        if word == "nan" {
            return err("expected a finite number, found NaN");
        }
        if word == "inf" || word == "infinity" {
            return err("expected a finite number, found infinity");
        }
        return err(format!("{NO_NUMBER} (e.g. \"100 um\"), found \"{t}\""));
    }
    // exponent, only when digits follow
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let e0 = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > e0 {
            i = j;
        }
    }
    let number: f64 = t[..i]
        .parse()
        .map_err(|_| UnitError(format!("cannot read the number in \"{t}\"")))?;
    if !number.is_finite() {
        return err(format!("\"{t}\" is too large to represent"));
    }
    Ok((number, &t[i..]))
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    Int(i32),
    Mul,
    Div,
    Exp(i32),
    Open,
    Close,
}

impl Tok {
    fn describe(&self) -> String {
        match self {
            Tok::Ident(s) => format!("\"{s}\""),
            Tok::Int(n) => format!("\"{n}\""),
            Tok::Mul => "\"*\"".into(),
            Tok::Div => "\"/\"".into(),
            Tok::Exp(n) => format!("\"^{n}\""),
            Tok::Open => "\"(\"".into(),
            Tok::Close => "\")\"".into(),
        }
    }
}

fn superscript_digit(c: char) -> Option<i32> {
    Some(match c {
        '⁰' => 0,
        '¹' => 1,
        '²' => 2,
        '³' => 3,
        '⁴' => 4,
        '⁵' => 5,
        '⁶' => 6,
        '⁷' => 7,
        '⁸' => 8,
        '⁹' => 9,
        _ => return None,
    })
}

fn is_ident_char(c: char) -> bool {
    c.is_alphabetic() || matches!(c, '°' | '%' | 'µ' | 'μ' | 'Ω' | '\u{2126}' | '℃' | '℉')
}

fn lex(s: &str) -> Result<Vec<Tok>, UnitError> {
    let cs: Vec<char> = s.chars().collect();
    if cs.len() > MAX_UNIT_CHARS {
        return err(format!(
            "the unit is {} characters long; at most {MAX_UNIT_CHARS} are accepted",
            cs.len()
        ));
    }
    let mut out = Vec::new();
    let mut i = 0;
    while i < cs.len() {
        let c = cs[i];
        if c.is_whitespace() {
            i += 1;
        } else if c == '*' && cs.get(i + 1) == Some(&'*') {
            i += 2;
            let (n, j) = lex_exponent(&cs, i, s)?;
            out.push(Tok::Exp(n));
            i = j;
        } else if matches!(c, '*' | '·' | '⋅' | '×' | '.') {
            out.push(Tok::Mul);
            i += 1;
        } else if c == '/' {
            out.push(Tok::Div);
            i += 1;
        } else if c == '^' {
            let (n, j) = lex_exponent(&cs, i + 1, s)?;
            out.push(Tok::Exp(n));
            i = j;
        } else if c == '⁻' || superscript_digit(c).is_some() {
            let (n, j) = lex_superscript(&cs, i, s)?;
            out.push(Tok::Exp(n));
            i = j;
        } else if c == '(' {
            out.push(Tok::Open);
            i += 1;
        } else if c == ')' {
            out.push(Tok::Close);
            i += 1;
        } else if c.is_ascii_digit() {
            let mut j = i;
            let mut n = 0i32;
            while j < cs.len() && cs[j].is_ascii_digit() {
                n = n
                    .saturating_mul(10)
                    .saturating_add(cs[j] as i32 - '0' as i32);
                j += 1;
            }
            out.push(Tok::Int(n));
            i = j;
        } else if is_ident_char(c) {
            let j = ident_end(&cs, i);
            out.push(Tok::Ident(cs[i..j].iter().collect()));
            i = j;
        } else {
            return err(format!("unexpected character '{c}' in the unit \"{s}\""));
        }
    }
    Ok(out)
}

/// A superscript exponent at `i` (an optional `⁻` and superscript digits) and the index after it.
fn lex_superscript(cs: &[char], i: usize, s: &str) -> Result<(i32, usize), UnitError> {
    let neg = cs[i] == '⁻';
    let mut j = if neg { i + 1 } else { i };
    let mut n = 0i32;
    let start = j;
    while j < cs.len() {
        match superscript_digit(cs[j]) {
            Some(d) => n = n.saturating_mul(10).saturating_add(d),
            None => break,
        }
        j += 1;
    }
    if j == start {
        return err(format!("cannot read the exponent in \"{s}\""));
    }
    Ok((if neg { -n } else { n }, j))
}

/// The end of the unit name starting at `i`: '%' and '°' stand alone unless '°' begins °C / °F.
fn ident_end(cs: &[char], i: usize) -> usize {
    let c = cs[i];
    let mut j = i;
    if c == '%' {
        j += 1;
    } else if c == '°' {
        j += 1;
        if j < cs.len() && (cs[j] == 'C' || cs[j] == 'F') {
            j += 1;
        }
    } else {
        while j < cs.len() && is_ident_char(cs[j]) && cs[j] != '%' && cs[j] != '°' {
            j += 1;
        }
    }
    j
}

/// Exponent after `^` or `**`: optional spaces and parentheses, sign (`-`, `−`, `+`), digits.
fn lex_exponent(cs: &[char], mut i: usize, s: &str) -> Result<(i32, usize), UnitError> {
    let skip_ws = |i: &mut usize| {
        while *i < cs.len() && cs[*i].is_whitespace() {
            *i += 1;
        }
    };
    skip_ws(&mut i);
    let paren = i < cs.len() && cs[i] == '(';
    if paren {
        i += 1;
        skip_ws(&mut i);
    }
    let mut neg = false;
    if i < cs.len() && matches!(cs[i], '-' | '−' | '+') {
        neg = cs[i] != '+';
        i += 1;
    }
    let start = i;
    let mut n = 0i32;
    while i < cs.len() && cs[i].is_ascii_digit() {
        n = n
            .saturating_mul(10)
            .saturating_add(cs[i] as i32 - '0' as i32);
        i += 1;
    }
    if i == start {
        return err(format!("expected an integer exponent after '^' in \"{s}\""));
    }
    if paren {
        skip_ws(&mut i);
        if i >= cs.len() || cs[i] != ')' {
            return err(format!("unclosed parenthesis in the exponent of \"{s}\""));
        }
        i += 1;
    }
    Ok((if neg { -n } else { n }, i))
}

/// A unit: factor to SI (coeff × 10^exp10, kept apart so that decimal prefixes scale exactly:
/// "100 um" is 100 / 10^6 = 1e-4, not 100 × 1e-6) and dimensions.
#[derive(Debug, Clone, Copy)]
struct Unit {
    coeff: f64,
    exp10: i32,
    dims: Dims,
}

fn exponent_error<T>() -> Result<T, UnitError> {
    err(format!(
        "a unit exponent beyond ±{MAX_EXPONENT} (no quantity of this tool has one)"
    ))
}

impl Unit {
    fn mul(self, o: Unit) -> Result<Unit, UnitError> {
        let Some(dims) = self.dims.mul(o.dims) else {
            return exponent_error();
        };
        Ok(Unit {
            coeff: self.coeff * o.coeff,
            exp10: self.exp10.saturating_add(o.exp10),
            dims,
        })
    }
    fn powi(self, n: i32) -> Result<Unit, UnitError> {
        if n.abs() > MAX_EXPONENT {
            return exponent_error();
        }
        let Some(dims) = self.dims.powi(n) else {
            return exponent_error();
        };
        Ok(Unit {
            coeff: self.coeff.powi(n),
            exp10: self.exp10.saturating_mul(n),
            dims,
        })
    }
}

/// x × coeff × 10^exp10, dividing by an exact power of ten for negative exponents.
fn scale(x: f64, coeff: f64, exp10: i32) -> f64 {
    let mut v = x * coeff;
    let mut e = exp10.clamp(-700, 700);
    while e != 0 {
        let step = e.clamp(-22, 22);
        let p = 10f64.powi(step.abs());
        v = if step < 0 { v / p } else { v * p };
        e -= step;
    }
    v
}

struct Parser<'a> {
    toks: &'a [Tok],
    pos: usize,
    /// Parentheses open at this point (bounded by [`MAX_NESTING`]).
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }

    /// expr := jterm (('*' | '/') jterm)*
    fn expr(&mut self) -> Result<Unit, UnitError> {
        let mut u = self.jterm()?;
        loop {
            match self.peek() {
                Some(Tok::Mul) => {
                    self.pos += 1;
                    u = u.mul(self.jterm()?)?;
                }
                Some(Tok::Div) => {
                    self.pos += 1;
                    u = u.mul(self.jterm()?.powi(-1)?)?;
                }
                _ => return Ok(u),
            }
        }
    }

    /// jterm := power power* (juxtaposition binds tighter than '/')
    fn jterm(&mut self) -> Result<Unit, UnitError> {
        let mut u = self.power()?;
        while matches!(
            self.peek(),
            Some(Tok::Ident(_)) | Some(Tok::Open) | Some(Tok::Int(_))
        ) {
            u = u.mul(self.power()?)?;
        }
        Ok(u)
    }

    /// power := primary ('^' n)?
    fn power(&mut self) -> Result<Unit, UnitError> {
        let mut u = self.primary()?;
        if let Some(Tok::Exp(n)) = self.peek() {
            let n = *n;
            self.pos += 1;
            u = u.powi(n)?;
        }
        Ok(u)
    }

    fn primary(&mut self) -> Result<Unit, UnitError> {
        match self.peek().cloned() {
            Some(Tok::Ident(name)) => {
                self.pos += 1;
                let (coeff, exp10, dims, _) = lookup(&name)?;
                Ok(Unit { coeff, exp10, dims })
            }
            Some(Tok::Int(1)) => {
                self.pos += 1;
                Ok(Unit {
                    coeff: 1.0,
                    exp10: 0,
                    dims: Dims::NONE,
                })
            }
            Some(Tok::Open) => {
                self.pos += 1;
                if self.depth >= MAX_NESTING {
                    return err(format!(
                        "parentheses nested deeper than {MAX_NESTING} levels in the unit"
                    ));
                }
                self.depth += 1;
                let u = self.expr()?;
                self.depth -= 1;
                if self.peek() != Some(&Tok::Close) {
                    return err("unclosed parenthesis in the unit");
                }
                self.pos += 1;
                Ok(u)
            }
            Some(t) => err(format!("unexpected {} in the unit", t.describe())),
            None => err("the unit ends too early"),
        }
    }
}

/// (names, factor to SI as coeff × 10^exp10, dimensions, prefixable, offset to K when used alone
/// as an absolute temperature).
type UnitDef = (&'static [&'static str], f64, i32, Dims, bool, Option<f64>);

const D_FORCE: Dims = Dims::new(1, 1, -2, 0, 0, 0);
const D_PRESSURE: Dims = Dims::new(-1, 1, -2, 0, 0, 0);
const D_ENERGY: Dims = Dims::new(2, 1, -2, 0, 0, 0);
const D_POWER: Dims = Dims::new(2, 1, -3, 0, 0, 0);
const D_VOLT: Dims = Dims::new(2, 1, -3, -1, 0, 0);
const D_OHM: Dims = Dims::new(2, 1, -3, -2, 0, 0);
const D_TEMP: Dims = Dims::new(0, 0, 0, 0, 1, 0);

const UNITS: &[UnitDef] = &[
    (&["m"], 1.0, 0, Dims::new(1, 0, 0, 0, 0, 0), true, None),
    (&["g"], 1.0, -3, Dims::new(0, 1, 0, 0, 0, 0), true, None),
    (&["s"], 1.0, 0, Dims::new(0, 0, 1, 0, 0, 0), true, None),
    (&["min"], 60.0, 0, Dims::new(0, 0, 1, 0, 0, 0), false, None),
    (&["h"], 3600.0, 0, Dims::new(0, 0, 1, 0, 0, 0), false, None),
    (&["Hz"], 1.0, 0, Dims::new(0, 0, -1, 0, 0, 0), true, None),
    (&["A"], 1.0, 0, Dims::new(0, 0, 0, 1, 0, 0), true, None),
    (&["K"], 1.0, 0, D_TEMP, true, Some(0.0)),
    (
        &["degC", "°C", "℃"],
        1.0,
        0,
        D_TEMP,
        false,
        Some(ZERO_CELSIUS),
    ),
    (
        &["degF", "°F", "℉"],
        5.0 / 9.0,
        0,
        D_TEMP,
        false,
        Some(ZERO_CELSIUS - 32.0 * 5.0 / 9.0),
    ),
    (&["N"], 1.0, 0, D_FORCE, true, None),
    (&["Pa"], 1.0, 0, D_PRESSURE, true, None),
    (&["bar"], 1.0, 5, D_PRESSURE, true, None),
    (&["J"], 1.0, 0, D_ENERGY, true, None),
    (&["W"], 1.0, 0, D_POWER, true, None),
    (&["V"], 1.0, 0, D_VOLT, true, None),
    (
        &["ohm", "Ohm", "\u{3a9}", "\u{2126}"],
        1.0,
        0,
        D_OHM,
        true,
        None,
    ),
    (&["%"], 1.0, -2, Dims::NONE, false, None),
    (
        &["deg", "°"],
        PI / 180.0,
        0,
        Dims::new(0, 0, 0, 0, 0, 1),
        false,
        None,
    ),
    (&["rad"], 1.0, 0, Dims::new(0, 0, 0, 0, 0, 1), true, None),
];

const PREFIXES: &[(&str, i32)] = &[
    ("p", -12),
    ("n", -9),
    ("u", -6),
    ("µ", -6),
    ("μ", -6),
    ("m", -3),
    ("c", -2),
    ("k", 3),
    ("M", 6),
    ("G", 9),
];

fn find_unit(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.0.contains(&name))
}

/// Factor (coeff, exp10), dimensions and absolute-temperature offset of one unit name, with an
/// optional prefix.
fn lookup(name: &str) -> Result<(f64, i32, Dims, Option<f64>), UnitError> {
    if let Some(u) = find_unit(name) {
        return Ok((u.1, u.2, u.3, u.5));
    }
    for (p, e) in PREFIXES {
        if let Some(rest) = name.strip_prefix(p) {
            if let Some(u) = find_unit(rest) {
                if u.4 {
                    // a prefixed K (mK) is still an absolute scale without offset
                    return Ok((u.1, u.2 + e, u.3, u.5));
                }
                return err(format!(
                    "the unit \"{rest}\" takes no prefix (found \"{name}\")"
                ));
            }
        }
    }
    err(format!(
        "unknown unit \"{name}\" (known: m, g, s, min, h, Hz, A, K, degC, degF, N, Pa, bar, J, W, V, ohm, %, deg, rad, with prefixes p n u µ m c k M G)"
    ))
}

/// Formats a number with up to 6 significant digits and no trailing zeros ("10.3", "1e-06").
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let ax = x.abs();
    if (1e-4..1e7).contains(&ax) {
        let digits = (5 - ax.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.digits$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        if s == "-0" {
            "0".to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.5e}");
        let (mant, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let mant = if mant.contains('.') {
            mant.trim_end_matches('0').trim_end_matches('.')
        } else {
            mant
        };
        format!("{mant}e{exp}")
    }
}

/// An SI value in a readable unit for this dimension: "68 °C", "10.3 MPa/K", "80 µΩ·cm".
pub fn format_quantity(value: f64, dim: Dimension) -> String {
    use Dimension::*;
    let (v, unit) = match dim {
        Dimensionless => (value, ""),
        Length if value.abs() < 1e-3 && value != 0.0 => (value * 1e6, "µm"),
        Length => (value * 1e3, "mm"),
        Angle => (value * 180.0 / PI, "deg"),
        Time if value.abs() < 1.0 && value != 0.0 => (value * 1e3, "ms"),
        Time => (value, "s"),
        Current => (value, "A"),
        Temperature => (value - ZERO_CELSIUS, "°C"),
        TemperatureDifference => (value, "K"),
        Force => (value, "N"),
        Stiffness => (value, "N/m"),
        Pressure if value.abs() >= 1e9 => (value * 1e-9, "GPa"),
        Pressure => (value * 1e-6, "MPa"),
        StressSlope => (value * 1e-6, "MPa/K"),
        Density => (value, "kg/m^3"),
        SpecificHeat => (value, "J/kg/K"),
        SpecificEnergy => (value * 1e-3, "kJ/kg"),
        Resistivity => (value * 1e8, "µΩ·cm"),
        TemperatureCoefficient => (value, "1/K"),
        ThermalConductivity => (value, "W/m/K"),
        HeatTransfer => (value, "W/m^2/K"),
        HeatTransferQuadratic => (value, "W/m^2/K^3"),
        ThermalC => (value, "K/A^2/s"),
        Rate => (value, "1/s"),
        Mass if value.abs() < 1.0 => (value * 1e3, "g"),
        Mass => (value, "kg"),
        Damping => (value, "N*s/m"),
        Voltage => (value, "V"),
        Resistance => (value, "Ω"),
        Power => (value, "W"),
        Speed => (value, "m/s"),
    };
    if unit.is_empty() {
        fmt_num(v)
    } else {
        format!("{} {unit}", fmt_num(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Dimension::*;

    fn si(text: &str, dim: Dimension) -> f64 {
        parse(text, dim)
            .unwrap_or_else(|e| panic!("{text}: {e}"))
            .value
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
    }

    #[test]
    fn lengths_in_every_spelling() {
        for t in [
            "100 um", "100um", "100 µm", "100 μm", "0.1 mm", "1e-4", "1e-4 m",
        ] {
            assert!(close(si(t, Length), 1e-4), "{t}");
        }
        assert!(close(si("17 mm", Length), 0.017));
        assert!(close(si("2 cm", Length), 0.02));
    }

    #[test]
    fn decimal_prefixes_scale_exactly() {
        assert_eq!(si("100 um", Length), 1e-4);
        assert_eq!(si("80 uohm cm", Resistivity), 8e-7);
        assert_eq!(si("3 %", Dimensionless), 0.03);
        assert_eq!(si("10.3 MPa/K", StressSlope), 1.03e7);
        assert_eq!(si("20 degC", Temperature), 293.15);
        assert_eq!(si("50 ms", Time), 0.05);
        assert_eq!(si("24.2 kJ/kg", SpecificEnergy), 24200.0);
    }

    #[test]
    fn angles() {
        assert!(close(si("60 deg", Angle), PI / 3.0));
        assert!(close(si("60°", Angle), PI / 3.0));
        assert!(close(si("1.2 rad", Angle), 1.2));
        assert!(close(si("1.2", Angle), 1.2));
    }

    #[test]
    fn absolute_temperatures_carry_their_offset() {
        assert!(close(si("20 degC", Temperature), 293.15));
        assert!(close(si("20 °C", Temperature), 293.15));
        assert!(close(si("293.15 K", Temperature), 293.15));
        assert!(close(si("68 degF", Temperature), 293.15));
        assert!(close(
            si("-40 degF", Temperature),
            si("-40 degC", Temperature)
        ));
        assert!(close(si("300", Temperature), 300.0));
    }

    #[test]
    fn temperatures_inside_compound_units_are_differences() {
        assert!(close(si("10.3 MPa/K", StressSlope), 1.03e7));
        assert!(close(si("10.3 MPa/degC", StressSlope), 1.03e7));
        assert!(close(si("9 Pa/degF", StressSlope), 9.0 * 9.0 / 5.0));
        assert!(close(si("5 degC", TemperatureDifference), 5.0));
    }

    #[test]
    fn absolute_temperature_needs_a_whole_unit() {
        let e = parse("20 degC*1", Temperature).unwrap_err();
        assert!(e.0.contains("single unit"), "{e}");
        assert!(parse("-300 degC", Temperature)
            .unwrap_err()
            .0
            .contains("absolute zero"));
    }

    #[test]
    fn plain_temperature_below_150_warns() {
        let p = parse("20", Temperature).unwrap();
        assert_eq!(p.value, 20.0);
        assert!(p.warning.unwrap().contains("looks like °C"));
        assert!(from_number(293.15, Temperature).unwrap().warning.is_none());
        assert!(parse("20 K", Temperature).unwrap().warning.is_none());
    }

    #[test]
    fn electrical_and_time() {
        assert!(close(si("5 A", Current), 5.0));
        assert!(close(si("500 mA", Current), 0.5));
        assert!(close(si("50 ms", Time), 0.05));
        assert!(close(si("2 min", Time), 120.0));
        assert!(close(si("1 h", Time), 3600.0));
    }

    #[test]
    fn resistivity_spellings() {
        for t in [
            "80 uohm cm",
            "80e-8 ohm*m",
            "80 µΩ·cm",
            "8e-7 Ω·m",
            "0.8 uohm*m",
        ] {
            assert!(close(si(t, Resistivity), 8e-7), "{t}");
        }
        assert!(close(si("1 Ω·m", Resistivity), 1.0));
    }

    #[test]
    fn compound_units() {
        assert!(close(si("3 %", Dimensionless), 0.03));
        assert!(close(si("3%", Dimensionless), 0.03));
        assert!(close(si("150 W/m^2/K", HeatTransfer), 150.0));
        assert!(close(si("150 W/(m^2*K)", HeatTransfer), 150.0));
        assert!(close(si("150 W/m²/K", HeatTransfer), 150.0));
        assert!(close(si("150 W m^-2 K^-1", HeatTransfer), 150.0));
        assert!(close(si("150 W/m^2 K", HeatTransfer), 150.0));
        assert!(close(si("6450 kg/m^3", Density), 6450.0));
        assert!(close(si("6.45 g/cm^3", Density), 6450.0));
        assert!(close(si("837 J/kg/K", SpecificHeat), 837.0));
        assert!(close(si("837 J/(kg*K)", SpecificHeat), 837.0));
        assert!(close(si("24.2 kJ/kg", SpecificEnergy), 24200.0));
        assert!(close(si("3000 K/A^2/s", ThermalC), 3000.0));
        assert!(close(si("1.1 1/s", Rate), 1.1));
        assert!(close(si("1.1 Hz", Rate), 1.1));
        assert!(close(si("20 g", Mass), 0.02));
        assert!(close(si("0.5 N*s/m", Damping), 0.5));
        assert!(close(si("500 N*ms/m", Damping), 0.5));
        assert!(close(si("5 V", Voltage), 5.0));
        assert!(close(si("500 mV", Voltage), 0.5));
        assert!(close(si("0.5 ohm", Resistance), 0.5));
        assert!(close(si("2 W", Power), 2.0));
        assert!(close(si("1 A*ohm", Voltage), 1.0));
        assert!(close(si("4 bar", Pressure), 4e5));
        assert!(close(si("35.9 GPa", Pressure), 3.59e10));
        assert!(close(si("4 N", Force), 4.0));
        assert!(close(si("200 N/m", Stiffness), 200.0));
        assert!(close(si("0.2 N/mm", Stiffness), 200.0));
        assert!(close(si("-0.2 N/mm", Stiffness), -200.0));
        assert!(close(si("18 W/m/K", ThermalConductivity), 18.0));
        assert!(close(si("0.01 W/m^2/K^3", HeatTransferQuadratic), 0.01));
        assert!(close(si("1e-3 1/K", TemperatureCoefficient), 1e-3));
    }

    #[test]
    fn wrong_dimension_names_both() {
        let e = parse("5 A", Length).unwrap_err();
        assert!(
            e.0.contains("expected a length (e.g. \"100 um\"), found a current"),
            "{e}"
        );
        let e = parse("3 %", Angle).unwrap_err();
        assert!(e.0.contains("expected an angle"), "{e}");
        let e = parse("60 deg", Dimensionless).unwrap_err();
        assert!(e.0.contains("found an angle"), "{e}");
        let e = parse("5 kg*m", Length).unwrap_err();
        assert!(e.0.contains("found a quantity in kg·m"), "{e}");
    }

    #[test]
    fn non_finite_and_garbage_are_rejected() {
        for t in ["nan", "NaN", "inf", "-inf", "infinity", "nan um"] {
            let e = parse(t, Length).unwrap_err();
            assert!(e.0.contains("finite"), "{t}: {e}");
        }
        assert!(from_number(f64::NAN, Length).unwrap_err().0.contains("NaN"));
        assert!(from_number(f64::INFINITY, Length)
            .unwrap_err()
            .0
            .contains("infinity"));
        assert!(parse("1e400 m", Length).is_err());
        assert!(parse("1e300 GPa*GPa", Dimension::Pressure).is_err());
        assert!(parse("", Length).is_err());
        assert!(parse("abc", Length).is_err());
        assert!(parse("5 furlongs", Length)
            .unwrap_err()
            .0
            .contains("unknown unit"));
        assert!(parse("5 (m", Length).is_err());
        assert!(parse("5 m^", Length).is_err());
        assert!(parse("5 kmin", Time).unwrap_err().0.contains("no prefix"));
        assert!(parse("5 m)", Length).is_err());
        assert!(parse("5 2 m", Length).is_err());
    }

    #[test]
    fn formatting_round_trips_readably() {
        assert_eq!(format_quantity(341.15, Temperature), "68 °C");
        assert_eq!(format_quantity(1.03e7, StressSlope), "10.3 MPa/K");
        assert_eq!(format_quantity(8e-7, Resistivity), "80 µΩ·cm");
        assert_eq!(format_quantity(3.59e10, Pressure), "35.9 GPa");
        assert_eq!(format_quantity(1e-4, Length), "100 µm");
        assert_eq!(fmt_num(1e-6), "1e-6");
        assert_eq!(fmt_num(0.04), "0.04");
        assert_eq!(fmt_num(6450.0), "6450");
    }

    #[test]
    fn exponents_are_checked_not_saturated() {
        // m^100 m^100 / m^100 / m^26 must not saturate to m^1 and be taken for a length
        let e = parse("0.00015 m^100 m^100/m^100/m^26", Length).unwrap_err();
        assert!(e.0.contains("exponent beyond"), "{e}");
        assert!(parse("1 m^13", Length).is_err());
        assert!(parse("1 m^7 m^7/m^13", Length).is_err());
        assert!(close(si("1 m^12/m^11", Length), 1.0));
        assert!(close(si("150 W/m^2/K", HeatTransfer), 150.0));
    }

    #[test]
    fn nesting_and_length_are_bounded() {
        // 100 000 nested parentheses must not overflow the stack (an abort)
        let deep = format!("1 {}m{}", "(".repeat(100_000), ")".repeat(100_000));
        let e = parse(&deep, Length).unwrap_err();
        assert!(e.0.contains("characters long"), "{e}");
        let nested = format!("1 {}m{}", "(".repeat(9), ")".repeat(9));
        let e = parse(&nested, Length).unwrap_err();
        assert!(e.0.contains("nested deeper than 8"), "{e}");
        let ok = format!("1 {}m{}", "(".repeat(8), ")".repeat(8));
        assert!(close(si(&ok, Length), 1.0));
    }
}
