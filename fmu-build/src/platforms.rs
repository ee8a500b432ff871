//! The FMI platforms the FMUs carry (SPEC §10), in both standards, the toolchain each needs
//! and how each is built.
//!
//! A *target* is one Rust compilation target; a *platform* is a `binaries/<folder>/` of one
//! standard. The two standards name the same machines differently, and FMI 2 has a universal
//! darwin file where FMI 3 has one thin dylib per architecture:
//!
//! | target (FMI 3 folder) | Rust target | FMI 2 folder |
//! |---|---|---|
//! | `x86_64-linux` | `x86_64-unknown-linux-gnu`, glibc 2.17 | `linux64` |
//! | `aarch64-linux` | `aarch64-unknown-linux-gnu`, glibc 2.17 | none (FMI 2 has no name for it) |
//! | `x86_64-windows` | `x86_64-pc-windows-gnu` | `win64` |
//! | `x86_64-darwin` | `x86_64-apple-darwin`, macOS 10.12+ | `darwin64` (x86_64 slice) |
//! | `aarch64-darwin` | `aarch64-apple-darwin`, macOS 11+ | `darwin64` (arm64 slice) |
//!
//! Each target is compiled once for both standards: the FMI 2 and the FMI 3 cdylib crates
//! of a target are built in the same cargo run, so they share every artifact but their own
//! few lines and the link. Every target is a cross build with the `dist` profile (release
//! without debug info, stripped), so none of them is the host's `release` build, which keeps
//! its debug info for profiling and serves the Rust tests:
//!
//! - the two Linux targets: cargo-zigbuild for `<target>.2.17`, both in one run. zig links
//!   against glibc 2.17's symbol versions, so the libraries load on RHEL 7/8 and Ubuntu 20.04,
//!   not only on the build machine's glibc, and zig's own static libunwind stands in for
//!   libgcc_s. Not Debian's `gcc-aarch64-linux-gnu` for aarch64: it links against Debian's
//!   aarch64 glibc 2.36, whose pthread and other symbols carry `GLIBC_2.34` versions, so the
//!   library would refuse to load on any glibc older than 2.34, and it needs libgcc_s.
//! - `x86_64-windows`: plain cargo for `x86_64-pc-windows-gnu`, linked by MinGW-w64; Rust links
//!   the GNU runtime statically, so the DLL needs only system DLLs.
//! - the two darwin targets: cargo for `x86_64-apple-darwin` (macOS 10.12+) and
//!   `aarch64-apple-darwin` (macOS 11+), linked by rust-lld as ld64.lld (through
//!   [`link_darwin`]) against zig's `libSystem.tbd` (there is no macOS SDK here). FMI 3 ships
//!   the thin dylibs; FMI 2's darwin64 is the two joined into one universal file by llvm-lipo.
//!   Not zig as the linker: it drops the exported-symbols list rustc gives it, and the dylib
//!   then exports some 2,000 Rust symbols. ld64.lld signs the arm64 file ad hoc, as macOS on
//!   Apple silicon requires; nothing may change the file after linking.
//!
//! The Windows and darwin targets are one cargo run together: each target's dependency chain
//! (wide → simba → nalgebra → this crate → the FMU crates, about a minute) is mostly serial,
//! so one run builds two targets at once on two cores, where runs in a row would leave a core
//! idle; the two Linux targets are one cargo-zigbuild run for the same reason.

use std::ffi::OsStr;
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The two FMI standards the FMUs are packaged in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    pub const ALL: [Standard; 2] = [Standard::Fmi2, Standard::Fmi3];

    pub fn name(self) -> &'static str {
        match self {
            Standard::Fmi2 => "fmi2",
            Standard::Fmi3 => "fmi3",
        }
    }

    /// "FMI 2.0", "FMI 3.0", for messages.
    pub fn title(self) -> &'static str {
        match self {
            Standard::Fmi2 => "FMI 2.0",
            Standard::Fmi3 => "FMI 3.0",
        }
    }

    pub fn parse(name: &str) -> Option<Standard> {
        Standard::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The platforms of this standard, in the order they are listed.
    pub fn platforms(self) -> &'static [Platform] {
        match self {
            Standard::Fmi2 => &FMI2_PLATFORMS,
            Standard::Fmi3 => &FMI3_PLATFORMS,
        }
    }
}

