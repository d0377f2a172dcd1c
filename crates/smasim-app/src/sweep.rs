//! `sweep`: scalar metrics against one or two varied keys (LGH97 Fig. 6), every point rebuilt
//! through the `--set` path, with the command line's limits; the report is the document
//! `smasim sweep --json` prints and the header of sweep.csv.

use smasim_config::config::Config;
use smasim_config::sweep::{parse_vary, sweep, Gap, Metric, Point, Vary};
use smasim_core::units::{self, Dimension};
use smasim_core::Error;

/// Most keys one sweep varies.
pub const MAX_VARIED_KEYS: usize = 2;

/// What to sweep, as the command line's options give it.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SweepRequest {
    /// `KEY=A..B[:N][:log]`, units allowed; one or two (`--vary`).
    pub vary: Vec<String>,
    /// Metric names (`--metric`).
    pub metric: Vec<String>,
    /// The stroke of `force_at_stroke`, with its unit (`--stroke`).
    pub stroke: Option<String>,
}

/// A request read and checked: the varied keys, the metrics and the stroke (m).
#[derive(Debug, Clone)]
pub struct SweepPlan {
    pub varies: Vec<Vary>,
    pub metrics: Vec<Metric>,
    pub stroke: Option<f64>,
}

impl SweepRequest {
    /// Reads the ranges, metrics and stroke: at most two keys, none twice, no metric twice.
    pub fn plan(&self) -> Result<SweepPlan, Error> {
        if self.vary.is_empty() || self.vary.len() > MAX_VARIED_KEYS {
            return Err(Error::Input(format!(
                "--vary one or two keys, found {}",
                self.vary.len()
            )));
        }
        let varies = self
            .vary
            .iter()
            .map(|v| parse_vary(v))
            .collect::<Result<Vec<_>, _>>()?;
        if varies.len() == 2 && varies[0].key == varies[1].key {
            return Err(Error::Input(format!(
                "--vary: `{}` is given twice; vary two different keys",
                varies[0].key
            )));
        }
        let metrics = self
            .metric
            .iter()
            .map(|m| Metric::parse(m.trim()))
            .collect::<Result<Vec<_>, _>>()?;
        // each metric is one column and one plot: a repeated one would be computed and written twice
        for (i, m) in metrics.iter().enumerate() {
            if metrics[..i].iter().any(|n| n.name() == m.name()) {
                return Err(Error::Input(format!(
                    "--metric: `{}` is given twice; name each metric once",
                    m.name()
                )));
            }
        }
        let stroke = self
            .stroke
            .as_deref()
            .map(|s| {
                units::parse(s, Dimension::Length)
                    .map(|p| p.value)
                    .map_err(|e| Error::Input(format!("--stroke `{s}`: {e}")))
            })
            .transpose()?;
        Ok(SweepPlan {
            varies,
            metrics,
            stroke,
        })
    }
}

impl SweepPlan {
    /// Points of the sweep: the product of the varied keys' counts.
    pub fn total(&self) -> usize {
        self.varies.iter().map(|v| v.values.len()).product()
    }

    /// Runs every point on `config`, calling `tick` after each.
    pub fn run(self, config: &Config, tick: &(dyn Fn() + Sync)) -> Result<SweepReport, Error> {
        let points = sweep(config, &self.varies, &self.metrics, self.stroke, tick)?;
        Ok(SweepReport { plan: self, points })
    }
}

/// The points of a sweep, in the order of the varied keys (the first key slowest).
#[derive(Debug, Clone)]
pub struct SweepReport {
    pub plan: SweepPlan,
    pub points: Vec<Point>,
}

impl SweepReport {
    /// Points that failed (their error kept).
    pub fn failed(&self) -> usize {
        self.points.iter().filter(|p| p.error.is_some()).count()
    }

    /// sweep.csv's header: the keys, the metrics, `error`.
    pub fn header(&self) -> Vec<String> {
        let mut header: Vec<String> = self.plan.varies.iter().map(|v| v.key.clone()).collect();
        header.extend(self.plan.metrics.iter().map(|m| m.name().to_string()));
        header.push("error".into());
        header
    }

    /// The document `sweep --json` prints: `{"points": [{KEY: x, METRIC: y or null, "error",
    /// "no_value": {METRIC: why}}]}`.
    pub fn json(&self) -> serde_json::Value {
        let (varies, metrics) = (&self.plan.varies, &self.plan.metrics);
        let list: Vec<serde_json::Value> = self
            .points
            .iter()
            .map(|p| {
                let mut o = serde_json::Map::new();
                for (v, x) in varies.iter().zip(&p.values) {
                    o.insert(v.key.clone(), (*x).into());
                }
                for (m, x) in metrics.iter().zip(&p.metrics) {
                    o.insert(
                        m.name().into(),
                        x.map_or(serde_json::Value::Null, Into::into),
                    );
                }
                o.insert(
                    "error".into(),
                    p.error.clone().map_or(serde_json::Value::Null, Into::into),
                );
                // why a metric is null, when it is not a failure of the point
                let why: serde_json::Map<String, serde_json::Value> = metrics
                    .iter()
                    .zip(&p.gaps)
                    .filter_map(|(m, g)| match g {
                        Some(g) if *g != Gap::Failed => {
                            Some((m.name().to_string(), g.text().into()))
                        }
                        _ => None,
                    })
                    .collect();
                if !why.is_empty() {
                    o.insert("no_value".into(), serde_json::Value::Object(why));
                }
                serde_json::Value::Object(o)
            })
            .collect();
        serde_json::json!({ "points": list })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn req(vary: &[&str], metric: &[&str]) -> SweepRequest {
        SweepRequest {
            vary: vary.iter().map(|s| s.to_string()).collect(),
            metric: metric.iter().map(|s| s.to_string()).collect(),
            stroke: None,
        }
    }

    #[test]
    fn two_keys_give_the_product_of_their_counts() {
        let plan = req(
            &["actuator.gap=1 mm..4 mm:3", "actuator.disks=6..10:5"],
            &["gain"],
        )
        .plan()
        .unwrap();
        assert_eq!(plan.total(), 15);
    }

    #[test]
    fn no_key_three_keys_a_key_twice_or_a_metric_twice_are_refused() {
        assert!(req(&[], &["gain"]).plan().is_err());
        let g = "actuator.gap=1 mm..4 mm:3";
        assert!(req(
            &[g, "actuator.disks=6..10:5", "actuator.notches=4..6:3"],
            &["gain"]
        )
        .plan()
        .is_err());
        assert!(req(&[g, g], &["gain"]).plan().is_err());
        assert!(req(&[g], &["gain", "gain"]).plan().is_err());
    }
}
