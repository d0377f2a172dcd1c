//! `[actuator]` (or `[wire]`) and `[antagonist]`: the woven or wire geometry, its memorized length,
//! the cell springs and the electrical paths.

use super::super::Raw;
use super::{ActuatorKeys, ConfigError, Side, B};
use crate::config::key;
use crate::model::actuator::ActuatorSpec;
use crate::model::geometry::{Geometry, GeometryError, Memory, Wire, Woven};
use crate::model::load::CellSprings;
use crate::model::material::Material;
use crate::units::{fmt_num, format_quantity, Dimension};
use std::f64::consts::PI;

impl<'a> B<'a> {
    pub(super) fn actuator(
        &mut self,
        side: Side,
        material: &Material,
    ) -> Result<ActuatorSpec, ConfigError> {
        let k = self.actuator_keys(side)?;
        self.check_applies(k.table, &k.kind_src, k.kind)?;
        let (geometry, rest_strain, memory) = match k.kind {
            "woven" => self.woven(&k)?,
            _ => self.wire(&k)?,
        };
        self.rest_strain(&k, rest_strain, memory, material)?;
        // cell springs (woven only; check_applies has rejected them on wires)
        let springs = if k.kind == "woven" {
            let stiffness = self.q(&k.src(key::actuator::spring_stiffness))?;
            let preload = self.q(&k.src(key::actuator::spring_preload))?;
            (stiffness.is_some() || preload.is_some()).then(|| CellSprings {
                stiffness: stiffness.unwrap_or(0.0),
                preload: preload.unwrap_or(0.0),
            })
        } else {
            None
        };
        // electrical paths
        let own_paths = Side::Antagonist.key(key::electrical::paths);
        let paths_key: &str = match side {
            Side::Antagonist if !k.copy || self.is_set(&own_paths) => &own_paths,
            _ => &key::electrical::paths,
        };
        let paths = self.int_def(paths_key)? as u32;
        let spec = ActuatorSpec {
            geometry,
            paths,
            springs,
        };
        spec.validate().map_err(|e| {
            self.located(&e, |f| match f {
                "paths" => paths_key.to_string(),
                "prestrain" => k.prestrain.to_string(),
                _ => k.src_of(f),
            })
        })?;
        Ok(spec)
    }