impl fmt::Display for Standard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One Rust compilation target of the shipped binaries; named by its FMI 3 platform folder.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Target {
    X86_64Linux,
    Aarch64Linux,
    X86_64Windows,
    X86_64Darwin,
    Aarch64Darwin,
}

/// Every target, in the order they are built and listed.
pub const ALL_TARGETS: [Target; 5] = [
    Target::X86_64Linux,
    Target::Aarch64Linux,
    Target::X86_64Windows,
    Target::X86_64Darwin,
    Target::Aarch64Darwin,
];

/// How a target is compiled and linked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Builder {
    /// cargo-zigbuild against glibc 2.17.
    Zig,
    /// Plain cargo with MinGW-w64 (Windows) or rust-lld (darwin) as the linker.
    Cargo,
}

impl Target {
    /// The FMI 3 platform folder, `binaries/<name>/`, which also names the target here.
    pub fn name(self) -> &'static str {
        match self {
            Target::X86_64Linux => "x86_64-linux",
            Target::Aarch64Linux => "aarch64-linux",
            Target::X86_64Windows => "x86_64-windows",
            Target::X86_64Darwin => "x86_64-darwin",
            Target::Aarch64Darwin => "aarch64-darwin",
        }
    }

    /// The Rust target triple.
    pub fn triple(self) -> &'static str {
        match self {
            Target::X86_64Linux => "x86_64-unknown-linux-gnu",
            Target::Aarch64Linux => "aarch64-unknown-linux-gnu",
            Target::X86_64Windows => "x86_64-pc-windows-gnu",
            Target::X86_64Darwin => "x86_64-apple-darwin",
            Target::Aarch64Darwin => "aarch64-apple-darwin",
        }
    }

    fn builder(self) -> Builder {
        match self {
            Target::X86_64Linux | Target::Aarch64Linux => Builder::Zig,
            _ => Builder::Cargo,
        }
    }

    /// cargo-zigbuild's spelling of "that target, linked against glibc 2.17".
    fn zig_triple(self) -> String {
        format!("{}.{GLIBC}", self.triple())
    }

    fn is_darwin(self) -> bool {
        matches!(self, Target::X86_64Darwin | Target::Aarch64Darwin)
    }

    /// The file cargo writes for cdylib `library`.
    fn library_file(self, library: &str) -> String {
        match self {
            Target::X86_64Linux | Target::Aarch64Linux => format!("lib{library}.so"),
            Target::X86_64Windows => format!("{library}.dll"),
            Target::X86_64Darwin | Target::Aarch64Darwin => format!("lib{library}.dylib"),
        }
    }

    /// What the binaries run on, for the build's report.
    pub fn description(self) -> &'static str {
        match self {
            Target::X86_64Linux => "x86-64 Linux, glibc 2.17 or newer",
            Target::Aarch64Linux => "64-bit Arm Linux, glibc 2.17 or newer",
            Target::X86_64Windows => "x86-64 Windows, system DLLs only",
            Target::X86_64Darwin => "macOS 10.12+ on Intel",
            Target::Aarch64Darwin => "macOS 11+ on Apple silicon",
        }
    }
}

impl fmt::Display for Target {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A `binaries/<folder>/` of one standard.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    pub standard: Standard,
    /// The folder name the standard prescribes.
    pub folder: &'static str,
    /// The shared-library suffix the standard prescribes for it.
    pub suffix: &'static str,
    /// The targets its file is made of: one, or darwin64's two slices.
    pub targets: &'static [Target],
}

/// FMI 2.0's platforms (its standard names, section 2.4).
pub const FMI2_PLATFORMS: [Platform; 3] = [
    Platform {
        standard: Standard::Fmi2,
        folder: "linux64",
        suffix: "so",
        targets: &[Target::X86_64Linux],
    },
    Platform {
        standard: Standard::Fmi2,
        folder: "win64",
        suffix: "dll",
        targets: &[Target::X86_64Windows],
    },
    Platform {
        standard: Standard::Fmi2,
        folder: "darwin64",
        suffix: "dylib",
        targets: &DARWIN_SLICES,
    },
];

