//! `cargo xtask build | serve | test | ci`: the project's one entry point (STYLE.md #15).
//!
//! - `build`: the WASM crate in release → `wasm-bindgen --target web` into `web/pkg/` → the
//!   sample recording (`web/sample/walk/`, re-rendered when its generator changed) → the service
//!   worker's precache list and content-hash version (`web/pkg/precache.js`) → sizes.
//! - `serve [--port 8080] [--host 127.0.0.1] [--https]`: build, then serve the repo root.
//! - `test` / `ci`: formatting, the page's JS unit tests (`node --test web/tests/`), clippy (host
//!   and wasm), native tests, the WASM boundary tests in headless Chromium, build, and the browser
//!   end-to-end tests; stops at the first failure.
//!
//! Plain std: external tools (cargo, wasm-bindgen, node, openssl) are run as processes.

mod model;

use std::ffi::OsStr;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::SystemTime;
use std::{env, fs};

/// A failed step: what it was and why.
struct Failure {
    step: String,
    reason: String,
}

type Outcome = Result<(), Failure>;

fn main() -> ExitCode {
    let args: Vec<String> = env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("build") => build(),
        Some("model") => model::model(),
        Some("serve") => serve(&args[1..]),
        Some("test" | "ci") => test(),
        _ => {
            eprintln!(
                "usage: cargo xtask build | model | serve [--port N] [--host H] [--https] | test | ci"
            );
            return ExitCode::from(2);
        }
    };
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

/// Prints the step's banner.
fn banner(step: &str) {
    eprintln!("\n==> {step}");
}

/// Runs `command` as the step named `step`, inheriting stdio.
fn run(step: &str, command: &mut Command) -> Outcome {
    banner(step);
    let status = command.status().map_err(|err| Failure {
        step: step.to_owned(),
        reason: format!("could not start {:?}: {err}", command.get_program()),
    })?;
    if status.success() {
        Ok(())
    } else {
        Err(Failure {
            step: step.to_owned(),
            reason: format!("exited with {status}"),
        })
    }
}

/// Runs `command` as `step`, echoing its stdout, and returns the stdout text.
fn run_capturing(step: &str, command: &mut Command) -> Result<String, Failure> {
    banner(step);
    let fail = |reason: String| Failure {
        step: step.to_owned(),
        reason,
    };
    let mut child = command.stdout(Stdio::piped()).spawn().map_err(|err| {
        fail(format!(
            "could not start {:?}: {err}",
            command.get_program()
        ))
    })?;
    let mut text = String::new();
    if let Some(stdout) = child.stdout.take() {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            println!("{line}");
            text.push_str(&line);
            text.push('\n');
        }
    }
    let status = child.wait().map_err(|err| fail(err.to_string()))?;
    if status.success() {
        Ok(text)
    } else {
        Err(fail(format!("exited with {status}")))
    }
}

/// Sum of `N passed` over every `test result:` line of libtest-style output.
fn passed_tests(output: &str) -> u64 {
    output
        .lines()
        .filter_map(|line| line.trim().strip_prefix("test result: ok."))
        .filter_map(|rest| rest.split_whitespace().next()?.parse::<u64>().ok())
        .sum()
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
        "web/sample/walk/recording.json".into(),
        "models/disnet.json".into(),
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
            return Err(Failure {
                step: "precache".into(),
                reason: format!("{file} is missing"),
            });
        }
    }
    Ok(files)
}

/// The learned detector's files: not precached at install (megabytes the first start must not
/// wait for), cached by the service worker when the page first loads them.
fn lazy_files() -> Result<Vec<String>, Failure> {
    let files = [
        "web/pkg-ssd/sightline_web_ssd.js",
        "web/pkg-ssd/sightline_web_ssd_bg.wasm",
        model::MODEL_OUT,
    ];
    for file in files {
        if !root().join(file).is_file() {
            return Err(Failure {
                step: "precache".into(),
                reason: format!("{file} is missing"),
            });
        }
    }
    Ok(files.map(String::from).to_vec())
}

