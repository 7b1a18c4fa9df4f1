//! `cargo xtask build | serve | test | ci`: the project's one entry point (STYLE.md #15).
//!
//! - `build`: the WASM crates (release profile: fat LTO) → `wasm-bindgen --target web` into
//!   `web/pkg/`, `web/pkg-tools/` and `web/pkg-ssd/` → LiteRT.js's files from `node_modules` into
//!   `web/vendor/litert/` → the sample recording (`web/sample/walk/`, re-rendered when its generator changed) → the
//!   service worker's precache list and content-hash version
//!   (`web/pkg/precache.js`) → sizes.
//! - `serve [--port 8080] [--host 127.0.0.1] [--https]`: build, then serve the repo root.
//! - `test` / `ci`: formatting, the page's JS unit tests (`node --test web/tests/`), then two
//!   lanes side by side: the host lane (every native target built, the native tests) and the
//!   wasm lane (the wasm-bindgen CLI installed when missing, the WASM tests in headless Chromium
//!   and in Node, the build in the `ci` profile: no LTO, shared with the WASM tests; the browser
//!   end-to-end tests); stops at the first
//!   failure. Clippy's lints, warnings denied, run inside those builds (see [`linted`]): every
//!   target of the workspace's crates, on the host and on wasm32. Every test binary and test
//!   file must pass at least one test.
//! - `lane host | wasm`: one lane of `test` alone.
//!
//! Every step prints its wall time, CPU time and the load, and the run ends with a table of them.
//!
//! Plain std: external tools (cargo, wasm-bindgen, node, openssl) are run as processes.

mod counts;
mod lanes;
mod litert;
mod model;
mod steps;
mod tools;
mod workspace;

use std::ffi::OsStr;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::SystemTime;
use std::{env, fs};

use lanes::Lane;
use steps::{banner, failure, run, run_merged, Failure, Outcome};

fn main() -> ExitCode {
    let args: Vec<String> = env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("build") => build(Profile::Release),
        Some("model") => model::model(),
        Some("serve") => serve(&args[1..]),
        Some("test" | "ci") => test(),
        Some("lane") => match args.get(1).map(String::as_str) {
            Some("host") => host_lane(),
            Some("wasm") => wasm_lane(),
            _ => Err(failure("lane", "usage: cargo xtask lane host | wasm")),
        },
        _ => {
            eprintln!(
                "usage: cargo xtask build | model | serve [--port N] [--host H] [--https] | test | ci"
            );
            return ExitCode::from(2);
        }
    };
    steps::print_summary();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!(
                "\nxtask: FAILED at step `{}`: {}",
                failure.step, failure.reason
            );
            ExitCode::FAILURE
        }
    }
}

/// The workspace root (the parent of this crate's folder).
fn root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

