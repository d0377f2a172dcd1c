//! smasim for JavaScript: one entry point that takes a JSON request and returns a JSON answer,
//! over a C interface of byte strings in the module's linear memory. No bindings generator: the
//! module builds with `cargo build --target wasm32-unknown-unknown` alone.
//!
//! JavaScript writes the request's UTF-8 bytes into a buffer from `smasim_alloc`, calls
//! `smasim_call(ptr, len)`, which returns the answer's length, and reads that many bytes at
//! `smasim_result_ptr()`. The answer is `{"ok": …}` or `{"error": {"message", "file", "line",
//! "key"}}`, the configuration error's location kept apart so the page can point at its line.
//!
//! Requests (`op`):
//! - `examples`, `presets`: the embedded examples (name, description, TOML) and material presets;
//! - `simulate`: `example` or `toml` (with `name`), `preset`, `set` (`key=value` overrides): the
//!   report `smasim simulate --json` prints, the trace (header and rows) and the configuration;
//! - `check`: the same sources: the report `smasim check --json` prints (the derived quantities,
//!   every warning, the `[control]` loop's description) and the configuration;
//! - `design_woven`: the options of `smasim design` (woven) likewise (`force`, `stroke`,
//!   `diameter`, `length`, `fiber` …), telling the page its progress through the imported
//!   `env.smasim_progress(fraction)`;
//! - `design_wire`: the options of `smasim design --kind wire` by their long names with `_`
//!   (`force`, `stroke`, `bias`, `frequency`, `max_voltage` …): the report `--json` prints and
//!   each design's configuration.

use serde::Deserialize;
use serde_json::{json, Value};
use smasim_app::check::CheckRequest;
use smasim_app::simulate::{self, SimulateRequest, Source};
use smasim_app::wire::WireRequest;
use smasim_app::woven::WovenRequest;
use smasim_config::key;
use smasim_core::Error;
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConfigSource {
    example: Option<String>,
    toml: Option<String>,
    name: Option<String>,
    preset: Option<String>,
    #[serde(default)]
    set: Vec<String>,
}

impl ConfigSource {
    fn request(self) -> Result<SimulateRequest, Error> {
        let source = match (self.example, self.toml) {
            (Some(e), None) => Source::Example(e),
            (None, Some(text)) => Source::Toml {
                name: self.name.unwrap_or_else(|| "config.toml".into()),
                text,
            },
            _ => {
                return Err(Error::Input(
                    "give an example or a TOML configuration (not both)".into(),
                ))
            }
        };
        Ok(SimulateRequest {
            source,
            preset: self.preset.filter(|p| !p.is_empty()),
            set: self.set,
        })
    }
}

#[derive(Debug, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case")]
enum Request {
    Examples,
    Presets,
    Simulate(ConfigSource),
    Check(ConfigSource),
    DesignWire(Box<WireRequest>),
    DesignWoven(Box<WovenRequest>),
}

fn examples() -> Value {
    smasim_config::examples::EXAMPLES
        .iter()
        .map(|e| json!({"name": e.name, "description": e.description, "toml": e.text}))
        .collect()
}

/// The configuration text a loaded request runs: the example's or the user's, with the preset and
/// overrides stated at its end (as the command line's `--set` would apply them).
fn config_text(req: &SimulateRequest) -> String {
    let mut text = match &req.source {
        Source::Example(name) => smasim_config::examples::example(name)
            .map(|e| e.text.to_string())
            .unwrap_or_default(),
        Source::Toml { text, .. } => text.clone(),
    };
    if req.preset.is_some() || !req.set.is_empty() {
        text.push_str("\n# run with these overrides (smasim simulate --set KEY=VALUE):\n");
        if let Some(p) = &req.preset {
            text.push_str(&format!(
                "#   {preset}=\"{p}\"\n",
                preset = key::material::preset
            ));
        }
        for s in &req.set {
            text.push_str(&format!("#   {s}\n"));
        }
    }
    text
}

fn simulate(src: ConfigSource) -> Result<Value, Error> {
    let req = src.request()?;
    let loaded = simulate::load(&req)?;
    let (out, report) = simulate::run(&loaded)?;
    let antagonist = loaded.scenario.antagonist.is_some();
    let rows: Vec<Vec<f64>> = out
        .samples
        .iter()
        .map(|s| smasim_core::trace::row(s, antagonist))
        .collect();
    if let Some(at) = smasim_core::finite::first_non_finite(&rows) {
        return Err(Error::Run(format!(
            "trace.csv: `rows{at}` is not a finite number"
        )));
    }
    Ok(json!({
        "report": report.json()?,
        "notes": loaded.notes,
        "config": config_text(&req),
        "header": smasim_core::trace::header(antagonist),
        "rows": rows,
    }))
}

