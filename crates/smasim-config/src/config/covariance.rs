//! The `[fit]` table of a configuration fragment (`--with FILE`): the fitted keys in order and
//! their covariance, which `simulate --samples` draws from.

use super::ConfigError;

/// The `[fit]` table of a fragment: the keys in order and their covariance (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct FitCovariance {
    /// The fragment file.
    pub file: String,
    pub keys: Vec<String>,
    pub covariance: Vec<Vec<f64>>,
}

/// Reads the `[fit]` table of a fragment (the text holds only the `[fit]` tables, on their own
/// lines): `keys` and `[fit.covariance]` rows, square and symmetric.
pub fn parse_fit_table(file: &str, text: &str) -> Result<FitCovariance, ConfigError> {
    // the text keeps the fragment's line numbering: a key is found on its line for the message
    let lines: Vec<&str> = text.lines().collect();
    let header = lines
        .iter()
        .position(|l| l.trim_start().starts_with("[fit.covariance]"));
    let fail = |key: Option<&str>, message: String| ConfigError {
        file: file.to_string(),
        line: key_line(&lines, header, key),
        key: key.map(str::to_string),
        message,
    };
    let table: toml::Table = toml::from_str(text)
        .map_err(|e| fail(None, format!("the [fit] table: {}", e.message())))?;
    let fit = table
        .get("fit")
        .and_then(|v| v.as_table())
        .ok_or_else(|| fail(Some("fit"), "expected a table [fit]".into()))?;
    let keys: Vec<String> = match fit.get("keys") {
        Some(toml::Value::Array(a)) => a
            .iter()
            .map(|v| {
                v.as_str()
                    .map(str::to_string)
                    .ok_or_else(|| fail(Some("fit.keys"), "expected an array of key names".into()))
            })
            .collect::<Result<_, _>>()?,
        _ => {
            return Err(fail(
                Some("fit.keys"),
                "expected an array of the fitted keys".into(),
            ))
        }
    };
    let cov_t = match fit.get("covariance") {
        Some(toml::Value::Table(t)) => t,
        _ => {
            return Ok(FitCovariance {
                file: file.to_string(),
                keys,
                covariance: Vec::new(),
            })
        }
    };
    let covariance = covariance_rows(cov_t, &keys, &fail)?;
    check_symmetric(&covariance, &fail)?;
    if let Err((k, why)) = positive_semidefinite(&covariance) {
        return Err(fail(
            Some(&format!("fit.covariance.\"{}\"", keys[k])),
            format!(
                "the covariance is not positive semi-definite: {why} (a covariance of fitted keys \
                 gives every combination of them a variance of at least 0)",
            ),
        ));
    }
    Ok(FitCovariance {
        file: file.to_string(),
        keys,
        covariance,
    })
}

/// The 1-based line of `key` in the fragment's `lines` (`header` is the index of the
/// `[fit.covariance]` line): a covariance row is looked for below that header, under any of its
/// quotings; another key by its last segment.
fn key_line(lines: &[&str], header: Option<usize>, key: Option<&str>) -> Option<usize> {
    let key = key?;
    if let Some(row) = key.strip_prefix("fit.covariance.") {
        let start = header?;
        let bare = row.trim_matches('"');
        return lines[start..]
            .iter()
            .position(|l| {
                let l = l.trim_start();
                [row.to_string(), format!("'{bare}'"), bare.to_string()]
                    .iter()
                    .any(|k| {
                        l.strip_prefix(k.as_str())
                            .is_some_and(|r| r.trim_start().starts_with('='))
                    })
            })
            .map(|i| start + i + 1);
    }
    if key == "fit.covariance" {
        return header.map(|i| i + 1);
    }
    let leaf = key.rsplit('.').next()?;
    lines
        .iter()
        .position(|l| l.trim_start().starts_with(leaf))
        .map(|i| i + 1)
}

/// The rows of `[fit.covariance]` in the order of `keys`: one per key, each of one finite number
/// per key.
fn covariance_rows(
    cov_t: &toml::Table,
    keys: &[String],
    fail: &impl Fn(Option<&str>, String) -> ConfigError,
) -> Result<Vec<Vec<f64>>, ConfigError> {
    let mut covariance = Vec::new();
    for k in keys {
        let key = format!("fit.covariance.\"{k}\"");
        let row = cov_t.get(k).and_then(|v| v.as_array()).ok_or_else(|| {
            fail(
                Some(&key),
                "expected a row of the covariance for every key in fit.keys".into(),
            )
        })?;
        let row: Vec<f64> = row
            .iter()
            .map(|v| {
                v.as_float()
                    .or_else(|| v.as_integer().map(|i| i as f64))
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| fail(Some(&key), "expected finite numbers".into()))
            })
            .collect::<Result<_, _>>()?;
        if row.len() != keys.len() {
            return Err(fail(
                Some(&key),
                format!(
                    "expected {} numbers (one per key in fit.keys), found {}",
                    keys.len(),
                    row.len()
                ),
            ));
        }
        covariance.push(row);
    }
    Ok(covariance)
}