/// FMI 3.0's platforms (its `<arch>-<sys>` tuples, section 2.5.1.4): one target each.
pub const FMI3_PLATFORMS: [Platform; 5] = [
    fmi3_platform(Target::X86_64Linux, "so"),
    fmi3_platform(Target::Aarch64Linux, "so"),
    fmi3_platform(Target::X86_64Windows, "dll"),
    fmi3_platform(Target::X86_64Darwin, "dylib"),
    fmi3_platform(Target::Aarch64Darwin, "dylib"),
];

const fn fmi3_platform(target: Target, suffix: &'static str) -> Platform {
    let targets: &'static [Target] = match target {
        Target::X86_64Linux => &[Target::X86_64Linux],
        Target::Aarch64Linux => &[Target::Aarch64Linux],
        Target::X86_64Windows => &[Target::X86_64Windows],
        Target::X86_64Darwin => &[Target::X86_64Darwin],
        Target::Aarch64Darwin => &[Target::Aarch64Darwin],
    };
    let folder = match target {
        Target::X86_64Linux => "x86_64-linux",
        Target::Aarch64Linux => "aarch64-linux",
        Target::X86_64Windows => "x86_64-windows",
        Target::X86_64Darwin => "x86_64-darwin",
        Target::Aarch64Darwin => "aarch64-darwin",
    };
    Platform {
        standard: Standard::Fmi3,
        folder,
        suffix,
        targets,
    }
}

impl Platform {
    /// Whether every target it is made of is among `targets`.
    pub fn is_made_of(&self, targets: &[Target]) -> bool {
        self.targets.iter().all(|t| targets.contains(t))
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.folder)
    }
}

/// The targets a `--platforms` name stands for: an FMI 3 folder name is its target, an FMI 2
/// name the targets of its file (`darwin64` is both darwin targets). `None` for a name of
/// neither standard.
pub fn targets_named(name: &str) -> Option<&'static [Target]> {
    Standard::ALL
        .iter()
        .flat_map(|s| s.platforms())
        .find(|p| p.folder == name)
        .map(|p| p.targets)
}

/// The darwin slices, in the order of FMI 2's universal file.
const DARWIN_SLICES: [Target; 2] = [Target::X86_64Darwin, Target::Aarch64Darwin];
/// The oldest macOS the darwin binaries run on: the oldest Rust's standard library supports
/// on x86_64. rustc raises it to 11.0, the first macOS on arm64, for that target.
const MACOS_DEPLOYMENT_TARGET: &str = "10.12";
/// The glibc whose symbol versions the Linux binaries need at most.
const GLIBC: &str = "2.17";
const MINGW_LINKER: &str = "x86_64-w64-mingw32-gcc";
/// The profile of every shipped binary (Cargo.toml: release without debug info, stripped).
pub const PROFILE: &str = "dist";
/// Set (to rust-lld's path) when this program runs as the darwin linker.
const LINKER_ENV: &str = "FMU_BUILD_RUST_LLD";
/// `library=ModelIdentifier,…`: the install name of each dylib, for the darwin linker.
const INSTALL_NAMES_ENV: &str = "FMU_BUILD_INSTALL_NAMES";

/// Something a target needs that this machine lacks, and the command that installs it.
pub struct Missing {
    pub target: Target,
    pub what: String,
    pub install: String,
}

/// A cdylib to build: its package, its library name and the model identifier it ships as.
pub struct Crate<'a> {
    pub package: &'a str,
    pub library: &'a str,
    pub model_identifier: &'a str,
}

/// Where the tools are. Found once, before anything is built, so a machine that lacks one
/// learns it at once and not after minutes of other targets' builds.
pub struct Toolchain {
    root: PathBuf,
    target_dir: PathBuf,
    cargo: String,
    sysroot: PathBuf,
    /// Directories searched for programs: the project's `.venv/bin` (where
    /// `scripts/setup-cross` puts cargo-zigbuild and zig) before `PATH`.
    search_path: Vec<PathBuf>,
    rust_lld: PathBuf,
    /// The command that runs zig: `zig`, or the `ziglang` module of the project's Python.
    zig: Option<Vec<String>>,
    cargo_zigbuild: Option<PathBuf>,
    lipo: Option<PathBuf>,
}