/// The cargo that runs us (or `cargo`).
fn cargo() -> Command {
    let mut command = Command::new(env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    command.current_dir(root());
    command
}

/// A command run in the workspace root.
fn tool(program: &str) -> Command {
    let mut command = Command::new(program);
    command.current_dir(root());
    command
}

// ---------------------------------------------------------------------------------------------
// build

/// Files of the app, relative to the root, that the service worker precaches (besides `./`).
fn app_files() -> Result<Vec<String>, Failure> {
    let mut files: Vec<String> = vec![
        "index.html".into(),
        "manifest.webmanifest".into(),
        "web/app.css".into(),
        "web/pkg/sightline_web.js".into(),
        "web/pkg/sightline_web_bg.wasm".into(),
        "web/pkg-tools/sightline_web_tools.js".into(),
        "web/pkg-tools/sightline_web_tools_bg.wasm".into(),
        "web/sample/walk/recording.json".into(),
    ];
    for (dir, ext) in [
        ("icons", "png"),
        ("web/js", "js"),
        ("web/sample/walk", "png"),
    ] {
        files.extend(list(dir, ext)?);
    }
    let root = root();
    for file in &files {
        if !root.join(file).is_file() {
            return Err(failure("precache", format!("{file} is missing")));
        }
    }
    Ok(files)
}

/// The learned detector's files: not precached at install (megabytes the first start must not
/// wait for), cached by the service worker when the page first loads them. First the files every
/// browser loads, then LiteRT's WASM builds, of which a browser loads one.
fn lazy_files() -> Result<(Vec<String>, Vec<Vec<String>>), Failure> {
    let (shared, builds) = litert::files();
    let mut files: Vec<String> = [
        "web/pkg-ssd/sightline_web_ssd.js",
        "web/pkg-ssd/sightline_web_ssd_bg.wasm",
        model::TFLITE_OUT,
    ]
    .map(String::from)
    .to_vec();
    files.extend(shared);
    for file in files.iter().chain(builds.iter().flatten()) {
        if !root().join(file).is_file() {
            return Err(failure("precache", format!("{file} is missing")));
        }
    }
    Ok((files, builds))
}

/// Files directly in `dir` (relative to the root) ending in `.ext`, sorted.
fn list(dir: &str, ext: &str) -> Result<Vec<String>, Failure> {
    let entries = fs::read_dir(root().join(dir))
        .map_err(|err| failure("precache", format!("cannot read {dir}: {err}")))?;
    let mut names: Vec<String> = entries
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|path| path.extension() == Some(OsStr::new(ext)))
        .filter_map(|path| Some(format!("{dir}/{}", path.file_name()?.to_str()?)))
        .collect();
    names.sort();
    Ok(names)
}

/// FNV-1a (64-bit): a stable content hash for the cache version (not for security).
fn fnv1a(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The `hashes` entry of `web/pkg/precache.js`: every precached and lazy file's SHA-256 (hex),
/// which the service worker checks each file against before caching it (`./` is `index.html`).
fn precache_hashes(files: &[String], lazy: &[String]) -> Result<String, Failure> {
    use sha2::{Digest, Sha256};
    let root = root();
    let mut js = String::from("  hashes: {\n");
    let entries = std::iter::once(("", "index.html"))
        .chain(files.iter().chain(lazy).map(|f| (f.as_str(), f.as_str())));
    for (name, file) in entries {
        let bytes = fs::read(root.join(file))
            .map_err(|err| failure("precache", format!("{file}: {err}")))?;
        let _ = writeln!(js, "    './{name}': '{:x}',", Sha256::digest(&bytes));
    }
    js.push_str("  },\n");
    Ok(js)
}

/// Writes `web/pkg/precache.js`: the file list and a version hashing every file's content.
fn write_precache() -> Outcome {
    banner("precache list for the service worker");
    let files = app_files()?;
    let (lazy_shared, alternatives) = lazy_files()?;
    let lazy: Vec<String> = lazy_shared
        .iter()
        .chain(alternatives.iter().flatten())
        .cloned()
        .collect();
    let root = root();
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for file in files.iter().chain(&lazy) {
        let bytes = fs::read(root.join(file))
            .map_err(|err| failure("precache", format!("{file}: {err}")))?;
        hash = fnv1a(fnv1a(hash, file.as_bytes()), &bytes);
    }
    // sw.js itself changes the behaviour of the cache too.
    if let Ok(bytes) = fs::read(root.join("sw.js")) {
        hash = fnv1a(hash, &bytes);
    }
    let mut js =
        String::from("// Written by `cargo xtask build`: what sw.js precaches. Do not edit.\n");
    let _ = writeln!(
        js,
        "self.SIGHTLINE_PRECACHE = {{\n  version: '{hash:016x}',\n  files: [\n    './',"
    );
    for file in &files {
        let _ = writeln!(js, "    './{file}',");
    }
    js.push_str("  ],\n  lazy: [\n");
    for file in &lazy_shared {
        let _ = writeln!(js, "    './{file}',");
    }
    js.push_str("  ],\n  lazyAlternatives: [\n");
    for group in &alternatives {
        let quoted: Vec<String> = group.iter().map(|f| format!("'./{f}'")).collect();
        let _ = writeln!(js, "    [{}],", quoted.join(", "));
    }
    js.push_str("  ],\n");
    js.push_str(&precache_hashes(&files, &lazy)?);
    js.push_str("};\n");
    fs::write(root.join("web/pkg/precache.js"), js)
        .map_err(|err| failure("precache", err.to_string()))?;
    eprintln!("{} files, version {hash:016x}", files.len() + 1);
    Ok(())
}

/// Modification time of a file (the epoch when unknown).
fn mtime(path: &Path) -> SystemTime {
    fs::metadata(path)
        .and_then(|meta| meta.modified())
        .unwrap_or(SystemTime::UNIX_EPOCH)
}

/// Renders the sample recording unless it is newer than its generator.
fn render_sample() -> Outcome {
    let root = root();
    let out = root.join("web/sample/walk/recording.json");
    let sources = ["render.mjs", "scene.mjs", "png.mjs"].map(|f| root.join("web/sample").join(f));
    if sources.iter().all(|src| mtime(src) < mtime(&out)) {
        banner("sample recording: up to date (web/sample/walk)");
        return Ok(());
    }
    run(
        "sample recording (node web/sample/render.mjs web/sample/walk)",
        tool("node").args(["web/sample/render.mjs", "web/sample/walk"]),
    )
}

/// The cargo profile of the WASM modules.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Profile {
    /// What ships (`cargo xtask build`, `serve`): fat LTO, one codegen unit.
    Release,
    /// What CI tests (`cargo xtask test`): the release settings without LTO, over 16 codegen
    /// units, shared with the WASM tests (see the root `Cargo.toml`); linted as it builds.
    Ci,
}

