//! Builds `dist/PneumaticPlatform.fmu`, `dist/CascadeController.fmu`,
//! `dist/MotionSystem.fmu` and `dist/MotionCueing.fmu`, each with binaries for linux64,
//! win64 and darwin64 (SPEC §10).
//!
//! Usage: `cargo run --release -p fmu-build [-- --platforms linux64,win64,darwin64]`.
//!
//! Every platform is built by default, because an FMU is meant to be handed to other people's
//! tools, most of them on Windows or macOS. A machine that lacks a platform's toolchain stops
//! the build before anything is compiled, with the command that installs it
//! (`scripts/setup-cross` installs them all); `--platforms linux64` builds fewer, for a
//! quick local build. It also writes each model's generated modelDescription.xml into
//! `modelDescription/` (committed, so a description change shows in review).

mod platforms;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use platforms::{Crate, Platform, Toolchain};
use pneumatic_platform::fmi::documentation_html;
use pneumatic_platform::fmi::fmi2::model_description::model_description_xml;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{ControllerFmu, CueingFmu, MotionSystemFmu, PlantFmu};
use zip::write::SimpleFileOptions;

const USAGE: &str = "usage: fmu-build [--platforms LIST]
  LIST: comma-separated FMI platforms, default linux64,win64,darwin64";

/// A model and the cdylib crate that exports it.
struct FmuTarget {
    model_identifier: &'static str,
    package: &'static str,
    library: &'static str,
    description: fn() -> Result<String, String>,
    documentation: fn() -> String,
}

fn target_of<M: FmuModel>(package: &'static str, library: &'static str) -> FmuTarget {
    FmuTarget {
        model_identifier: M::MODEL_IDENTIFIER,
        package,
        library,
        description: || model_description_xml::<M>().map_err(|e| e.to_string()),
        documentation: documentation_html::<M>,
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

/// The platforms asked for on the command line; `None` for `--help`.
fn parse_platforms(args: &[String]) -> Result<Option<Vec<Platform>>, String> {
    let mut chosen = None;
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        let list = match arg.as_str() {
            "-h" | "--help" => return Ok(None),
            "--platforms" => args
                .next()
                .ok_or_else(|| format!("--platforms needs a list\n{USAGE}"))?
                .as_str(),
            other => other
                .strip_prefix("--platforms=")
                .ok_or_else(|| format!("unknown argument {other:?}\n{USAGE}"))?,
        };
        let mut platforms = Vec::new();
        for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            let platform = Platform::parse(name).ok_or_else(|| {
                format!("unknown platform {name:?}: expected linux64, win64 or darwin64")
            })?;
            if !platforms.contains(&platform) {
                platforms.push(platform);
            }
        }
        if platforms.is_empty() {
            return Err(format!("--platforms names no platform\n{USAGE}"));
        }
        chosen = Some(platforms);
    }
    Ok(Some(chosen.unwrap_or_else(|| platforms::ALL.to_vec())))
}

