//! `smasim validate` (issue 16): the shipped preset against Dynalloy's wire table and published
//! isobaric cycles of Flexinol LT, every row within its stated tolerance.
use smasim::validate::{validate, Tolerance, DATASHEET};

#[test]
fn every_validation_row_is_within_its_tolerance() {
    let v = validate().unwrap();
    // four datasheet quantities per wire, and the isobaric rows at five stresses
    assert_eq!(
        v.rows.iter().filter(|r| r.group == "datasheet").count(),
        4 * DATASHEET.len()
    );
    assert!(v.rows.iter().filter(|r| r.group == "isobaric").count() >= 10);
    for r in &v.rows {
        assert!(r.model.is_finite() && r.data.is_finite(), "{r:?}");
        let width = match r.tolerance {
            Tolerance::Relative(x) | Tolerance::Absolute(x) => x,
            Tolerance::Window(l, h) => h - l,
        };
        assert!(width.is_finite() && width > 0.0, "{r:?}");
        assert!(r.low <= r.data.min(r.high) && r.high >= r.low, "{r:?}");
        assert!(
            r.pass,
            "{} {} {}: model {} against {} ({})",
            r.group,
            r.case,
            r.quantity,
            r.model,
            r.data,
            r.tolerance_text()
        );
    }
    assert!(v.passed());
}

#[test]
fn the_isobaric_rows_use_the_published_lines_and_the_datasheet_rows_its_table() {
    // the reference values are the published ones, not the preset's: A50 = 77.7 °C + σ/8.1 MPa/K
    let (a50, m50) = smasim::validate::isobaric_midpoints(100e6);
    assert!((a50 - (273.15 + 77.7 + 100.0 / 8.1)).abs() < 1e-9);
    assert!((m50 - (273.15 + 56.0 + 100.0 / 7.5)).abs() < 1e-9);
    // the datasheet's pull at 172 MPa is the stress times the inch diameter's area, within 3 %
    for (d, _, pull_kg, _, _) in DATASHEET {
        let f = 172e6 * std::f64::consts::PI * d * d / 4.0 / 9.80665;
        assert!((f / pull_kg - 1.0).abs() < 0.03, "{d}: {f} kg vs {pull_kg}");
    }
}