impl Profile {
    /// The profile's name, as `cargo --profile` takes it and `target/<triple>/` names its folder.
    fn name(self) -> &'static str {
        match self {
            Self::Release => "release",
            Self::Ci => "ci",
        }
    }
}

/// The wasm-bindgen crates of the page, their `.wasm` artifact and where their ES module goes.
const WASM_MODULES: [(&str, &str, &str); 3] = [
    // What a walk loads: the engine.
    ("sightline-web", "sightline_web", "web/pkg"),
    // The calibration, stereo and AR screens' bindings, loaded only by those screens (precached:
    // they work offline too).
    (
        "sightline-web-tools",
        "sightline_web_tools",
        "web/pkg-tools",
    ),
    // The learned detector's tiles, input and decoding (its network runs in LiteRT.js), loaded
    // lazily by the page with the model.
    ("sightline-web-ssd", "sightline_web_ssd", "web/pkg-ssd"),
];

/// Builds the page's WASM crates in `profile` (one cargo run, so that both crates' dependencies
/// compile side by side) and writes each one's ES module + `.wasm` (no `wasm-opt`: Debian's
/// corrupts wasm-bindgen output, see TOOLCHAIN.md).
fn wasm_modules(profile: Profile) -> Outcome {
    let mut command = cargo();
    if profile == Profile::Ci {
        linted(&mut command);
    }
    command.args([
        "build",
        "--profile",
        profile.name(),
        "--target",
        "wasm32-unknown-unknown",
    ]);
    // In CI every wasm32-only crate, so that each is linted on wasm32 (the ones without a
    // module of the page are small).
    let packages: Vec<String> = match profile {
        Profile::Release => WASM_MODULES
            .map(|(package, _, _)| package.to_owned())
            .to_vec(),
        Profile::Ci => workspace::wasm_only()?,
    };
    for package in &packages {
        command.args(["-p", package]);
    }
    let packages = packages.join(" ");
    run(
        &format!(
            "cargo build --profile {} --target wasm32-unknown-unknown ({packages}){}",
            profile.name(),
            if profile == Profile::Ci {
                ", clippy -D warnings"
            } else {
                ""
            }
        ),
        &mut command,
    )?;
    for (_, artifact, out_dir) in WASM_MODULES {
        let wasm = format!(
            "target/wasm32-unknown-unknown/{}/{artifact}.wasm",
            profile.name()
        );
        run(
            &format!("wasm-bindgen --target web → {out_dir}"),
            tool("wasm-bindgen").args([
                "--target",
                "web",
                "--remove-name-section",
                "--remove-producers-section",
                "--out-dir",
                out_dir,
                &wasm,
            ]),
        )?;
    }
    Ok(())
}