/// Files directly in `dir` (relative to the root) ending in `.ext`, sorted.
fn list(dir: &str, ext: &str) -> Result<Vec<String>, Failure> {
    let entries = fs::read_dir(root().join(dir)).map_err(|err| Failure {
        step: "precache".into(),
        reason: format!("cannot read {dir}: {err}"),
    })?;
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

/// Writes `web/pkg/precache.js`: the file list and a version hashing every file's content.
fn write_precache() -> Outcome {
    banner("precache list for the service worker");
    let files = app_files()?;
    let lazy = lazy_files()?;
    let root = root();
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for file in files.iter().chain(&lazy) {
        let bytes = fs::read(root.join(file)).map_err(|err| Failure {
            step: "precache".into(),
            reason: format!("{file}: {err}"),
        })?;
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
    for file in &lazy {
        let _ = writeln!(js, "    './{file}',");
    }
    js.push_str("  ],\n};\n");
    fs::write(root.join("web/pkg/precache.js"), js).map_err(|err| Failure {
        step: "precache".into(),
        reason: err.to_string(),
    })?;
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

/// Builds one wasm-bindgen crate in release and writes its ES module + `.wasm` into `out_dir`
/// (no `wasm-opt`: Debian's corrupts wasm-bindgen output, see TOOLCHAIN.md).
fn wasm_module(package: &str, artifact: &str, out_dir: &str) -> Outcome {
    run(
        &format!("cargo build --release --target wasm32-unknown-unknown -p {package}"),
        cargo().args([
            "build",
            "--release",
            "--target",
            "wasm32-unknown-unknown",
            "-p",
            package,
        ]),
    )?;
    let wasm = format!("target/wasm32-unknown-unknown/release/{artifact}.wasm");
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
    )
}

/// `cargo xtask build`.
fn build() -> Outcome {
    model::model()?;
    wasm_module("sightline-web", "sightline_web", "web/pkg")?;
    // The learned detector: a second module, loaded lazily by the page (tract is megabytes).
    wasm_module("sightline-web-ssd", "sightline_web_ssd", "web/pkg-ssd")?;
    render_sample()?;
    write_precache()?;
    let mut sizes = tool("node");
    sizes.args([
        "web/tools/sizes.mjs",
        "web/pkg/sightline_web_bg.wasm",
        "web/pkg-ssd/sightline_web_ssd_bg.wasm",
        crate::model::MODEL_OUT,
        "--",
        "web/pkg/sightline_web.js",
        "web/pkg-ssd/sightline_web_ssd.js",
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
            other => {
                return Err(Failure {
                    step: "serve".into(),
                    reason: format!("unknown option {other}"),
                })
            }
        }
    }
    build()?;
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
    fs::create_dir_all(&dir).map_err(|err| Failure {
        step: "certificate".into(),
        reason: err.to_string(),
    })?;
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

/// `cargo xtask test`: every check, in order, stopping at the first failure.
fn test() -> Outcome {
    run(
        "cargo fmt --check",
        cargo().args(["fmt", "--all", "--check"]),
    )?;
    run(
        "node --test web/tests/ (the page's feedback logic)",
        tool("node").args(["--test", "web/tests/"]),
    )?;
    run(
        "cargo clippy --workspace --all-targets -- -D warnings",
        cargo().args([
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ]),
    )?;
    run(
        "cargo clippy --target wasm32-unknown-unknown -p sightline-web -- -D warnings",
        cargo().args([
            "clippy",
            "--target",
            "wasm32-unknown-unknown",
            "-p",
            "sightline-web",
            "--",
            "-D",
            "warnings",
        ]),
    )?;
    // The learned detector's tests read the model file.
    model::model()?;
    run(
        "cargo test --workspace",
        cargo().args(["test", "--workspace"]),
    )?;
    wasm_tests(
        "WASM boundary tests in headless Chromium (WASM_BINDGEN_USE_BROWSER=1)",
        "sightline-web",
        true,
    )?;
    // The SIMD128 paths of the vision kernels exist only on wasm32: test them there, in Node.
    wasm_tests("WASM SIMD kernel tests in Node", "sightline-bench", false)?;
    build()?;
    run(
        "node --test --test-concurrency=1 tests/e2e/",
        tool("node").args(["--test", "--test-concurrency=1", "tests/e2e/"]),
    )
}

/// Runs the wasm32 tests of `package` (in headless Chromium when `in_browser`, else in Node)
/// and fails when none ran: a runner that finds no browser or no tests must not look green.
fn wasm_tests(step: &str, package: &str, in_browser: bool) -> Result<(), Failure> {
    let mut command = cargo();
    if in_browser {
        command.env("WASM_BINDGEN_USE_BROWSER", "1");
    }
    command.args(["test", "--target", "wasm32-unknown-unknown", "-p", package]);
    let output = run_capturing(step, &mut command)?;
    let passed = passed_tests(&output);
    if passed == 0 {
        return Err(Failure {
            step: step.into(),
            reason: "ran 0 tests (is chromedriver on PATH? are the tests wasm_bindgen_test?)"
                .into(),
        });
    }
    eprintln!("{step}: {passed} passed");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_passed_tests_over_every_binary() {
        let output = "running 0 tests\ntest result: ok. 0 passed; 0 failed\n\
                      running 6 tests\ntest result: ok. 6 passed; 0 failed; 0 ignored\n";
        assert_eq!(passed_tests(output), 6);
        assert_eq!(passed_tests("no tests here"), 0);
    }

    #[test]
    fn fnv1a_matches_the_published_vectors() {
        let basis = 0xcbf2_9ce4_8422_2325;
        assert_eq!(fnv1a(basis, b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(basis, b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(basis, b"foobar"), 0x8594_4171_f739_67e8);
    }
}