impl Toolchain {
    pub fn find(root: &Path, target_dir: &Path) -> Result<Toolchain, String> {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
        let sysroot = PathBuf::from(output_of(
            Command::new(&rustc).args(["--print", "sysroot"]),
        )?);
        let host = output_of(Command::new(&rustc).arg("-vV"))?
            .lines()
            .find_map(|l| l.strip_prefix("host: ").map(str::to_owned))
            .ok_or("rustc -vV names no host")?;
        let venv_bin = root.join(".venv").join("bin");
        let mut search_path = vec![venv_bin.clone()];
        if let Some(path) = std::env::var_os("PATH") {
            search_path.extend(std::env::split_paths(&path));
        }
        let find = |name: &str| {
            search_path
                .iter()
                .map(|d| d.join(name))
                .find(|p| p.is_file())
        };
        let zig = if let Some(zig) = find("zig") {
            Some(vec![zig.display().to_string()])
        } else {
            // The PyPI package `ziglang` (requirements-cross.txt) installs zig as a Python
            // module; cargo-zigbuild finds it the same way (`python3 -m ziglang`).
            let python = venv_bin.join("python3");
            let has_module = python.is_file()
                && Command::new(&python)
                    .args(["-c", "import ziglang"])
                    .output()
                    .is_ok_and(|o| o.status.success());
            has_module.then(|| vec![python.display().to_string(), "-m".into(), "ziglang".into()])
        };
        Ok(Toolchain {
            root: root.to_path_buf(),
            target_dir: target_dir.to_path_buf(),
            cargo,
            rust_lld: sysroot
                .join("lib/rustlib")
                .join(&host)
                .join("bin")
                .join("rust-lld"),
            sysroot,
            zig,
            cargo_zigbuild: find("cargo-zigbuild"),
            lipo: find("llvm-lipo-14").or_else(|| find("llvm-lipo")),
            search_path,
        })
    }

    fn has_std(&self, target: &str) -> bool {
        self.sysroot
            .join("lib/rustlib")
            .join(target)
            .join("lib")
            .is_dir()
    }

    fn on_path(&self, name: &str) -> bool {
        self.search_path.iter().any(|d| d.join(name).is_file())
    }

    /// What building `target` needs and this machine lacks, with the command that installs
    /// each; `lipo` when FMI 2's universal darwin64 file is to be made of it.
    pub fn missing(&self, target: Target, lipo: bool) -> Vec<Missing> {
        let mut missing = Vec::new();
        let mut need = |what: &str, install: &str| {
            missing.push(Missing {
                target,
                what: what.into(),
                install: install.into(),
            })
        };
        let pip =
            "scripts/setup-python && .venv/bin/python -m pip install -r requirements-cross.txt";
        if !self.has_std(target.triple()) {
            need(
                &format!("the Rust standard library for {}", target.triple()),
                &format!("rustup target add {}", target.triple()),
            );
        }
        match target {
            Target::X86_64Linux | Target::Aarch64Linux => {
                if self.cargo_zigbuild.is_none() {
                    need("cargo-zigbuild (links against glibc 2.17)", pip);
                }
                if self.zig.is_none() {
                    need("zig (the PyPI package ziglang)", pip);
                }
            }
            Target::X86_64Windows => {
                if !self.on_path(MINGW_LINKER) {
                    need(
                        "x86_64-w64-mingw32-gcc (MinGW-w64, the linker)",
                        "apt-get update && apt-get install -y gcc-mingw-w64-x86-64",
                    );
                }
            }
            Target::X86_64Darwin | Target::Aarch64Darwin => {
                if !self.rust_lld.is_file() {
                    need(
                        &format!("rust-lld (looked for {})", self.rust_lld.display()),
                        "rustup toolchain install stable  # rust-lld comes with rustup's toolchains",
                    );
                }
                if self.zig.is_none() {
                    need("zig (its libSystem.tbd stands in for the macOS SDK)", pip);
                }
                if lipo && self.lipo.is_none() {
                    need(
                        "llvm-lipo-14 (joins the two slices of FMI 2's darwin64)",
                        "apt-get update && apt-get install -y llvm-14",
                    );
                }
            }
        }
        missing
    }