fn check(src: ConfigSource) -> Result<Value, Error> {
    let req = src.request()?;
    let loaded = simulate::load(&req)?;
    let report = CheckRequest::default().run_loaded(&loaded)?;
    Ok(json!({
        "report": report.json()?,
        "notes": loaded.notes,
        "closed_loop": loaded.closed_loop,
        "config": config_text(&req),
    }))
}

fn design_wire(req: WireRequest) -> Result<Value, Error> {
    let report = req.run()?;
    Ok(json!({
        "report": report.json()?,
        "configs": report.configs,
        "infeasible": report.infeasible_message(),
    }))
}

fn design_woven(req: WovenRequest) -> Result<Value, Error> {
    let search = req.prepare()?;
    let total = search.candidates()?;
    let done = AtomicU64::new(0);
    let tell = |n: u64| {
        let d = done.fetch_add(n, Ordering::Relaxed) + n;
        progress(d as f64 / total.max(1) as f64);
    };
    let found = search.search(Some(&tell))?;
    let report = search.finish(found)?;
    Ok(json!({
        "report": report.json()?,
        "configs": report.configs,
        "infeasible": report.infeasible_message(),
    }))
}

/// Tells the page how far a long request has come (0 to 1): the worker posts it on while the
/// module computes.
#[cfg(target_arch = "wasm32")]
fn progress(fraction: f64) {
    #[link(wasm_import_module = "env")]
    extern "C" {
        fn smasim_progress(fraction: f64);
    }
    // SAFETY: the import takes a number and returns nothing
    unsafe { smasim_progress(fraction) }
}

#[cfg(not(target_arch = "wasm32"))]
fn progress(_fraction: f64) {}

fn error_json(e: &Error) -> Value {
    match e {
        Error::Invalid {
            file,
            line,
            key,
            message,
        } => json!({"message": e.to_string(), "file": file, "line": line, "key": key,
                    "detail": message}),
        _ => json!({"message": e.to_string()}),
    }
}

/// Answers one JSON request (see the crate's documentation) with a JSON document.
pub fn call(request: &str) -> String {
    let answer = match serde_json::from_str::<Request>(request) {
        Err(e) => Err(Error::Input(format!("request: {e}"))),
        Ok(Request::Examples) => Ok(examples()),
        Ok(Request::Presets) => Ok(json!(smasim_config::config::PRESET_NAMES)),
        Ok(Request::Simulate(s)) => simulate(s),
        Ok(Request::Check(s)) => check(s),
        Ok(Request::DesignWire(w)) => design_wire(*w),
        Ok(Request::DesignWoven(w)) => design_woven(*w),
    };
    match answer {
        Ok(v) => json!({ "ok": v }),
        Err(e) => json!({ "error": error_json(&e) }),
    }
    .to_string()
}

thread_local! {
    static RESULT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

/// A buffer of `len` bytes for the request, owned by the caller until `smasim_free`.
#[no_mangle]
pub extern "C" fn smasim_alloc(len: usize) -> *mut u8 {
    let mut buf = Vec::<u8>::with_capacity(len.max(1));
    let ptr = buf.as_mut_ptr();
    std::mem::forget(buf);
    ptr
}

/// Frees a buffer from `smasim_alloc(len)`.
///
/// # Safety
/// `ptr` comes from `smasim_alloc(len)` with the same `len` and is not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn smasim_free(ptr: *mut u8, len: usize) {
    drop(Vec::from_raw_parts(ptr, 0, len.max(1)));
}

/// Runs the request of `len` UTF-8 bytes at `ptr`; the answer's length in bytes (read it at
/// `smasim_result_ptr`, valid until the next call).
///
/// # Safety
/// `ptr` points at `len` initialised bytes.
#[no_mangle]
pub unsafe extern "C" fn smasim_call(ptr: *const u8, len: usize) -> usize {
    let bytes = std::slice::from_raw_parts(ptr, len);
    let answer = match std::str::from_utf8(bytes) {
        Ok(text) => call(text),
        Err(_) => json!({"error": {"message": "request: not UTF-8"}}).to_string(),
    };
    RESULT.with(|r| {
        *r.borrow_mut() = answer.into_bytes();
        r.borrow().len()
    })
}

/// Where the last answer's bytes are.
#[no_mangle]
pub extern "C" fn smasim_result_ptr() -> *const u8 {
    RESULT.with(|r| r.borrow().as_ptr())
}
