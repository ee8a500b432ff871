//! The packaged FMUs in `dist/` (FMI 2.0) and `dist/fmi3/` (FMI 3.0) and the binaries inside
//! them, for the platform tests.
#![allow(dead_code)]

use std::io::Read;
use std::path::{Path, PathBuf};

use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

/// The model identifiers of every FMU the project ships (fmu-build's list), the same in both
/// standards.
pub const MODEL_IDENTIFIERS: [&str; 5] = [
    PlantFmu::MODEL_IDENTIFIER,
    ControllerFmu::MODEL_IDENTIFIER,
    MotionSystemFmu::MODEL_IDENTIFIER,
    CueingFmu::MODEL_IDENTIFIER,
    CueingChainFmu::MODEL_IDENTIFIER,
];

/// The FMI 2.0 platform folders every FMU carries (SPEC §10), with their library suffix.
pub const PLATFORMS: [(&str, &str); 3] =
    [("linux64", "so"), ("win64", "dll"), ("darwin64", "dylib")];

/// The FMI 3.0 platform folders every FMI 3 FMU carries, with their library suffix: one thin
/// binary per architecture (FMI 3 has no universal darwin file).
pub const FMI3_PLATFORMS: [(&str, &str); 5] = [
    ("x86_64-linux", "so"),
    ("aarch64-linux", "so"),
    ("x86_64-windows", "dll"),
    ("x86_64-darwin", "dylib"),
    ("aarch64-darwin", "dylib"),
];

/// Which standard's FMUs: `dist/*.fmu` or `dist/fmi3/*.fmu`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    pub fn dist_dir(self) -> PathBuf {
        match self {
            Standard::Fmi2 => dist_dir(),
            Standard::Fmi3 => dist_dir().join("fmi3"),
        }
    }

    pub fn platforms(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Standard::Fmi2 => &PLATFORMS,
            Standard::Fmi3 => &FMI3_PLATFORMS,
        }
    }

    /// `dist/<identifier>.fmu` or `dist/fmi3/<identifier>.fmu`.
    pub fn fmu_path(self, identifier: &str) -> PathBuf {
        self.dist_dir().join(format!("{identifier}.fmu"))
    }

    /// Every entry of an FMU, name and bytes, in archive order.
    pub fn fmu_entries(self, identifier: &str) -> Vec<(String, Vec<u8>)> {
        let path = self.fmu_path(identifier);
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

    /// The library suffix of `platform` (`linux64`, `aarch64-linux`, …).
    pub fn suffix(self, platform: &str) -> &'static str {
        self.platforms()
            .iter()
            .find(|(p, _)| *p == platform)
            .map(|(_, s)| *s)
            .unwrap_or_else(|| panic!("unknown {self:?} platform {platform}"))
    }

    /// The entry of `identifier`'s FMU named `name`.
    pub fn fmu_entry(self, identifier: &str, name: &str) -> Vec<u8> {
        self.fmu_entries(identifier)
            .into_iter()
            .find(|(entry, _)| *entry == name)
            .map(|(_, bytes)| bytes)
            .unwrap_or_else(|| {
                panic!(
                    "{} has no {name}: was it built with --platforms or --standards? Build \
                     everything: cargo run --release -p fmu-build",
                    self.fmu_path(identifier).display()
                )
            })
    }

    /// The binary of `identifier` for `platform`, from its FMU.
    pub fn fmu_binary(self, identifier: &str, platform: &str) -> Vec<u8> {
        let name = format!("binaries/{platform}/{identifier}.{}", self.suffix(platform));
        self.fmu_entry(identifier, &name)
    }

    /// Unpacks every FMU's `platform` binary into `dir` (created), named as in the FMU,
    /// with its modelDescription.xml beside it as `<identifier>.xml`.
    pub fn unpack_platform(self, platform: &str, dir: &Path) {
        std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        for identifier in MODEL_IDENTIFIERS {
            let path = dir.join(format!("{identifier}.{}", self.suffix(platform)));
            std::fs::write(&path, self.fmu_binary(identifier, platform))
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let xml = dir.join(format!("{identifier}.xml"));
            std::fs::write(&xml, self.fmu_entry(identifier, "modelDescription.xml"))
                .unwrap_or_else(|e| panic!("{}: {e}", xml.display()));
        }
    }
}

pub fn dist_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("dist")
}

/// `dist/<identifier>.fmu`.
pub fn fmu_path(identifier: &str) -> PathBuf {
    Standard::Fmi2.fmu_path(identifier)
}

/// Every entry of an FMI 2 FMU, name and bytes, in archive order.
pub fn fmu_entries(identifier: &str) -> Vec<(String, Vec<u8>)> {
    Standard::Fmi2.fmu_entries(identifier)
}

/// The library suffix of FMI 2 `platform` (`linux64`, …).
pub fn suffix(platform: &str) -> &'static str {
    Standard::Fmi2.suffix(platform)
}

/// The binary of `identifier` for FMI 2 `platform`, from its FMU.
pub fn fmu_binary(identifier: &str, platform: &str) -> Vec<u8> {
    Standard::Fmi2.fmu_binary(identifier, platform)
}

/// Unpacks every FMI 2 FMU's `platform` binary into `dir` (created), named as in the FMU.
pub fn unpack_platform(platform: &str, dir: &Path) {
    Standard::Fmi2.unpack_platform(platform, dir)
}