    /// Builds the cdylibs `crates` for `targets`, grouped into as few cargo runs as the
    /// linkers allow (the Linux targets in one cargo-zigbuild run, the others in one cargo
    /// run), and returns, for each target in the order given, each library's file in the
    /// order of `crates`. `report` is called after each run with its targets and seconds.
    pub fn build(
        &self,
        targets: &[Target],
        crates: &[Crate],
        mut report: impl FnMut(&[Target], f64),
    ) -> Result<Vec<Vec<PathBuf>>, String> {
        for builder in [Builder::Zig, Builder::Cargo] {
            let group: Vec<Target> = targets
                .iter()
                .copied()
                .filter(|t| t.builder() == builder)
                .collect();
            if group.is_empty() {
                continue;
            }
            let start = std::time::Instant::now();
            let mut command = match builder {
                Builder::Zig => self.zig_command(&group)?,
                Builder::Cargo => self.cargo_build_command(&group, crates)?,
            };
            for c in crates {
                command.args(["-p", c.package]);
            }
            let names: Vec<&str> = group.iter().map(|t| t.name()).collect();
            let what = match builder {
                Builder::Zig => "cargo zigbuild",
                Builder::Cargo => "cargo build",
            };
            run(&mut command, &format!("{what} ({})", names.join(", ")))?;
            report(&group, start.elapsed().as_secs_f64());
        }
        Ok(targets
            .iter()
            .map(|t| {
                let dir = self.target_dir.join(t.triple()).join(PROFILE);
                crates
                    .iter()
                    .map(|c| dir.join(t.library_file(c.library)))
                    .collect()
            })
            .collect())
    }

    /// cargo-zigbuild for the Linux targets `group`, against glibc 2.17.
    fn zig_command(&self, group: &[Target]) -> Result<Command, String> {
        let zigbuild = self.cargo_zigbuild.as_ref().ok_or("no cargo-zigbuild")?;
        let mut command = self.cargo_command(zigbuild.as_os_str());
        command.args(["zigbuild", "--quiet", "--profile", PROFILE]);
        for target in group {
            command.args(["--target", &target.zig_triple()]);
        }
        Ok(command)
    }

    /// Plain cargo for the Windows and darwin targets `group`.
    fn cargo_build_command(&self, group: &[Target], crates: &[Crate]) -> Result<Command, String> {
        let mut command = self.cargo_command(self.cargo.as_ref());
        command.args(["build", "--quiet", "--profile", PROFILE]);
        for target in group {
            command.args(["--target", target.triple()]);
        }
        if group.iter().any(|t| t.is_darwin()) {
            let sdk = self.darwin_sdk()?;
            let this = std::env::current_exe()
                .map_err(|e| format!("cannot find fmu-build's own executable: {e}"))?;
            for target in group.iter().filter(|t| t.is_darwin()) {
                let variable = target.triple().to_uppercase().replace('-', "_");
                command
                    // This program is the linker (`link_darwin`), to give each dylib its
                    // install name; it runs rust-lld as ld64.lld.
                    .env(format!("CARGO_TARGET_{variable}_LINKER"), &this)
                    .env(
                        format!("CARGO_TARGET_{variable}_RUSTFLAGS"),
                        "-C linker-flavor=ld64.lld",
                    );
            }
            let names: Vec<String> = crates
                .iter()
                .map(|c| format!("{}={}", c.library, c.model_identifier))
                .collect();
            command
                .env(LINKER_ENV, &self.rust_lld)
                .env(INSTALL_NAMES_ENV, names.join(","))
                // rustc hands SDKROOT to ld64 as -syslibroot, and the deployment target as
                // -platform_version, the minimum macOS in the load commands.
                .env("SDKROOT", &sdk)
                .env("MACOSX_DEPLOYMENT_TARGET", MACOS_DEPLOYMENT_TARGET);
        }
        Ok(command)
    }

    /// A cargo (or cargo-zigbuild) command for a shipped build (the caller adds the
    /// subcommand): in the workspace, with the project's `.venv/bin` first on PATH, and
    /// without the caller's RUSTFLAGS, which would replace the per-target flags set here
    /// (and could carry `target-cpu=native`, which has no place in a binary for other
    /// machines).
    fn cargo_command(&self, program: &OsStr) -> Command {
        let mut command = Command::new(program);
        command
            .current_dir(&self.root)
            .env(
                "PATH",
                std::env::join_paths(&self.search_path).expect("PATH entries without ':'"),
            )
            .env_remove("RUSTFLAGS")
            .env_remove("CARGO_ENCODED_RUSTFLAGS");
        command
    }

