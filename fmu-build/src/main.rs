//! Builds the five FMUs (`PneumaticPlatform`, `CascadeController`, `MotionSystem`,
//! `MotionCueing`, `CueingChain`) in both standards (SPEC §10): FMI 2.0 in `dist/<Model>.fmu` with binaries
//! for linux64, win64 and darwin64 (universal), FMI 3.0 in `dist/fmi3/<Model>.fmu` with
//! binaries for x86_64-linux, aarch64-linux, x86_64-windows, x86_64-darwin and
//! aarch64-darwin.
//!
//! Usage: `cargo run --release -p fmu-build [-- --standards fmi2,fmi3 --platforms LIST]`
//! (`--help` lists the platforms and how the two standards' names map onto the targets).
//!
//! Every standard and platform is built by default, because an FMU is meant to be handed to
//! other people's tools, most of them on Windows or macOS. Each Rust target is compiled once
//! for both standards (`platforms::Toolchain::build`). A machine that lacks a target's
//! toolchain stops the build before anything is compiled, with the command that installs it
//! (`scripts/setup-cross` installs them all); `--platforms linux64` builds fewer, for a quick
//! local build. It also writes each model's generated modelDescription.xml into
//! `modelDescription/` (FMI 2) and `modelDescription/fmi3/` (FMI 3), committed, so a
//! description change shows in review.

mod platforms;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use platforms::{Crate, Platform, Standard, Target, Toolchain, ALL_TARGETS};
use pneumatic_platform::fmi::documentation_html;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};
use zip::write::SimpleFileOptions;

/// `--help`: the options, and every platform under both standards' names, made from the
/// platform tables so it cannot drift from them.
fn usage() -> String {
    let mut text = String::from(
        "usage: fmu-build [--standards LIST] [--platforms LIST]

--standards LIST  comma-separated, default fmi2,fmi3:
    fmi2  dist/<Model>.fmu       FMI 2.0 Co-Simulation
    fmi3  dist/fmi3/<Model>.fmu  FMI 3.0 Co-Simulation
--platforms LIST  comma-separated, default all. A platform named in either standard names a
                  Rust target, which is built once for both standards:
    FMI 3           FMI 2      Rust target                runs on
",
    );
    for target in ALL_TARGETS {
        let fmi2 = platforms::FMI2_PLATFORMS
            .iter()
            .find(|p| p.targets.contains(&target))
            .map_or("-".to_owned(), |p| {
                if p.targets.len() > 1 {
                    format!("{}*", p.folder)
                } else {
                    p.folder.to_owned()
                }
            });
        text.push_str(&format!(
            "    {:<15} {:<10} {:<26} {}\n",
            target.name(),
            fmi2,
            target.triple(),
            target.description()
        ));
    }
    text.push_str(
        "  * FMI 2's darwin64 is one universal file of both darwin targets: `darwin64` names
    both, and the FMI 2 FMUs carry darwin64 only when both are built.
  FMI 2 has no name for aarch64-linux: that target is in the FMI 3 FMUs only.
  The Linux targets are built by cargo-zigbuild against glibc 2.17, x86_64-windows by cargo
  with MinGW-w64, the darwin targets by cargo with rust-lld (scripts/setup-cross installs all).",
    );
    text
}

/// What the command line asks for.
#[derive(Debug, PartialEq)]
struct Options {
    standards: Vec<Standard>,
    /// In [`ALL_TARGETS`] order.
    targets: Vec<Target>,
}

/// A model in one standard and the cdylib crate that exports it.
struct FmuTarget {
    standard: Standard,
    model_identifier: &'static str,
    package: &'static str,
    library: &'static str,
    description: fn() -> Result<String, String>,
    documentation: fn() -> String,
}

fn fmi2_target<M: FmuModel>(package: &'static str, library: &'static str) -> FmuTarget {
    FmuTarget {
        standard: Standard::Fmi2,
        model_identifier: M::MODEL_IDENTIFIER,
        package,
        library,
        description: || {
            pneumatic_platform::fmi::fmi2::model_description::model_description_xml::<M>()
                .map_err(|e| e.to_string())
        },
        documentation: documentation_html::<M>,
    }
}

fn fmi3_target<M: FmuModel>(package: &'static str, library: &'static str) -> FmuTarget {
    FmuTarget {
        standard: Standard::Fmi3,
        model_identifier: M::MODEL_IDENTIFIER,
        package,
        library,
        description: || {
            pneumatic_platform::fmi::fmi3::model_description::model_description_xml::<M>()
                .map_err(|e| e.to_string())
        },
        documentation: documentation_html::<M>,
    }
}