/// `cargo xtask build` (in `profile`).
fn build(profile: Profile) -> Outcome {
    tools::wasm_bindgen_cli()?;
    model::model()?;
    wasm_modules(profile)?;
    litert::vendor()?;
    render_sample()?;
    write_precache()?;
    let mut sizes = tool("node");
    let litert_wasm = |b: usize| format!("{}/{}", litert::VENDOR_DIR, litert::BUILDS[b][1]);
    let litert_js = |name: &str| format!("{}/{name}", litert::VENDOR_DIR);
    sizes.args([
        "web/tools/sizes.mjs",
        "web/pkg/sightline_web_bg.wasm",
        "web/pkg-tools/sightline_web_tools_bg.wasm",
        "web/pkg-ssd/sightline_web_ssd_bg.wasm",
        &litert_wasm(0),
        &litert_wasm(1),
        model::TFLITE_OUT,
        "--",
        "web/pkg/sightline_web.js",
        "web/pkg-tools/sightline_web_tools.js",
        "web/pkg-ssd/sightline_web_ssd.js",
        &litert_js(litert::SHARED[0]),
        &litert_js(litert::SHARED[1]),
        &litert_js(litert::BUILDS[0][0]),
    ]);
    sizes.args(list("web/js", "js")?);
    sizes.args(["sw.js", "web/pkg/precache.js"]);
    run("sizes", &mut sizes)
}

// ---------------------------------------------------------------------------------------------
// serve

/// `cargo xtask serve [--port N] [--host H] [--https]`.
fn serve(args: &[String]) -> Outcome {
    let mut port = "8080".to_owned();
    let mut host = "127.0.0.1".to_owned();
    let mut https = false;
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        match arg.as_str() {
            "--port" => port = rest.next().cloned().unwrap_or(port),
            "--host" => host = rest.next().cloned().unwrap_or(host),
            "--https" => https = true,
            other => return Err(failure("serve", format!("unknown option {other}"))),
        }
    }
    build(Profile::Release)?;
    let mut command = tool("node");
    command.args([
        "web/tools/serve.mjs",
        "--root",
        ".",
        "--port",
        &port,
        "--host",
        &host,
    ]);
    if https {
        let (cert, key) = self_signed_cert()?;
        command.arg("--cert").arg(cert).arg("--key").arg(key);
        eprintln!(
            "\nHTTPS with a self-signed certificate: on a phone on the same network open \
             https://<this computer's address>:{port}/ (start with --host 0.0.0.0) and accept the warning."
        );
    }
    run("serve (Ctrl-C to stop)", &mut command)
}

/// A self-signed certificate for `--https`, made once with `openssl` under `target/xtask/`.
fn self_signed_cert() -> Result<(PathBuf, PathBuf), Failure> {
    let dir = root().join("target/xtask");
    let (cert, key) = (dir.join("cert.pem"), dir.join("key.pem"));
    if cert.is_file() && key.is_file() {
        return Ok((cert, key));
    }
    fs::create_dir_all(&dir).map_err(|err| failure("certificate", err.to_string()))?;
    run(
        "self-signed certificate (openssl)",
        tool("openssl")
            .args([
                "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "365",
            ])
            .args([
                "-subj",
                "/CN=sightline.local",
                "-addext",
                "subjectAltName=DNS:localhost,IP:127.0.0.1",
            ])
            .arg("-keyout")
            .arg(&key)
            .arg("-out")
            .arg(&cert),
    )?;
    Ok((cert, key))
}