    /// FMI 2's universal darwin64 file of each library: llvm-lipo joins `slices` (per
    /// darwin target in [`DARWIN_SLICES`] order, each library's thin dylib in the order of
    /// `crates`).
    pub fn lipo(&self, crates: &[Crate], slices: &[&[PathBuf]]) -> Result<Vec<PathBuf>, String> {
        let lipo = self.lipo.as_ref().ok_or("no llvm-lipo")?;
        let universal_dir = self.target_dir.join("darwin64").join(PROFILE);
        std::fs::create_dir_all(&universal_dir)
            .map_err(|e| format!("cannot create {}: {e}", universal_dir.display()))?;
        let mut universal = Vec::new();
        for (i, c) in crates.iter().enumerate() {
            let out = universal_dir.join(format!("lib{}.dylib", c.library));
            let mut command = Command::new(lipo);
            command
                .arg("-create")
                .args(slices.iter().map(|files| &files[i]))
                .arg("-output")
                .arg(&out);
            run(&mut command, "llvm-lipo -create (darwin64)")?;
            universal.push(out);
        }
        Ok(universal)
    }
    /// A stand-in for the macOS SDK that ld64 needs: `usr/lib/libSystem.tbd` (the text stub
    /// of libSystem, whose symbols every Mach-O program imports) from zig, with its
    /// `arm64e.x1` targets renamed `arm64`, which lld refuses otherwise; `libc.tbd` and
    /// `libm.tbd` are the same file, as on macOS, where both are libSystem.
    fn darwin_sdk(&self) -> Result<PathBuf, String> {
        let zig = self.zig.as_ref().ok_or("no zig")?;
        let mut command = Command::new(&zig[0]);
        command.args(&zig[1..]).arg("env").current_dir(&self.root);
        let env = output_of(&mut command)?;
        // `zig env` prints ZON (zig ≥ 0.14: `.lib_dir = "…",`) or JSON (`"lib_dir": "…",`),
        // the path relative to where it ran or absolute.
        let lib_dir = env
            .lines()
            .find_map(|line| {
                let line = line.trim();
                let rest = line
                    .strip_prefix(".lib_dir = ")
                    .or_else(|| line.strip_prefix("\"lib_dir\": "))?;
                Some(rest.trim_end_matches(',').trim_matches('"').to_owned())
            })
            .ok_or("`zig env` names no lib_dir")?;
        let tbd = self.root.join(lib_dir).join("libc/darwin/libSystem.tbd");
        let text = std::fs::read_to_string(&tbd)
            .map_err(|e| format!("cannot read {}: {e}", tbd.display()))?;
        let text = text.replace("arm64e.x1-", "arm64-");
        let sdk = self.target_dir.join("darwin-sdk");
        let lib = sdk.join("usr").join("lib");
        std::fs::create_dir_all(&lib)
            .map_err(|e| format!("cannot create {}: {e}", lib.display()))?;
        for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
            let path = lib.join(name);
            // Written only when it changes, so that an unchanged build stays unchanged.
            if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
                std::fs::write(&path, &text)
                    .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            }
        }
        Ok(sdk)
    }
}