    /// Where the keys of the main actuator or the antagonist come from.
    pub(super) fn actuator_keys(&self, side: Side) -> Result<ActuatorKeys<'a>, ConfigError> {
        let main_kind = self.text(&key::actuator::kind)?;
        let kind_key = side.key(key::actuator::kind);
        let table = kind_key.table();
        let kind = if side == Side::Antagonist && self.is_set(&kind_key) {
            self.text(&kind_key)?
        } else {
            main_kind
        };
        // the antagonist copies unset keys from the main actuator when it is of the same kind
        let copy = side == Side::Antagonist && kind == main_kind;
        let kind_src = if side == Side::Antagonist && !self.is_set(&kind_key) {
            key::actuator::kind
        } else {
            kind_key
        };
        let (prestrain, free_stroke) = (key::actuator::prestrain, key::actuator::free_stroke);
        let own_memory =
            !copy || self.is_set(&side.key(prestrain)) || self.is_set(&side.key(free_stroke));
        let mem_side = if own_memory { side } else { Side::Main };
        Ok(ActuatorKeys {
            cfg: self.cfg,
            side,
            table,
            kind,
            kind_src,
            copy,
            prestrain: mem_side.key(prestrain),
            free_stroke: mem_side.key(free_stroke),
        })
    }

    /// The error of a geometry's constructor, at the key it is about.
    pub(super) fn geometry_error(
        &self,
        k: &ActuatorKeys,
        e: GeometryError,
        disks_key: &str,
    ) -> ConfigError {
        match e {
            GeometryError::FreeStrokeTooLarge { stroke_m, max_m } => self.err(
                &k.free_stroke,
                format!(
                    "a free stroke of {} is too large for the geometry: it must be below {} (where the gaps close)",
                    format_quantity(stroke_m, Dimension::Length),
                    format_quantity(max_m, Dimension::Length)
                ),
            ),
            GeometryError::BadPrestrain(p) => self.err(
                &k.prestrain,
                format!("expected a prestrain in (-50 %, 50 %), found {}", fmt_num(p)),
            ),
            GeometryError::TautAtContact { prestrain, max } => self.err(
                &k.prestrain,
                format!(
                    "a prestrain of {} leaves the fibres taut even with the disks touching: it must be below {}",
                    fmt_num(prestrain),
                    fmt_num(max)
                ),
            ),
            GeometryError::Disks(m) => self.err(disks_key, m),
        }
    }

    pub(super) fn required_int(
        &self,
        key: &str,
        ctx: &str,
        example: u32,
    ) -> Result<u32, ConfigError> {
        Ok(self
            .int(key)?
            .ok_or_else(|| self.err(key, format!("is required {ctx} (e.g. {key} = {example})")))?
            as u32)
    }

    /// A woven actuator's geometry, the fibre strain at rest, and how its memorized length was given.
    pub(super) fn woven(
        &mut self,
        k: &ActuatorKeys,
    ) -> Result<(Geometry, f64, Memory), ConfigError> {
        let ctx = format!("for a woven actuator ({} = \"woven\")", k.kind_src);
        let kd = k.src(key::actuator::fiber_diameter);
        let d_f = self.q_req(&kd, &ctx)?;
        let d_f = self.positive(&kd, d_f)?;
        let disks_key = k.src(key::actuator::disks);
        let disks = self.required_int(&disks_key, &ctx, 8)?;
        let notches = self.required_int(&k.src(key::actuator::notches), &ctx, 6)?;
        let bk = k.src(key::actuator::offset_angle);
        let beta = self.q_req(&bk, &ctx)?;
        if !(beta > 0.0 && beta <= PI * (1.0 + 1e-12)) {
            let hint = match self.cfg.entry(&bk).map(|e| &e.value) {
                Some(Raw::Int(_) | Raw::Float(_)) => {
                    " (plain numbers are radians: write \"60 deg\")"
                }
                _ => "",
            };
            return Err(self.err(
                &bk,
                format!(
                    "expected an angle in (0, 180 deg], found {}{hint}",
                    self.found(&bk, beta)
                ),
            ));
        }
        let beta = beta.min(PI);
        let dk = k.src(key::actuator::notch_diameter);
        let dn = self.q_req(&dk, &ctx)?;
        let dn = self.positive(&dk, dn)?;
        let tk = k.src(key::actuator::disk_thickness);
        let t = self.q_def(&tk)?;
        let t = self.non_negative(&tk, t)?;
        let gap = self.rest_gap(k, disks, t, &ctx)?;
        let memory = self.memory(&k.prestrain, &k.free_stroke)?;
        let w = Woven::new(d_f, disks, notches, beta, dn, t, gap, memory)
            .map_err(|e| self.geometry_error(k, e, &disks_key))?;
        let rest = w.segment_length_at_gap(w.rest_gap) / w.memorized_fiber_length - 1.0;
        self.diameter_warning(&kd, d_f);
        Ok((Geometry::Woven(w), rest, memory))
    }

    /// The rest state of a woven actuator: a gap, or the overall length with the gap derived from it.
    pub(super) fn rest_gap(
        &mut self,
        k: &ActuatorKeys,
        disks: u32,
        t: f64,
        ctx: &str,
    ) -> Result<f64, ConfigError> {
        let gk = k.src(key::actuator::gap);
        let lk = k.src(key::actuator::length);
        if !self.is_set(&lk) {
            let gap = self.q_req(&gk, &format!("{ctx} (or {lk})"))?;
            return self.positive(&gk, gap);
        }
        if self.is_set(&gk) {
            return Err(self.err(
                &lk,
                format!("give {gk} or {lk} for a woven actuator, not both"),
            ));
        }
        let l = self.q_req(&lk, ctx)?;
        let l = self.positive(&lk, l)?;
        let gap = (l - disks as f64 * t) / (disks as f64 - 1.0);
        if gap <= 0.0 {
            return Err(self.err(
                &lk,
                format!(
                    "{} leaves no gap between {disks} disks {} thick",
                    format_quantity(l, Dimension::Length),
                    format_quantity(t, Dimension::Length)
                ),
            ));
        }
        Ok(gap)
    }

    /// A wire actuator's geometry, the fibre strain at rest, and how its memorized length was given.
    pub(super) fn wire(
        &mut self,
        k: &ActuatorKeys,
    ) -> Result<(Geometry, f64, Memory), ConfigError> {
        let ctx = format!("for a wire actuator ({} = \"wire\")", k.kind_src);
        let kd = k.src(key::actuator::diameter);
        let d = self.q_req(&kd, &ctx)?;
        let d = self.positive(&kd, d)?;
        let lk = k.src(key::actuator::length);
        let l = self.q_req(&lk, &ctx)?;
        let l = self.positive(&lk, l)?;
        let count = self.int_def(&k.src(key::actuator::count))? as u32;
        let memory = self.memory(&k.prestrain, &k.free_stroke)?;
        let w = Wire::new(d, count, l, memory).map_err(|e| self.geometry_error(k, e, &lk))?;
        let rest = w.rest_length / w.memorized_length - 1.0;
        self.diameter_warning(&kd, d);
        Ok((Geometry::Wire(w), rest, memory))
    }

    /// A free stroke must give a prestrain in (-50 %, 50 %); above 4 % is a warning.
    pub(super) fn rest_strain(
        &mut self,
        k: &ActuatorKeys,
        rest_strain: f64,
        memory: Memory,
        material: &Material,
    ) -> Result<(), ConfigError> {
        if let Memory::FreeStroke(_) = memory {
            if !(rest_strain > -0.5 && rest_strain < 0.5) {
                return Err(self.err(
                    &k.free_stroke,
                    format!(
                        "this free stroke gives a fibre prestrain of {} %, outside (-50 %, 50 %)",
                        fmt_num(rest_strain * 100.0)
                    ),
                ));
            }
        }
        let strain_key = if matches!(memory, Memory::Prestrain(_)) {
            &k.prestrain
        } else {
            &k.free_stroke
        };
        // above 4 %, not at it (a "4 %" prestrain is 0.04 to the last bit or within rounding of it)
        if rest_strain > 0.04 * (1.0 + 1e-9) {
            self.warn(
                strain_key,
                format!(
                    "the fibres are prestrained {} % at rest, above 4 % (the transformation strain is {} %; 3.5 % is suggested for long life)",
                    fmt_num(rest_strain * 100.0),
                    fmt_num(material.transformation_strain * 100.0)
                ),
            );
        }
        Ok(())
    }

    /// The memorized length: exactly one of prestrain (in (-50 %, 50 %)) and free stroke.
    pub(super) fn memory(&mut self, pk: &str, fk: &str) -> Result<Memory, ConfigError> {
        Ok(match (self.q(pk)?, self.q(fk)?) {
            (Some(_), Some(_)) => {
                return Err(self.err(
                    fk,
                    format!("both {pk} and {fk} are set: give exactly one of them"),
                ))
            }
            (None, None) => {
                return Err(self.err(
                    pk,
                    format!(
                        "the actuator needs {pk} or {fk} (exactly one; e.g. prestrain = \"3 %\")"
                    ),
                ))
            }
            (Some(e), None) => {
                if !(e > -0.5 && e < 0.5) {
                    return Err(self.err(
                        pk,
                        format!(
                            "expected a prestrain in (-50 %, 50 %), found {}",
                            self.found(pk, e)
                        ),
                    ));
                }
                Memory::Prestrain(e)
            }
            (None, Some(s)) => Memory::FreeStroke(s),
        })
    }

    pub(super) fn diameter_warning(&mut self, key: &str, d: f64) {
        if !(20e-6..=0.6e-3).contains(&d) {
            self.warn(
                key,
                format!(
                    "a fibre diameter of {} is outside the catalogue range 25–510 µm (plain numbers are metres)",
                    format_quantity(d, Dimension::Length)
                ),
            );
        }
    }
}
