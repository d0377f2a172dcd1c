//! `smasim compare --diameter D --length L --stroke S`: the best SMA designs against a solenoid and a
//! McKibben muscle of the same envelope (LGH97 §4.3–4.4): one force–travel plot and a table.

use super::common::{finite_json, material, medium, out_dir, print_json, quantity, report_written};
use clap::Args;
use smasim::compare::{compare, Request, Row};
use smasim::output::{csv_opt_f64, write_csv_serialized, write_json};
use smasim::plot::write_chart;
use smasim::units::Dimension;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Envelope diameter ("6 mm")
    #[arg(long)]
    pub diameter: String,
    /// Envelope length ("13 mm")
    #[arg(long)]
    pub length: String,
    /// Stroke ("0.3 mm")
    #[arg(long)]
    pub stroke: String,
    /// McKibben working pressure (default "4 bar")
    #[arg(long, default_value = "4 bar")]
    pub pressure: String,
    /// Current per SMA fibre for its speed (default: the current whose steady rise is 200 K)
    #[arg(long)]
    pub current: Option<String>,
    /// SMA fibre diameters, comma-separated (default "100 um")
    #[arg(long, value_delimiter = ',', default_value = "100 um")]
    pub fiber: Vec<String>,
    /// SMA material preset
    #[arg(long, default_value = "flexinol-lt")]
    pub material: String,
    /// Fibre stress limit for the SMA designs (default the 172 MPa long-life figure; "none" for no limit)
    #[arg(long, default_value = "172 MPa")]
    pub max_stress: String,
    /// SMA designs per fibre diameter
    #[arg(long, default_value_t = 2)]
    pub top: usize,
    /// Medium around the SMA fibres (air, water, oil)
    #[arg(long, default_value = "air")]
    pub medium: String,
    /// Output directory (default out/compare/)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the table as JSON on stdout
    #[arg(long)]
    pub json: bool,
}

/// One row of `compare.csv`: these columns, in this order (the table's, numbers as in every CSV).
#[allow(non_snake_case)]
#[derive(Debug, Default, serde::Serialize)]
struct CompareRow<'a> {
    kind: &'a str,
    name: &'a str,
    #[serde(serialize_with = "csv_opt_f64")]
    force_at_stroke_N: Option<f64>,
    #[serde(serialize_with = "csv_opt_f64")]
    max_force_N: Option<f64>,
    #[serde(serialize_with = "csv_opt_f64")]
    stroke_m: Option<f64>,
    #[serde(serialize_with = "csv_opt_f64")]
    mass_kg: Option<f64>,
    #[serde(serialize_with = "csv_opt_f64")]
    rise_time_s: Option<f64>,
    #[serde(serialize_with = "csv_opt_f64")]
    work_J: Option<f64>,
    #[serde(serialize_with = "csv_opt_f64")]
    work_per_mass_J_per_kg: Option<f64>,
    #[serde(serialize_with = "csv_opt_f64")]
    power_W: Option<f64>,
}

impl<'a> CompareRow<'a> {
    fn new(r: &'a Row) -> Self {
        CompareRow {
            kind: r.kind,
            name: &r.name,
            force_at_stroke_N: r.force_at_stroke_N,
            max_force_N: r.max_force_N,
            stroke_m: r.stroke_m,
            mass_kg: r.mass_kg,
            rise_time_s: r.rise_time_s,
            work_J: r.work_J,
            work_per_mass_J_per_kg: r.work_per_mass_J_per_kg,
            power_W: r.power_W,
        }
    }
}

pub fn exec(args: CompareArgs) -> anyhow::Result<u8> {
    let material = material(&args.material)?;
    let cooling = medium(&args.medium)?;
    let req = Request {
        diameter: quantity("diameter", &args.diameter, Dimension::Length)?,
        length: quantity("length", &args.length, Dimension::Length)?,
        stroke: quantity("stroke", &args.stroke, Dimension::Length)?,
        pressure: quantity("pressure", &args.pressure, Dimension::Pressure)?,
        fibers: args
            .fiber
            .iter()
            .map(|f| quantity("fiber", f, Dimension::Length))
            .collect::<Result<_, _>>()?,
        current_per_fiber: args
            .current
            .as_deref()
            .map(|c| quantity("current", c, Dimension::Current))
            .transpose()?,
        max_stress: match args.max_stress.as_str() {
            "none" => None,
            s => Some(quantity("max-stress", s, Dimension::Pressure)?),
        },
        top: args.top,
        speed_ambient: 293.15,
        cooling,
    };
    let cmp = compare(&material, &req)?;
    // the files are written as one set: into a staging directory, then moved into place
    let set = smasim::output::OutputSet::begin(&out_dir(&args.out, "compare"))?;
    let dir = set.dir().to_path_buf();
    let mut written = Vec::new();
    let list: Vec<&dyn smasim::model::comparison::Comparable> =
        cmp.actuators.iter().map(|a| a.as_ref()).collect();
    let chart = smasim::plot::force_travel_chart(
        format!(
            "force against travel in Ø{:.1} × {:.1} mm",
            req.diameter * 1e3,
            req.length * 1e3
        ),
        &list,
    );
    written.extend(write_chart(&chart, &dir.join("compare"))?);
    let json = serde_json::json!({ "actuators": finite_json("compare.json", &cmp.rows)? });
    let jp = dir.join("compare.json");
    write_json(&jp, &json)?;
    written.push(jp);
    let rows: Vec<CompareRow> = cmp.rows.iter().map(CompareRow::new).collect();
    let cp = dir.join("compare.csv");
    write_csv_serialized(&cp, &rows)?;
    written.push(cp);
    if args.json {
        print_json(&json)?;
    } else {
        let f = |x: Option<f64>, scale: f64, p: usize| {
            x.map_or("—".to_string(), |v| format!("{:.p$}", v * scale))
        };
        println!(
            "{:<56} {:>10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
            "actuator",
            "F@stroke N",
            "max N",
            "stroke mm",
            "mass g",
            "rise ms",
            "work mJ",
            "W/m J/kg",
            "power W"
        );
        for r in &cmp.rows {
            println!(
                "{:<56} {:>10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
                format!("[{}] {}", r.kind, r.name),
                f(r.force_at_stroke_N, 1.0, 3),
                f(r.max_force_N, 1.0, 2),
                f(r.stroke_m, 1e3, 3),
                f(r.mass_kg, 1e3, 3),
                f(r.rise_time_s, 1e3, 1),
                f(r.work_J, 1e3, 3),
                f(r.work_per_mass_J_per_kg, 1.0, 2),
                f(r.power_W, 1.0, 2)
            );
        }
    }
    let written = set.commit(&written)?;
    report_written(&written);
    Ok(0)
}
