//! The packaged FMUs in `dist/` and the binaries inside them, for the platform tests.
#![allow(dead_code)]

use std::io::Read;
use std::path::{Path, PathBuf};

use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{ControllerFmu, CueingFmu, MotionSystemFmu, PlantFmu};

/// The model identifiers of every FMU the project ships (fmu-build's list).
pub const MODEL_IDENTIFIERS: [&str; 4] = [
    PlantFmu::MODEL_IDENTIFIER,
    ControllerFmu::MODEL_IDENTIFIER,
    MotionSystemFmu::MODEL_IDENTIFIER,
    CueingFmu::MODEL_IDENTIFIER,
];

/// The FMI 2.0 platform folders every FMU carries (SPEC §10), with their library suffix.
pub const PLATFORMS: [(&str, &str); 3] =
    [("linux64", "so"), ("win64", "dll"), ("darwin64", "dylib")];

pub fn dist_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("dist")
}

/// `dist/<identifier>.fmu`.
pub fn fmu_path(identifier: &str) -> PathBuf {
    dist_dir().join(format!("{identifier}.fmu"))
}

/// Every entry of an FMU, name and bytes, in archive order.
pub fn fmu_entries(identifier: &str) -> Vec<(String, Vec<u8>)> {
    let path = fmu_path(identifier);
    let file = std::fs::File::open(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; build the FMUs first: cargo run --release -p fmu-build",
            path.display()
        )
    });
    let mut archive =
        zip::ZipArchive::new(file).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (0..archive.len())
        .map(|i| {
            let mut entry = archive.by_index(i).expect("zip entry");
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).expect("zip entry bytes");
            (entry.name().expect("entry name").into_owned(), bytes)
        })
        .collect()
}

/// The library suffix of `platform` (`linux64`, …).
pub fn suffix(platform: &str) -> &'static str {
    PLATFORMS
        .iter()
        .find(|(p, _)| *p == platform)
        .map(|(_, s)| *s)
        .unwrap_or_else(|| panic!("unknown platform {platform}"))
}

/// The binary of `identifier` for `platform`, from its FMU.
pub fn fmu_binary(identifier: &str, platform: &str) -> Vec<u8> {
    let name = format!("binaries/{platform}/{identifier}.{}", suffix(platform));
    fmu_entries(identifier)
        .into_iter()
        .find(|(entry, _)| *entry == name)
        .map(|(_, bytes)| bytes)
        .unwrap_or_else(|| {
            panic!(
                "{} has no {name}: was it built with --platforms? Build every platform: \
                 cargo run --release -p fmu-build",
                fmu_path(identifier).display()
            )
        })
}

/// Unpacks every FMU's `platform` binary into `dir` (created), named as in the FMU.
pub fn unpack_platform(platform: &str, dir: &Path) {
    std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for identifier in MODEL_IDENTIFIERS {
        let path = dir.join(format!("{identifier}.{}", suffix(platform)));
        std::fs::write(&path, fmu_binary(identifier, platform))
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}