// ---------------------------------------------------------------------------------------------
// test

/// `command` with clippy's lints, denying every warning, in whatever it builds of the workspace's
/// own crates: clippy-driver as the workspace wrapper, as `cargo clippy -- -D warnings` runs it,
/// but in the build that tests them instead of a check build beside it. The dependencies, which
/// clippy does not lint, are then compiled once for both; the crates of the workspace are linted
/// in every target and on every platform they are built for (the host's tests and benchmarks,
/// and wasm32's tests and e2e modules).
fn linted(command: &mut Command) -> &mut Command {
    command
        .env("RUSTC_WORKSPACE_WRAPPER", "clippy-driver")
        // `cargo clippy -- ARGS` hands ARGS to clippy-driver so, joined by this marker.
        .env(
            "CLIPPY_ARGS",
            "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__",
        )
}

/// `cargo xtask test`: every check, stopping at the first failure. The quick ones first, then
/// the host lane and the wasm lane side by side (see [`lanes`]).
fn test() -> Outcome {
    run(
        "cargo fmt --check",
        cargo().args(["fmt", "--all", "--check"]),
    )?;
    node_tests(
        "node --test web/tests/ (the page's feedback logic)",
        &["web/tests/"],
    )?;
    // The learned detector's tests and the e2e build read the model file.
    model::model()?;
    steps::timed("host lane | wasm lane, side by side", || {
        lanes::run_side_by_side(
            "host lane | wasm lane",
            &[
                Lane {
                    name: "host",
                    low_priority: true,
                },
                Lane {
                    name: "wasm",
                    low_priority: false,
                },
            ],
        )
    })?;
    e2e_tests()?;
    // A smoke test of the detector's benchmark page (its figures are printed, never judged).
    run(
        "node web/tools/bench-ssd.mjs --browser (smoke: 1 round)",
        tool("node").args([
            "web/tools/bench-ssd.mjs",
            "--browser",
            "--rounds",
            "1",
            "--iters",
            "2",
        ]),
    )
}

/// `cargo xtask lane host`: every host target of the crates that are not wasm32-only (see
/// [`workspace`]) linted and built (benchmarks are built, not run), then the tests run.
fn host_lane() -> Outcome {
    let wasm_only = workspace::wasm_only()?;
    let host = |command: &mut Command| {
        command.args(["test", "--workspace"]);
        for package in &wasm_only {
            command.args(["--exclude", package]);
        }
    };
    let mut build_all = cargo();
    host(linted(&mut build_all));
    build_all.args(["--lib", "--bins", "--tests", "--benches", "--no-run"]);
    run(
        "clippy -D warnings + build: the host's targets (cargo test --no-run, benches too)",
        &mut build_all,
    )?;
    let mut tests = cargo();
    host(linted(&mut tests));
    cargo_tests(
        &format!("cargo test --workspace (but {})", wasm_only.join(", ")),
        &mut tests,
    )
}

/// `cargo xtask lane wasm`: the wasm32 tests, in the profile of the e2e build so that the
/// dependencies compile once, then that build.
fn wasm_lane() -> Outcome {
    // On a fresh machine its install compiles beside the host lane's build.
    tools::wasm_bindgen_cli()?;
    // One run for every wasm32-only crate: a test file that says `run_in_browser` runs in
    // headless Chromium (the page's boundary), the others in Node (the SIMD128 paths of the
    // vision kernels, which exist only on wasm32).
    wasm_tests(&workspace::wasm_only()?)?;
    build(Profile::Ci)
}

/// The e2e files that run by themselves, after the others: they compare the page with the CLI
/// at the learned detector's cadence as the page measured it, and at load 6 (three files at a
/// time on two cores) the page's answers came up to 1.2 s late, where they go stale, so that an
/// object found by the detector alone came and went (CI, stop 19: 000031's car at 11.6 m was
/// judged absent while the CLI, modelling the median delay, held it).
const E2E_ALONE: &[&str] = &["kitti.test.mjs"];

