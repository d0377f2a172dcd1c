//! What a configuration key is ([`KeyDoc`]: its kind, unit, default, meaning, the kinds it applies
//! to and its limits), and the [`keys!`] macro that declares every key of [`super::schema`] in one
//! line each, with the [`super::Param`] handles of the numeric ones.

use crate::units::Dimension;

/// What a key holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyKind {
    /// A whole number (a TOML integer; `12.0` is accepted, `2.5` is not).
    Integer,
    /// A number in SI or a string with a unit, of this dimension.
    Quantity(Dimension),
    /// One of these names.
    Text(&'static [&'static str]),
    /// A file path, relative to the configuration file's directory.
    Path,
    /// An array of `[time, current]` pairs.
    Points,
    /// `true` or `false`.
    Bool,
    /// A quantity in the units of `[control] measure` (m, N, K, Ω, or m for a calibrated
    /// resistance); `true`: a difference (a temperature difference for measure = "temperature").
    Measured(bool),
    /// An array of `[time, value]` pairs, the value in the units of `[control] measure`.
    Series,
}

/// The declaration of one key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyDoc {
    /// Dotted path, `table.name` (the text of its [`Key`]).
    pub key: &'static str,
    pub kind: KeyKind,
    /// SI unit a plain number is taken in ("" when none).
    pub unit: &'static str,
    /// Default as written in a file ("" when required or none); for an antagonist key that copies
    /// the main actuator's, the key it copies.
    pub default: &'static str,
    /// One-line meaning.
    pub doc: &'static str,
    /// The kinds of its table's `kind` key it applies to (`["woven"]` for `[actuator] disks`); empty:
    /// every kind (or a table without kinds). A key set for another kind is an error.
    pub applies: &'static [&'static str],
    /// The accepted magnitude (for an integer key, the accepted range); None: unbounded.
    pub limits: Option<Limits>,
    /// Its words on an axis or in a column when its last name alone would be unclear
    /// (`[actuator] length` is not the fibre's); None: the last name in words.
    pub label: Option<&'static str>,
    /// A dimensionless value shown in % (a strain, a duty cycle).
    pub percent: bool,
}

/// The accepted magnitude of a numeric key, SI: a value that passes its sign and order checks
/// must also lie here, so that no key alone can make the first evaluation non-finite or the work
/// unbounded (`ambient = "1e6 degC"`, `density = 1e-308`, `notch_diameter = 1e308`).
/// The bounds are far outside any real NiTi actuator and far inside what f64 arithmetic survives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Smallest accepted magnitude of a non-zero value (0: none).
    pub min: f64,
    /// Largest accepted magnitude.
    pub max: f64,
}

impl KeyDoc {
    /// Whether the key applies to `kind` of its table.
    pub fn applies_to(&self, kind: &str) -> bool {
        self.applies.is_empty() || self.applies.contains(&kind)
    }
}

/// The SI unit a plain number of `kind` is taken in.
pub(crate) const fn unit_of(kind: KeyKind) -> &'static str {
    match kind {
        KeyKind::Quantity(d) => d.si_unit(),
        _ => "",
    }
}

/// The dimension of a numeric key's value.
pub(crate) const fn dimension_of(kind: KeyKind) -> Dimension {
    match kind {
        KeyKind::Quantity(d) => d,
        _ => Dimension::Dimensionless,
    }
}

/// `$x` when given, else `$default` (for the optional parts of a [`keys!`] line).
macro_rules! given_or {
    ($x:expr; $default:expr) => {
        $x
    };
    (; $default:expr) => {
        $default
    };
}
pub(crate) use given_or;

/// The handle of one declared key, `key::drive::source_resistance`: its dotted text (what a file,
/// `--set` and messages spell), and for a key of a table the antagonist copies (`[actuator]`,
/// `[electrical]`, `[drive]`) the key of the antagonist's copy. Every handle is made by [`keys!`]
/// from the key's declaration, so a misspelt key does not compile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Key {
    text: &'static str,
    copy: Option<&'static str>,
}

impl Key {
    /// A declared key (what [`keys!`] writes; not for other code).
    #[doc(hidden)]
    pub const fn declared(text: &'static str, copy: Option<&'static str>) -> Key {
        Key { text, copy }
    }

    /// The dotted key (`table.name`).
    pub const fn as_str(self) -> &'static str {
        self.text
    }

    /// Its table (`drive`).
    pub fn table(self) -> &'static str {
        self.text.split_once('.').map_or(self.text, |(t, _)| t)
    }

    /// Its name within the table (`source_resistance`).
    pub fn name(self) -> &'static str {
        self.text.split_once('.').map_or(self.text, |(_, n)| n)
    }

    /// The antagonist's copy of this key (`[antagonist]`'s for a key of `[actuator]` or
    /// `[electrical]`, `[antagonist_drive]`'s for one of `[drive]`); None for a key it has no copy of.
    pub const fn antagonist(self) -> Option<Key> {
        match self.copy {
            Some(text) => Some(Key { text, copy: None }),
            None => None,
        }
    }
}