/// Runs `command` and fails naming `what` if it does not succeed.
fn run(command: &mut Command, what: &str) -> Result<(), String> {
    let status = command
        .status()
        .map_err(|e| format!("cannot run {what}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

/// The trimmed standard output of `command`, which must succeed.
fn output_of(command: &mut Command) -> Result<String, String> {
    let output = command
        .output()
        .map_err(|e| format!("cannot run {:?}: {e}", command.get_program()))?;
    if !output.status.success() {
        return Err(format!(
            "{:?} failed ({}): {}",
            command.get_program(),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&output.stdout).trim().to_owned())
}

/// When rustc runs this program as the darwin linker (see [`Toolchain::build`]): runs
/// rust-lld (as ld64.lld) with rustc's arguments, adding `-install_name
/// @rpath/<ModelIdentifier>.dylib` for our dylibs, and returns its exit code; `None` when
/// this program was not started as a linker.
///
/// Why a linker of our own: ld64 records the output path as the dylib's install name
/// (`/…/target/…/deps/lib….dylib`, the build machine's path, meaningless on a user's Mac),
/// and a per-library `-install_name` cannot be given to one cargo run that builds all the
/// libraries (RUSTFLAGS apply to every crate; `cargo rustc` takes one package, and would
/// rebuild each FMU crate once more).
pub fn link_darwin() -> Option<i32> {
    let rust_lld = std::env::var_os(LINKER_ENV)?;
    let args: Vec<std::ffi::OsString> = std::env::args_os().skip(1).collect();
    let output = args
        .iter()
        .position(|a| a == "-o")
        .and_then(|i| args.get(i + 1))
        .and_then(|o| Path::new(o).file_name())
        .and_then(|name| name.to_str())
        .map(str::to_owned);
    let names = std::env::var(INSTALL_NAMES_ENV).unwrap_or_default();
    let mut command = Command::new(&rust_lld);
    // rustc names the flavor itself for ld64.lld (rust-lld picks its driver by it); an older
    // rustc might not.
    if args.first().is_none_or(|a| a != "-flavor") {
        command.args(["-flavor", "darwin"]);
    }
    command.args(&args);
    if let Some(identifier) = output.as_deref().and_then(|o| install_name(&names, o)) {
        command
            .arg("-install_name")
            .arg(format!("@rpath/{identifier}.dylib"));
    }
    match command.status() {
        Ok(status) => Some(status.code().unwrap_or(1)),
        Err(e) => {
            eprintln!("fmu-build (as the darwin linker): cannot run {rust_lld:?}: {e}");
            Some(1)
        }
    }
}

/// The model identifier of dylib `output` (`lib<library>.dylib`) in `names`
/// (`library=ModelIdentifier,…`).
fn install_name<'a>(names: &'a str, output: &str) -> Option<&'a str> {
    let library = output.strip_prefix("lib")?.strip_suffix(".dylib")?;
    names
        .split(',')
        .filter_map(|pair| pair.split_once('='))
        .find(|(l, _)| *l == library)
        .map(|(_, identifier)| identifier)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_platform_is_named_once_and_made_of_its_standard_targets() {
        let mut folders: Vec<&str> = Standard::ALL
            .iter()
            .flat_map(|s| s.platforms())
            .map(|p| p.folder)
            .collect();
        let count = folders.len();
        folders.sort();
        folders.dedup();
        assert_eq!(folders.len(), count, "a folder name in both standards");
        // FMI 3: one folder per target, named as the target.
        for (platform, target) in FMI3_PLATFORMS.iter().zip(ALL_TARGETS) {
            assert_eq!(platform.targets, [target]);
            assert_eq!(platform.folder, target.name());
            assert_eq!(platform.standard, Standard::Fmi3);
        }
        assert_eq!(targets_named("linux64"), Some(&[Target::X86_64Linux][..]));
        assert_eq!(targets_named("darwin64"), Some(&DARWIN_SLICES[..]));
        assert_eq!(
            targets_named("aarch64-linux"),
            Some(&[Target::Aarch64Linux][..])
        );
        assert_eq!(targets_named("linux32"), None);
        // Every target but aarch64-linux has an FMI 2 platform.
        for target in ALL_TARGETS {
            let fmi2 = FMI2_PLATFORMS.iter().any(|p| p.targets.contains(&target));
            assert_eq!(fmi2, target != Target::Aarch64Linux, "{target}");
        }
        assert_eq!(
            Target::Aarch64Linux.zig_triple(),
            "aarch64-unknown-linux-gnu.2.17"
        );
        assert_eq!(
            Target::X86_64Windows.library_file("motion_system_fmi3"),
            "motion_system_fmi3.dll"
        );
    }

    #[test]
    fn each_dylib_is_named_after_its_model() {
        let names = "pneumatic_platform_fmu=PneumaticPlatform,motion_system_fmu=MotionSystem";
        assert_eq!(
            install_name(names, "libmotion_system_fmu.dylib"),
            Some("MotionSystem")
        );
        assert_eq!(
            install_name(names, "libpneumatic_platform_fmu.dylib"),
            Some("PneumaticPlatform")
        );
        assert_eq!(install_name(names, "libother.dylib"), None);
        assert_eq!(install_name(names, "motion_system_fmu.dll"), None);
    }
}