/// Every FMU of `standard`.
fn fmu_targets(standard: Standard) -> Vec<FmuTarget> {
    match standard {
        Standard::Fmi2 => vec![
            fmi2_target::<PlantFmu>("pneumatic-platform-fmu", "pneumatic_platform_fmu"),
            fmi2_target::<ControllerFmu>("cascade-controller-fmu", "cascade_controller_fmu"),
            fmi2_target::<MotionSystemFmu>("motion-system-fmu", "motion_system_fmu"),
            fmi2_target::<CueingFmu>("motion-cueing-fmu", "motion_cueing_fmu"),
            fmi2_target::<CueingChainFmu>("cueing-chain-fmu", "cueing_chain_fmu"),
        ],
        Standard::Fmi3 => vec![
            fmi3_target::<PlantFmu>("pneumatic-platform-fmi3-fmu", "pneumatic_platform_fmi3"),
            fmi3_target::<ControllerFmu>("cascade-controller-fmi3-fmu", "cascade_controller_fmi3"),
            fmi3_target::<MotionSystemFmu>("motion-system-fmi3-fmu", "motion_system_fmi3"),
            fmi3_target::<CueingFmu>("motion-cueing-fmi3-fmu", "motion_cueing_fmi3"),
            fmi3_target::<CueingChainFmu>("cueing-chain-fmi3-fmu", "cueing_chain_fmi3"),
        ],
    }
}

fn main() {
    // rustc runs this program as the darwin linker too (platforms::link_darwin).
    if let Some(code) = platforms::link_darwin() {
        std::process::exit(code);
    }
    if let Err(message) = run() {
        eprintln!("fmu-build: {message}");
        std::process::exit(1);
    }
}

/// The comma-separated names of `list`, each parsed by `parse`, without repeats; `what`
/// names them in messages.
fn parse_list<T: PartialEq>(
    list: &str,
    what: &str,
    parse: impl Fn(&str) -> Result<Vec<T>, String>,
) -> Result<Vec<T>, String> {
    let mut items = Vec::new();
    for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        for item in parse(name)? {
            if !items.contains(&item) {
                items.push(item);
            }
        }
    }
    if items.is_empty() {
        return Err(format!("--{what} names none\n{}", usage()));
    }
    Ok(items)
}

/// The options of the command line; `None` for `--help`.
fn parse_options(args: &[String]) -> Result<Option<Options>, String> {
    let mut standards = None;
    let mut targets = None;
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        if arg == "-h" || arg == "--help" {
            return Ok(None);
        }
        let (option, value) = match arg.split_once('=') {
            Some((option, value)) => (option, value),
            None => {
                let value = match arg.as_str() {
                    "--standards" | "--platforms" => args
                        .next()
                        .ok_or_else(|| format!("{arg} needs a list\n{}", usage()))?,
                    other => return Err(format!("unknown argument {other:?}\n{}", usage())),
                };
                (arg.as_str(), value.as_str())
            }
        };
        match option {
            "--standards" => {
                standards = Some(parse_list(value, "standards", |name| {
                    Standard::parse(name)
                        .map(|s| vec![s])
                        .ok_or_else(|| format!("unknown standard {name:?}: expected fmi2 or fmi3"))
                })?)
            }
            "--platforms" => {
                targets = Some(parse_list(value, "platforms", |name| {
                    platforms::targets_named(name)
                        .map(<[Target]>::to_vec)
                        .ok_or_else(|| {
                            format!(
                                "unknown platform {name:?}: expected one of {} (FMI 3) or {} (FMI 2)",
                                names(Standard::Fmi3.platforms()),
                                names(Standard::Fmi2.platforms())
                            )
                        })
                })?)
            }
            other => return Err(format!("unknown argument {other:?}\n{}", usage())),
        }
    }
    let mut standards = standards.unwrap_or_else(|| Standard::ALL.to_vec());
    standards.sort_by_key(|s| Standard::ALL.iter().position(|a| a == s));
    let mut targets = targets.unwrap_or_else(|| ALL_TARGETS.to_vec());
    targets.sort();
    Ok(Some(Options { standards, targets }))
}