/// Refuses a covariance whose entries across the diagonal differ beyond rounding.
#[allow(clippy::needless_range_loop)] // a symmetric matrix reads best by index
fn check_symmetric(
    covariance: &[Vec<f64>],
    fail: &impl Fn(Option<&str>, String) -> ConfigError,
) -> Result<(), ConfigError> {
    for i in 0..covariance.len() {
        for j in 0..i {
            let (a, b) = (covariance[i][j], covariance[j][i]);
            if (a - b).abs() > 1e-9 * (a.abs() + b.abs()) {
                return Err(fail(
                    Some("fit.covariance"),
                    "the covariance is not symmetric".into(),
                ));
            }
        }
    }
    Ok(())
}

/// Checks that a symmetric matrix is positive semi-definite, by Cholesky factorisation of its
/// correlation matrix R = D^-1/2 Σ D^-1/2 (scale-free: the keys' variances differ by 20 decades);
/// a pivot below −1e-9 is a negative eigenvalue beyond rounding. The error names the row and why.
#[allow(clippy::needless_range_loop)] // the textbook's index form
fn positive_semidefinite(a: &[Vec<f64>]) -> Result<(), (usize, String)> {
    let n = a.len();
    for i in 0..n {
        if a[i][i] < 0.0 {
            return Err((i, format!("its variance {} is negative", a[i][i])));
        }
        for j in 0..n {
            if a[i][i] == 0.0 && a[i][j] != 0.0 {
                return Err((
                    i,
                    "its variance is 0 while its covariance with another key is not".into(),
                ));
            }
        }
    }
    let scale: Vec<f64> = (0..n)
        .map(|i| {
            if a[i][i] > 0.0 {
                1.0 / a[i][i].sqrt()
            } else {
                0.0
            }
        })
        .collect();
    let r = |i: usize, j: usize| a[i][j] * scale[i] * scale[j];
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = r(i, i) - s;
                if d < -1e-9 {
                    return Err((
                        i,
                        "its row with the rows before it implies a negative variance (a correlation \
                         beyond ±1)"
                            .into(),
                    ));
                }
                l[i][i] = d.max(0.0).sqrt();
            } else if l[j][j] > 1e-6 {
                l[i][j] = (r(i, j) - s) / l[j][j];
            } else if (r(i, j) - s).abs() > 1e-6 {
                // a direction of zero variance that this key still covaries with
                return Err((
                    i,
                    "it covaries with a combination of the keys before it that has no variance"
                        .into(),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::parse_fit_table;

    /// A fragment's `[fit]` tables after nine lines of other keys (blank, as the loader leaves them).
    fn fragment(rows: &[&str]) -> String {
        let mut s = "\n".repeat(9);
        s.push_str("[fit]\nkeys = [\"a\", \"b\"]\n[fit.covariance]\n");
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s
    }

    #[test]
    fn a_covariance_that_is_not_positive_semidefinite_is_refused_on_its_line() {
        // a negated covariance: every variance negative
        let e = parse_fit_table(
            "f.toml",
            &fragment(&["a = [-4.0, -1.0]", "b = [-1.0, -9.0]"]),
        )
        .unwrap_err();
        assert_eq!(e.line, Some(13), "{e:?}");
        assert_eq!(e.key.as_deref(), Some("fit.covariance.\"a\""));
        assert!(e.message.contains("positive semi-definite"), "{e:?}");
        // variances 4 and 9, covariance 7: a correlation of 7/6 > 1, eigenvalue (13 - √221)/2 < 0
        let e = parse_fit_table("f.toml", &fragment(&["a = [4.0, 7.0]", "b = [7.0, 9.0]"]))
            .unwrap_err();
        assert_eq!(e.line, Some(14), "{e:?}");
        assert_eq!(e.key.as_deref(), Some("fit.covariance.\"b\""));
        // a key without a standard error (variance 0) that covaries with another
        let e = parse_fit_table("f.toml", &fragment(&["a = [0.0, 1.0]", "b = [1.0, 9.0]"]))
            .unwrap_err();
        assert!(e.message.contains("positive semi-definite"), "{e:?}");
    }

    #[test]
    fn semidefinite_covariances_are_accepted_at_any_scale() {
        // perfectly correlated (correlation 6/√(4·9) = 1, eigenvalues 13 and 0)
        assert!(
            parse_fit_table("f.toml", &fragment(&["a = [4.0, 6.0]", "b = [6.0, 9.0]"])).is_ok()
        );
        // a key without a standard error beside one with
        assert!(
            parse_fit_table("f.toml", &fragment(&["a = [0.0, 0.0]", "b = [0.0, 9.0]"])).is_ok()
        );
        // variances 20 decades apart, correlation 0.5
        let c = 0.5 * (1e-12f64 * 1e8).sqrt();
        let rows = [format!("a = [1e-12, {c:e}]"), format!("b = [{c:e}, 1e8]")];
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        assert!(parse_fit_table("f.toml", &fragment(&rows)).is_ok());
    }
}