impl std::ops::Deref for Key {
    type Target = str;
    fn deref(&self) -> &str {
        self.text
    }
}

impl AsRef<str> for Key {
    fn as_ref(&self) -> &str {
        self.text
    }
}

impl std::fmt::Display for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.text)
    }
}

impl From<Key> for String {
    fn from(k: Key) -> String {
        k.text.to_string()
    }
}

impl PartialEq<str> for Key {
    fn eq(&self, other: &str) -> bool {
        self.text == other
    }
}

impl PartialEq<&str> for Key {
    fn eq(&self, other: &&str) -> bool {
        self.text == *other
    }
}

/// The handles of one table's keys, `pub mod TABLE { pub const NAME: Key = …; }` (for [`keys!`]),
/// each with the key of its copy when `[COPY]` names the table the antagonist copies it into.
macro_rules! table_keys {
    ($table:ident [] $($field:ident)*) => {
        $crate::config::keydoc::table_keys!(@module $table $($field (None))*);
    };
    ($table:ident [$copy:ident] $($field:ident)*) => {
        $crate::config::keydoc::table_keys!(
            @module $table
            $($field (Some(concat!(stringify!($copy), ".", stringify!($field)))))*
        );
    };
    (@module $table:ident $($field:ident $copy:tt)*) => {
        #[doc = concat!("The keys of `[", stringify!($table), "]`.")]
        #[allow(non_upper_case_globals)]
        pub mod $table {
            use $crate::config::keydoc::Key;
            $(
                #[doc = concat!("`", stringify!($table), ".", stringify!($field), "`")]
                pub const $field: Key =
                    Key::declared(concat!(stringify!($table), ".", stringify!($field)), $copy);
            )*
        }
    };
}
pub(crate) use table_keys;