/// The browser end-to-end tests, on the `ci` build of the wasm lane. They run alone, after both
/// lanes: they judge timing in real time (a warning within 1 s, a stuck voice handed over within
/// 2 s), and a compile beside them, even at nice 19, starved the page on a 2-core machine (load
/// 7: orientation samples and frames arrived late, and checks of them failed). Then the files of
/// [`E2E_ALONE`], one at a time.
fn e2e_tests() -> Outcome {
    let dir = Path::new("tests/e2e");
    let mut shared = Vec::new();
    for entry in fs::read_dir(dir).map_err(|err| failure("tests/e2e/", err.to_string()))? {
        let name = entry
            .map_err(|err| failure("tests/e2e/", err.to_string()))?
            .file_name()
            .to_string_lossy()
            .into_owned();
        if name.ends_with(".test.mjs") && !E2E_ALONE.contains(&name.as_str()) {
            shared.push(format!("tests/e2e/{name}"));
        }
    }
    shared.sort();
    // Three files at a time: each spends most of its time waiting on the page in real time.
    // A test that hangs (a page that never answers, a timer left running) fails after 15 minutes
    // instead of holding the run until CI's limit. Node applies the limit to each file as well
    // as to each test: the longest file (latency.test.mjs, 4 runs) takes over 5 minutes.
    let mut args = vec!["--test-concurrency=3", "--test-timeout=900000"];
    args.extend(shared.iter().map(String::as_str));
    node_tests(
        "node --test --test-concurrency=3 tests/e2e/ (but those run alone)",
        &args,
    )?;
    for name in E2E_ALONE {
        let file = format!("tests/e2e/{name}");
        node_tests(
            &format!("node --test {file} (alone)"),
            &["--test-timeout=900000", &file],
        )?;
    }
    Ok(())
}

/// Runs `command` (a `cargo test`) as `step` and fails it when a test binary passed nothing.
fn cargo_tests(step: &str, command: &mut Command) -> Outcome {
    let output = run_merged(step, command)?;
    counts::check(step, &counts::cargo_counts(&output)).map(|_| ())
}

/// Lints and runs the wasm32 tests of `packages` in the `ci` profile, so that they reuse the
/// dependencies the e2e build compiles (wasm-bindgen-test-runner: in headless Chromium where a
/// test file says `run_in_browser`, else in Node). A runner that finds no browser fails; a test
/// file whose `#[test]`s it skips runs 0 tests, and that fails too.
fn wasm_tests(packages: &[String]) -> Outcome {
    let mut command = cargo();
    linted(&mut command);
    command.args([
        "test",
        "--profile",
        Profile::Ci.name(),
        "--target",
        "wasm32-unknown-unknown",
    ]);
    for package in packages {
        command.args(["-p", package]);
    }
    cargo_tests(
        &format!(
            "WASM tests, in headless Chromium and Node ({})",
            packages.join(", ")
        ),
        &mut command,
    )
}

/// Runs `node --test` with `args` as `step` (the spec reporter, and the counting one) and fails
/// it when a test file passed nothing.
fn node_tests(step: &str, args: &[&str]) -> Outcome {
    let mut command = tool("node");
    command.args([
        "--test",
        "--test-reporter=spec",
        "--test-reporter-destination=stdout",
        &format!("--test-reporter={}", counts::NODE_REPORTER),
        "--test-reporter-destination=stdout",
    ]);
    command.args(args);
    let output = run_merged(step, &mut command)?;
    counts::check(step, &counts::node_counts(&output)).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_vectors() {
        let basis = 0xcbf2_9ce4_8422_2325;
        assert_eq!(fnv1a(basis, b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(basis, b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(basis, b"foobar"), 0x8594_4171_f739_67e8);
    }
}
