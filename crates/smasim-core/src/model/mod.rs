//! Pure physics: no I/O, no configuration knowledge. SI units throughout.
pub mod actuator;
pub mod comparison;
pub mod constitutive;
pub mod drive;
pub mod geometry;
pub mod load;
pub mod material;
pub mod phase;
pub mod thermal;