/// Declares every key, grouped by table, one line each:
///
/// ```text
/// [table]                     (or [table => copy]: the antagonist's table `copy` repeats its keys)
/// name => KIND, default "TEXT" [, for &["kind", …]] [, within(MIN, MAX)]
///     [, param Handle = |s| FIELD ACCESS] [, label "WORDS"] [, in_percent], doc "MEANING";
/// ```
///
/// It makes `BASE` (the [`KeyDoc`]s of every table but the generated antagonist copies), the
/// module `key` of the [`Key`] handles (`key::drive::source_resistance`, and `key::ALL` in the
/// order of `BASE`), and the `Param` enum of the keys with a `param`: its `ALL`, `key`,
/// `dimension` and the field it is in a scenario (`slot`, an `Option<&mut f64>`: None when the
/// field is not in that scenario).
macro_rules! keys {
    ($(
        [$table:ident $(=> $copy:ident)?]
        $(
            $field:ident => $kind:expr, default $default:expr
            $(, for $kinds:expr)?
            $(, within($lo:expr, $hi:expr))?
            $(, param $param:ident = |$s:ident| $slot:expr)?
            $(, label $label:literal)?
            $(, in_percent $($percent:ident)?)?
            , doc $doc:literal;
        )*
    )*) => {
        /// The keys of every table except the generated `[antagonist]` and `[antagonist_drive]`.
        pub(crate) const BASE: &[KeyDoc] = &[$($(
            KeyDoc {
                key: concat!(stringify!($table), ".", stringify!($field)),
                kind: $kind,
                unit: $crate::config::keydoc::unit_of($kind),
                default: $default,
                doc: $doc,
                applies: $crate::config::keydoc::given_or!($($kinds)?; &[]),
                limits: $crate::config::keydoc::given_or!(
                    $(Some(Limits { min: $lo, max: $hi }))?; None
                ),
                label: $crate::config::keydoc::given_or!($(Some($label))?; None),
                percent: $crate::config::keydoc::given_or!($(true $($percent)?)?; false),
            },
        )*)*];

        /// The handle of every declared key, `key::TABLE::NAME` (the antagonist's copies are
        /// [`Key::antagonist`] of the keys they copy).
        pub mod key {
            use $crate::config::keydoc::Key;
            $($crate::config::keydoc::table_keys!($table [$($copy)?] $($field)*);)*

            /// Every declared key, in the order of the declarations.
            pub const ALL: &[Key] = &[$($($table::$field,)*)*];
        }

        /// A numeric scenario parameter that a sweep, an optimiser or a fit varies:
        /// `Param::AusteniteStart.set(&mut scenario, 330.0)` with no strings, re-validated like a
        /// configured value; each is declared with its configuration key.
        ///
        /// A parameter is the field as stored: setting a fibre diameter keeps the memorized length
        /// (so the prestrain), setting the ambient keeps the heat-transfer model. Geometry that the
        /// memorized length is derived from (gap, notch circle, wire length) is not a handle:
        /// change it through the configuration (`--set`), which derives the memorized length again.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Param {
            $($($(#[doc = $doc] $param,)?)*)*
        }

        impl Param {
            /// Every parameter, in the order of the configuration keys.
            pub const ALL: &'static [Param] = &[$($($(Param::$param,)?)*)*];

            /// The configuration key's handle.
            pub const fn handle(self) -> Key {
                match self {
                    $($($(Param::$param => key::$table::$field,)?)*)*
                }
            }

            /// The configuration key (`table.name`).
            pub const fn key(self) -> &'static str {
                self.handle().as_str()
            }

            /// The parameter of a configuration key, if it is one.
            pub fn from_key(key: &str) -> Option<Param> {
                Param::ALL.iter().copied().find(|p| p.key() == key)
            }

            /// The dimension of the value (SI: K, m, A, …).
            pub const fn dimension(self) -> Dimension {
                match self {
                    $($($(Param::$param => $crate::config::keydoc::dimension_of($kind),)?)*)*
                }
            }

            /// The field this parameter is, in `scenario` (None: not in this scenario).
            pub(crate) fn slot(self, scenario: &mut Scenario) -> Option<&mut f64> {
                match self {
                    $($($(Param::$param => {
                        let $s = scenario;
                        $slot
                    })?)*)*
                }
            }
        }
    };
}
pub(crate) use keys;

/// The value kind in words, for the reference page and messages.
pub(crate) fn kind_text(kind: KeyKind) -> String {
    use KeyKind::*;
    match kind {
        Integer => "integer".into(),
        Quantity(d) => d
            .name()
            .trim_start_matches("a ")
            .trim_start_matches("an ")
            .into(),
        Text(names) => names
            .iter()
            .map(|n| format!("`\"{n}\"`"))
            .collect::<Vec<_>>()
            .join(", "),
        Path => "path".into(),
        Points => "array of [time, current]".into(),
        Bool => "boolean".into(),
        Measured(false) => "measured".into(),
        Measured(true) => "measured (difference)".into(),
        Series => "array of [time, value]".into(),
    }
}

#[cfg(test)]
mod tests {
    use crate::config::key_doc;
    use crate::model::thermal::ZERO_CELSIUS;
    use crate::scenario::SimulationSettings;

    #[test]
    fn declared_defaults_are_the_models_defaults() {
        let v = |k: &str| key_doc(k).unwrap().default_value();
        // the core's own defaults, for scenarios built without a configuration
        let d = SimulationSettings::default();
        assert_eq!(v("simulation.duration"), Some(d.duration));
        assert_eq!(v("simulation.output_interval"), Some(d.output_interval));
        assert_eq!(v("simulation.rtol"), Some(d.rtol));
        assert_eq!(v("simulation.atol_temperature"), Some(d.atol_temperature));
        assert_eq!(v("simulation.max_temperature"), Some(d.max_temperature));
        assert_eq!(v("simulation.max_steps"), Some(d.max_steps as f64));
        assert_eq!(
            v("simulation.axial_nodes"),
            Some(crate::scenario::DEFAULT_AXIAL_NODES as f64)
        );
        assert_eq!(
            v("control.max_temperature"),
            Some(crate::control::DEFAULT_MAX_TEMPERATURE)
        );
        // by hand: 20 °C, 1 kHz, 10 kHz, 50 %
        assert_eq!(v("environment.ambient"), Some(ZERO_CELSIUS + 20.0));
        assert_eq!(v("control.rate"), Some(1e3));
        assert_eq!(v("control.carrier"), Some(1e4));
        assert_eq!(v("control.duty"), Some(0.5));
        assert_eq!(v("drive.source_resistance"), Some(0.0));
        assert_eq!(v("electrical.paths"), Some(1.0));
        assert_eq!(v("control.noise"), Some(0.0));
        // an antagonist key's default is the one of the key it copies
        assert_eq!(v("antagonist.disk_thickness"), Some(0.0));
        assert_eq!(v("antagonist_drive.start"), Some(0.0));
        // required, or a default in words
        assert_eq!(v("actuator.fiber_diameter"), None);
        assert_eq!(v("actuator.spring_stiffness"), None);
        assert_eq!(v("simulation.kappa"), None);
        assert_eq!(v("actuator.end_temperature"), None);
        assert_eq!(
            key_doc("control.anti_windup").unwrap().default_flag(),
            Some(true)
        );
        assert_eq!(
            key_doc("control.antagonistic").unwrap().default_flag(),
            None
        );
    }
}