/// The message for a machine that lacks some of what `chosen` needs: each missing piece,
/// the commands that install them, and the platforms that could be built instead.
fn missing_message(chosen: &[Platform], missing: &[platforms::Missing]) -> String {
    let mut message = String::from("cannot build every platform asked for on this machine:\n");
    let mut commands: Vec<&str> = Vec::new();
    for m in missing {
        message.push_str(&format!("  {}: {} is missing\n", m.platform, m.what));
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
        .filter(|p| !missing.iter().any(|m| m.platform == **p))
        .map(|p| p.name())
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
    let Some(chosen) = parse_platforms(&args)? else {
        println!("{USAGE}");
        return Ok(());
    };
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("fmu-build has no parent directory")?
        .to_path_buf();
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|d| if d.is_absolute() { d } else { root.join(d) })
        .unwrap_or_else(|| root.join("target"));
    let targets = [
        target_of::<PlantFmu>("pneumatic-platform-fmu", "pneumatic_platform_fmu"),
        target_of::<ControllerFmu>("cascade-controller-fmu", "cascade_controller_fmu"),
        target_of::<MotionSystemFmu>("motion-system-fmu", "motion_system_fmu"),
        target_of::<CueingFmu>("motion-cueing-fmu", "motion_cueing_fmu"),
    ];

    let toolchain = Toolchain::find(&root, &target_dir)?;
    let missing: Vec<_> = chosen.iter().flat_map(|&p| toolchain.missing(p)).collect();
    if !missing.is_empty() {
        return Err(missing_message(&chosen, &missing));
    }

    let crates: Vec<Crate> = targets
        .iter()
        .map(|t| Crate {
            package: t.package,
            library: t.library,
            model_identifier: t.model_identifier,
        })
        .collect();
    // files[p][t]: target t's library for platform chosen[p]. linux64 (cargo-zigbuild) is
    // one build; the others are one cargo build together (see Toolchain::build).
    let (linux, others): (Vec<Platform>, Vec<Platform>) =
        chosen.iter().partition(|p| **p == Platform::Linux64);
    let mut files: Vec<(Platform, Vec<PathBuf>)> = Vec::new();
    for group in [linux, others] {
        if group.is_empty() {
            continue;
        }
        let start = Instant::now();
        let built = toolchain.build(&group, &crates)?;
        let names: Vec<String> = group
            .iter()
            .map(|p| format!("{p} ({})", p.description()))
            .collect();
        println!(
            "fmu-build: built {} in {:.0} s",
            names.join(", "),
            start.elapsed().as_secs_f64()
        );
        files.extend(group.into_iter().zip(built));
    }
    // In the order asked for.
    files.sort_by_key(|(p, _)| chosen.iter().position(|c| c == p));
    // binaries[t][p]: target t's library for platform chosen[p].
    let mut binaries: Vec<Vec<Vec<u8>>> = vec![Vec::new(); targets.len()];
    for (_, platform_files) in &files {
        for (t, file) in platform_files.iter().enumerate() {
            let bytes =
                fs::read(file).map_err(|e| format!("cannot read {}: {e}", file.display()))?;
            binaries[t].push(bytes);
        }
    }

    let dist = root.join("dist");
    fs::create_dir_all(&dist).map_err(|e| format!("cannot create {}: {e}", dist.display()))?;
    fs::create_dir_all(root.join("modelDescription"))
        .map_err(|e| format!("cannot create modelDescription/: {e}"))?;
    for (target, binaries) in targets.iter().zip(&binaries) {
        let xml = (target.description)()?;
        let xml_path = root
            .join("modelDescription")
            .join(format!("{}.xml", target.model_identifier));
        write_file(&xml_path, xml.as_bytes())?;
        let documentation = (target.documentation)();
        let fmu_path = dist.join(format!("{}.fmu", target.model_identifier));
        let mut entries: Vec<(String, &[u8])> =
            vec![("modelDescription.xml".into(), xml.as_bytes())];
        for (platform, bytes) in chosen.iter().zip(binaries) {
            let name = format!(
                "binaries/{}/{}.{}",
                platform.name(),
                target.model_identifier,
                platform.suffix()
            );
            entries.push((name, bytes));
        }
        entries.push(("documentation/index.html".into(), documentation.as_bytes()));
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
    let built: Vec<&str> = chosen.iter().map(|p| p.name()).collect();
    let left_out: Vec<&str> = platforms::ALL
        .iter()
        .filter(|p| !chosen.contains(p))
        .map(|p| p.name())
        .collect();
    if left_out.is_empty() {
        println!("fmu-build: the FMUs carry {}", built.join(", "));
    } else {
        println!(
            "fmu-build: the FMUs carry {} only (--platforms); left out: {}",
            built.join(", "),
            left_out.join(", ")
        );
    }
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

    #[test]
    fn every_platform_by_default() {
        assert_eq!(
            parse_platforms(&[]),
            Ok(Some(vec![
                Platform::Linux64,
                Platform::Win64,
                Platform::Darwin64
            ]))
        );
    }

    #[test]
    fn platforms_as_listed_without_repeats() {
        assert_eq!(
            parse_platforms(&args(&["--platforms", "win64,linux64,win64"])),
            Ok(Some(vec![Platform::Win64, Platform::Linux64]))
        );
        assert_eq!(
            parse_platforms(&args(&["--platforms=darwin64"])),
            Ok(Some(vec![Platform::Darwin64]))
        );
        assert_eq!(parse_platforms(&args(&["--help"])), Ok(None));
    }

    #[test]
    fn unknown_platforms_and_arguments_are_refused() {
        let unknown = parse_platforms(&args(&["--platforms", "linux32"])).unwrap_err();
        assert!(
            unknown.contains("unknown platform \"linux32\""),
            "{unknown}"
        );
        assert!(parse_platforms(&args(&["--platforms", ","])).is_err());
        assert!(parse_platforms(&args(&["--platforms"])).is_err());
        assert!(parse_platforms(&args(&["--release"])).is_err());
    }

    #[test]
    fn a_missing_toolchain_names_its_install_command_and_what_can_be_built() {
        let missing = [platforms::Missing {
            platform: Platform::Win64,
            what: "x86_64-w64-mingw32-gcc".into(),
            install: "apt-get install -y gcc-mingw-w64-x86-64".into(),
        }];
        let message = missing_message(&platforms::ALL, &missing);
        assert!(
            message.contains("win64: x86_64-w64-mingw32-gcc is missing"),
            "{message}"
        );
        assert!(
            message.contains("\n  apt-get install -y gcc-mingw-w64-x86-64\n"),
            "{message}"
        );
        assert!(
            message.ends_with("--platforms linux64,darwin64"),
            "{message}"
        );
        let only = missing_message(&[Platform::Win64], &missing);
        assert!(!only.contains("--platforms"), "{only}");
    }
}