fn names(platforms: &[Platform]) -> String {
    platforms
        .iter()
        .map(|p| p.folder)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The platforms of `standard` whose every target is among `targets`.
fn platforms_of(standard: Standard, targets: &[Target]) -> Vec<Platform> {
    standard
        .platforms()
        .iter()
        .filter(|p| p.is_made_of(targets))
        .copied()
        .collect()
}

/// What each standard asked for carries with `targets`, or why a standard would carry
/// nothing.
fn plan(options: &Options) -> Result<Vec<(Standard, Vec<Platform>)>, String> {
    let mut plan = Vec::new();
    for &standard in &options.standards {
        let platforms = platforms_of(standard, &options.targets);
        if platforms.is_empty() {
            let asked: Vec<&str> = options.targets.iter().map(|t| t.name()).collect();
            return Err(format!(
                "the {} FMUs would carry no binaries: {} has no platform made of {} only \
                 (its platforms: {}); add one of those to --platforms, or leave {} out of \
                 --standards",
                standard.title(),
                standard.title(),
                asked.join(", "),
                names(standard.platforms()),
                standard.name()
            ));
        }
        plan.push((standard, platforms));
    }
    Ok(plan)
}

/// The message for a machine that lacks some of what the targets need: each missing piece,
/// the commands that install them, and the targets that could be built instead.
fn missing_message(chosen: &[Target], missing: &[platforms::Missing]) -> String {
    let mut message = String::from("cannot build every platform asked for on this machine:\n");
    let mut commands: Vec<&str> = Vec::new();
    for m in missing {
        message.push_str(&format!("  {}: {} is missing\n", m.target, m.what));
        if !commands.contains(&m.install.as_str()) {
            commands.push(&m.install);
        }
    }
    message.push_str("Install with\n");
    for command in commands {
        message.push_str(&format!("  {command}\n"));
    }
    message.push_str("(scripts/setup-cross installs every cross toolchain)");
    let buildable: Vec<&str> = chosen
        .iter()
        .filter(|t| !missing.iter().any(|m| m.target == **t))
        .map(|t| t.name())
        .collect();
    if !buildable.is_empty() {
        message.push_str(&format!(
            ", or build fewer platforms: --platforms {}",
            buildable.join(",")
        ));
    }
    message
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(options) = parse_options(&args)? else {
        println!("{}", usage());
        return Ok(());
    };
    let plan = plan(&options)?;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("fmu-build has no parent directory")?
        .to_path_buf();
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|d| if d.is_absolute() { d } else { root.join(d) })
        .unwrap_or_else(|| root.join("target"));

    // The targets some chosen platform is made of (a lone darwin target asked for with FMI 2
    // only makes no platform, so it is not built).
    let targets: Vec<Target> = options
        .targets
        .iter()
        .copied()
        .filter(|t| {
            plan.iter()
                .any(|(_, ps)| ps.iter().any(|p| p.targets.contains(t)))
        })
        .collect();
    let universal = plan
        .iter()
        .any(|(_, ps)| ps.iter().any(|p| p.targets.len() > 1));
    let toolchain = Toolchain::find(&root, &target_dir)?;
    let missing: Vec<_> = targets
        .iter()
        .flat_map(|&t| toolchain.missing(t, universal))
        .collect();
    if !missing.is_empty() {
        return Err(missing_message(&targets, &missing));
    }

    let fmus: Vec<FmuTarget> = plan.iter().flat_map(|(s, _)| fmu_targets(*s)).collect();
    let crates: Vec<Crate> = fmus
        .iter()
        .map(|t| Crate {
            package: t.package,
            library: t.library,
            model_identifier: t.model_identifier,
        })
        .collect();
    let start = Instant::now();
    // built[i][f]: the library of fmus[f] for targets[i].
    let built = toolchain.build(&targets, &crates, |group, seconds| {
        let names: Vec<String> = group
            .iter()
            .map(|t| format!("{t} ({})", t.description()))
            .collect();
        println!("fmu-build: built {} in {seconds:.0} s", names.join(", "));
    })?;
    let file_of = |target: Target, f: usize| -> &PathBuf {
        let i = targets.iter().position(|t| *t == target).expect("built");
        &built[i][f]
    };
    // FMI 2's darwin64: each FMI 2 library's two darwin slices joined.
    let fmi2_darwin: Vec<(usize, PathBuf)> = match plan
        .iter()
        .flat_map(|(_, ps)| ps)
        .find(|p| p.targets.len() > 1)
    {
        Some(darwin64) => {
            let indices: Vec<usize> = (0..fmus.len())
                .filter(|&f| fmus[f].standard == Standard::Fmi2)
                .collect();
            let fmi2_crates: Vec<Crate> = indices
                .iter()
                .map(|&f| Crate {
                    package: crates[f].package,
                    library: crates[f].library,
                    model_identifier: crates[f].model_identifier,
                })
                .collect();
            let slices: Vec<Vec<PathBuf>> = darwin64
                .targets
                .iter()
                .map(|&t| indices.iter().map(|&f| file_of(t, f).clone()).collect())
                .collect();
            let slices: Vec<&[PathBuf]> = slices.iter().map(Vec::as_slice).collect();
            let files = toolchain.lipo(&fmi2_crates, &slices)?;
            indices.into_iter().zip(files).collect()
        }
        None => Vec::new(),
    };

    for (standard, platforms) in &plan {
        let (dist, descriptions) = match standard {
            Standard::Fmi2 => (root.join("dist"), root.join("modelDescription")),
            Standard::Fmi3 => (
                root.join("dist").join("fmi3"),
                root.join("modelDescription").join("fmi3"),
            ),
        };
        for dir in [&dist, &descriptions] {
            fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
        for (f, fmu) in fmus.iter().enumerate() {
            if fmu.standard != *standard {
                continue;
            }
            let xml = (fmu.description)()?;
            let xml_path = descriptions.join(format!("{}.xml", fmu.model_identifier));
            write_file(&xml_path, xml.as_bytes())?;
            let documentation = (fmu.documentation)();
            let mut binaries: Vec<(String, Vec<u8>)> = Vec::new();
            for platform in platforms {
                let file = match platform.targets {
                    [target] => file_of(*target, f),
                    _ => fmi2_darwin
                        .iter()
                        .find(|(i, _)| *i == f)
                        .map(|(_, file)| file)
                        .ok_or("no darwin64 file")?,
                };
                let bytes =
                    fs::read(file).map_err(|e| format!("cannot read {}: {e}", file.display()))?;
                let name = format!(
                    "binaries/{}/{}.{}",
                    platform.folder, fmu.model_identifier, platform.suffix
                );
                binaries.push((name, bytes));
            }
            let mut entries: Vec<(String, &[u8])> =
                vec![("modelDescription.xml".into(), xml.as_bytes())];
            entries.extend(binaries.iter().map(|(n, b)| (n.clone(), b.as_slice())));
            entries.push(("documentation/index.html".into(), documentation.as_bytes()));
            let fmu_path = dist.join(format!("{}.fmu", fmu.model_identifier));
            write_zip(&fmu_path, &entries)?;
            let names: Vec<&str> = entries.iter().map(|(name, _)| name.as_str()).collect();
            println!(
                "wrote {} ({} bytes: {})",
                relative(&fmu_path, &root),
                fs::metadata(&fmu_path).map(|m| m.len()).unwrap_or(0),
                names.join(", ")
            );
            println!("wrote {}", relative(&xml_path, &root));
        }
        let carried: Vec<&str> = platforms.iter().map(|p| p.folder).collect();
        let left_out: Vec<&str> = standard
            .platforms()
            .iter()
            .filter(|p| !platforms.contains(p))
            .map(|p| p.folder)
            .collect();
        if left_out.is_empty() {
            println!(
                "fmu-build: the {} FMUs carry {}",
                standard.title(),
                carried.join(", ")
            );
        } else {
            println!(
                "fmu-build: the {} FMUs carry {} only (--platforms); left out: {}",
                standard.title(),
                carried.join(", "),
                left_out.join(", ")
            );
        }
    }
    println!(
        "fmu-build: {} in {:.0} s",
        plan.iter()
            .map(|(s, _)| s.title())
            .collect::<Vec<_>>()
            .join(" and "),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn write_zip(path: &Path, entries: &[(String, &[u8])]) -> Result<(), String> {
    let file =
        fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .and_then(|_| zip.write_all(bytes).map_err(Into::into))
            .map_err(|e| format!("cannot add {name} to {}: {e}", path.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("cannot finish {}: {e}", path.display()))?;
    Ok(())
}

fn relative(path: &Path, root: &Path) -> String {
    path.strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    fn folders(platforms: &[Platform]) -> Vec<&str> {
        platforms.iter().map(|p| p.folder).collect()
    }

    #[test]
    fn both_standards_and_every_platform_by_default() {
        let options = parse_options(&[]).unwrap().unwrap();
        assert_eq!(options.standards, [Standard::Fmi2, Standard::Fmi3]);
        assert_eq!(options.targets, ALL_TARGETS);
        let plan = plan(&options).unwrap();
        assert_eq!(folders(&plan[0].1), ["linux64", "win64", "darwin64"]);
        assert_eq!(
            folders(&plan[1].1),
            [
                "x86_64-linux",
                "aarch64-linux",
                "x86_64-windows",
                "x86_64-darwin",
                "aarch64-darwin"
            ]
        );
    }

    #[test]
    fn either_standards_names_pick_the_same_targets() {
        let targets = |list: &str| {
            parse_options(&args(&["--platforms", list]))
                .unwrap()
                .unwrap()
                .targets
        };
        assert_eq!(targets("linux64"), targets("x86_64-linux"));
        assert_eq!(targets("win64"), [Target::X86_64Windows]);
        assert_eq!(
            targets("win64,linux64,x86_64-windows"),
            targets("linux64,win64")
        );
        assert_eq!(
            targets("darwin64"),
            [Target::X86_64Darwin, Target::Aarch64Darwin]
        );
        assert_eq!(targets("darwin64"), targets("aarch64-darwin,x86_64-darwin"));
        let options = parse_options(&args(&["--platforms=linux64,aarch64-linux"]))
            .unwrap()
            .unwrap();
        let plan = plan(&options).unwrap();
        assert_eq!(folders(&plan[0].1), ["linux64"]);
        assert_eq!(folders(&plan[1].1), ["x86_64-linux", "aarch64-linux"]);
        assert_eq!(parse_options(&args(&["--help"])), Ok(None));
    }

    #[test]
    fn fmi2_carries_darwin64_only_with_both_slices() {
        let options = parse_options(&args(&["--platforms", "win64,x86_64-darwin"]))
            .unwrap()
            .unwrap();
        let plan = plan(&options).unwrap();
        assert_eq!(folders(&plan[0].1), ["win64"]);
        assert_eq!(folders(&plan[1].1), ["x86_64-windows", "x86_64-darwin"]);
    }

    #[test]
    fn a_standard_without_binaries_is_refused() {
        let options = parse_options(&args(&["--platforms", "aarch64-linux"]))
            .unwrap()
            .unwrap();
        let refused = plan(&options).unwrap_err();
        assert!(
            refused.contains("FMI 2.0 FMUs would carry no binaries"),
            "{refused}"
        );
        let options = parse_options(&args(&[
            "--platforms",
            "aarch64-linux",
            "--standards",
            "fmi3",
        ]))
        .unwrap()
        .unwrap();
        assert_eq!(options.standards, [Standard::Fmi3]);
        assert_eq!(folders(&plan(&options).unwrap()[0].1), ["aarch64-linux"]);
    }

    #[test]
    fn unknown_names_and_arguments_are_refused() {
        let unknown = parse_options(&args(&["--platforms", "linux32"])).unwrap_err();
        assert!(
            unknown.contains("unknown platform \"linux32\""),
            "{unknown}"
        );
        assert!(
            unknown.contains("aarch64-linux") && unknown.contains("win64"),
            "{unknown}"
        );
        let unknown = parse_options(&args(&["--standards", "fmi1"])).unwrap_err();
        assert!(unknown.contains("unknown standard \"fmi1\""), "{unknown}");
        assert!(parse_options(&args(&["--platforms", ","])).is_err());
        assert!(parse_options(&args(&["--standards", ""])).is_err());
        assert!(parse_options(&args(&["--platforms"])).is_err());
        assert!(parse_options(&args(&["--release"])).is_err());
        assert!(parse_options(&args(&["--release=1"])).is_err());
    }

    #[test]
    fn the_help_maps_every_target_to_both_standards_names() {
        let help = usage();
        for line in [
            "x86_64-linux    linux64    x86_64-unknown-linux-gnu   x86-64 Linux",
            "aarch64-linux   -          aarch64-unknown-linux-gnu  64-bit Arm Linux",
            "x86_64-windows  win64      x86_64-pc-windows-gnu      x86-64 Windows",
            "x86_64-darwin   darwin64*  x86_64-apple-darwin        macOS 10.12+ on Intel",
            "aarch64-darwin  darwin64*  aarch64-apple-darwin       macOS 11+ on Apple silicon",
        ] {
            assert!(help.contains(line), "{line:?} not in\n{help}");
        }
    }

    #[test]
    fn a_missing_toolchain_names_its_install_command_and_what_can_be_built() {
        let missing = [platforms::Missing {
            target: Target::X86_64Windows,
            what: "x86_64-w64-mingw32-gcc".into(),
            install: "apt-get install -y gcc-mingw-w64-x86-64".into(),
        }];
        let message = missing_message(&ALL_TARGETS, &missing);
        assert!(
            message.contains("x86_64-windows: x86_64-w64-mingw32-gcc is missing"),
            "{message}"
        );
        assert!(
            message.contains("\n  apt-get install -y gcc-mingw-w64-x86-64\n"),
            "{message}"
        );
        assert!(
            message
                .ends_with("--platforms x86_64-linux,aarch64-linux,x86_64-darwin,aarch64-darwin"),
            "{message}"
        );
        let only = missing_message(&[Target::X86_64Windows], &missing);
        assert!(!only.contains("--platforms"), "{only}");
    }
}
