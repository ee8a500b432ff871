//! Reads every binary in the packaged FMUs and checks what SPEC §10 promises, in both
//! standards:
//!
//! - FMI 2.0 (`dist/*.fmu`: the linux64 ELF, the win64 PE and both slices of the darwin64
//!   universal Mach-O): each exports exactly the 34 fmi2 functions of FMI 2.0 Co-Simulation;
//! - FMI 3.0 (`dist/fmi3/*.fmu`: the x86_64-linux and aarch64-linux ELFs, the x86_64-windows
//!   PE, the x86_64-darwin and aarch64-darwin thin Mach-O dylibs): each exports exactly the 75
//!   functions declared in `third_party/fmi3/headers/fmi3Functions.h`, read from the header
//!   here, not listed by hand;
//!
//! and every binary depends only on the platform's system libraries, is stripped, and runs on
//! the oldest system promised (glibc 2.17 on both Linux architectures, macOS 10.12 on x86_64
//! and 11.0 on arm64); every arm64 Mach-O carries a valid ad-hoc code signature (macOS on
//! Apple silicon refuses to load code without one); each FMU is at most 4 MB. The darwin
//! binaries cannot run here, so this is all that is checked of them.
//!
//! Parsing is done with the `object` crate (ELF, PE and Mach-O, including the dyld exports
//! trie and the ELF version-needs table), the code signature by hand below (a SuperBlob and
//! a CodeDirectory of SHA-256 page hashes, which `object` does not interpret).
//!
//! The tests that read `dist/` are ignored by plain `cargo test`: they need the FMUs built
//! for every platform (`cargo run --release -p fmu-build`); `scripts/test-platforms` (part
//! of `scripts/run-tests`) runs them.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

#[path = "support/fmu_files.rs"]
mod fmu_files;

use std::collections::BTreeSet;

use fmu_files::{fmu_binary, fmu_path, Standard, MODEL_IDENTIFIERS};
use object::macho;
use object::read::elf::{Dyn, ElfFile64, FileHeader, SectionHeader};
use object::read::macho::{
    FatArch, LoadCommandVariant, MachHeader, MachOFatFile32, MachOFile64, Nlist,
};
use object::read::pe::PeFile64;
use object::{Endianness, LittleEndian, Object, ObjectSection, ObjectSegment};
use sha2::{Digest, Sha256};

/// The functions an FMI 2.0 Co-Simulation FMU exports, from the standard (sections 2.1 and
/// 4.2): the common functions and the Co-Simulation ones, and nothing of Model Exchange.
const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// An FMU is handed around by mail and repositories; the issue caps each at 4 MB.
const MAX_FMU_BYTES: u64 = 4_000_000;

fn expected_exports(prefix: &str) -> BTreeSet<String> {
    FMI2_CS_FUNCTIONS
        .iter()
        .map(|f| format!("{prefix}{f}"))
        .collect()
}

/// The functions `fmi3Functions.h` declares: its `#define fmi3X fmi3FullName(fmi3X)` lines,
/// one per function of the standard (the header's own list, which masters look names up by).
fn header_functions(header: &str) -> BTreeSet<String> {
    header
        .lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            if words.next()? != "#define" {
                return None;
            }
            let name = words.next()?;
            let full = words.next()?;
            (full == format!("fmi3FullName({name})")).then(|| name.to_owned())
        })
        .collect()
}

/// The fmi3 functions every FMI 3 binary exports, read from the vendored FMI 3.0.2 header.
fn fmi3_functions() -> BTreeSet<String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("third_party/fmi3/headers/fmi3Functions.h");
    let header =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    header_functions(&header)
}

fn expected_fmi3_exports(prefix: &str) -> BTreeSet<String> {
    fmi3_functions()
        .iter()
        .map(|f| format!("{prefix}{f}"))
        .collect()
}

#[test]
fn the_fmi3_header_declares_75_functions() {
    let functions = fmi3_functions();
    assert_eq!(functions.len(), 75, "{functions:?}");
    for name in [
        "fmi3GetVersion",
        "fmi3InstantiateCoSimulation",
        "fmi3InstantiateModelExchange",
        "fmi3GetFloat64",
        "fmi3DoStep",
        "fmi3GetIntervalFraction",
        "fmi3SerializeFMUState",
    ] {
        assert!(functions.contains(name), "{name}");
    }
    // The macro that builds the names, and other defines, are not functions.
    assert!(!functions.contains("fmi3FullName"));
    let parsed = header_functions(
        "#define fmi3DoStep   fmi3FullName(fmi3DoStep)\n\
         #define fmi3FullName(name) name\n\
         #define fmi3True true\n\
         /* #define fmi3Old fmi3FullName(fmi3Other) */",
    );
    assert_eq!(parsed, BTreeSet::from(["fmi3DoStep".to_owned()]));
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// An export's name; an export by ordinal only is a failure (FMI masters look functions up
/// by name).
fn export_name(export: object::Export) -> String {
    match export.name().name() {
        Some(name) => text(name),
        None => panic!("an export without a name: {export:?}"),
    }
}

/// Every FMU crate of the workspace (one cdylib each, FMI 2 in `fmus/*`, FMI 3 in
/// `fmus/fmi3/*`) is one this test knows, so a new FMU is not shipped unchecked. (dist/ may
/// hold FMUs other tools made.)
fn assert_every_crate_is_known(dir: &std::path::Path) {
    let crates = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().join("Cargo.toml").is_file())
        })
        .count();
    assert_eq!(
        crates,
        MODEL_IDENTIFIERS.len(),
        "FMU crates in {} vs {MODEL_IDENTIFIERS:?}",
        dir.display()
    );
}

/// Each FMU of `standard` holds its description, its documentation and one binary per
/// platform of the standard, nothing else, within the size limit.
fn assert_every_fmu_carries_every_platform(standard: Standard) {
    for identifier in MODEL_IDENTIFIERS {
        let path = standard.fmu_path(identifier);
        let size = std::fs::metadata(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .len();
        assert!(
            size <= MAX_FMU_BYTES,
            "{} is {size} bytes, over {MAX_FMU_BYTES}",
            path.display()
        );
        let names: BTreeSet<String> = standard
            .fmu_entries(identifier)
            .into_iter()
            .map(|(n, _)| n)
            .collect();
        let mut expected: BTreeSet<String> = ["modelDescription.xml", "documentation/index.html"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for (platform, suffix) in standard.platforms() {
            expected.insert(format!("binaries/{platform}/{identifier}.{suffix}"));
        }
        assert_eq!(names, expected, "{} entries", path.display());
    }
}

#[test]
#[ignore = "needs dist/*.fmu built for every platform; run by scripts/test-platforms"]
fn every_fmu_carries_every_platform_within_the_size_limit() {
    let fmus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fmus");
    assert_every_crate_is_known(&fmus);
    assert_every_fmu_carries_every_platform(Standard::Fmi2);
    // The FMI 2 files stay where users have them.
    assert_eq!(
        fmu_path("MotionSystem"),
        fmu_files::dist_dir().join("MotionSystem.fmu")
    );
}

#[test]
#[ignore = "needs dist/fmi3/*.fmu built for every platform; run by scripts/test-platforms"]
fn every_fmi3_fmu_carries_every_fmi3_platform_within_the_size_limit() {
    let fmus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fmus/fmi3");
    assert_every_crate_is_known(&fmus);
    assert_every_fmu_carries_every_platform(Standard::Fmi3);
    for identifier in MODEL_IDENTIFIERS {
        let xml = Standard::Fmi3.fmu_entry(identifier, "modelDescription.xml");
        let xml = String::from_utf8(xml).expect("UTF-8 modelDescription.xml");
        assert!(
            xml.contains("fmiVersion=\"3.0\""),
            "{identifier}: not an FMI 3.0 description"
        );
        assert!(
            xml.contains(&format!("modelIdentifier=\"{identifier}\"")),
            "{identifier}: modelIdentifier"
        );
    }
}

// ----- linux64: ELF --------------------------------------------------------------------

/// The shared objects of glibc itself: what every glibc system has, in the version the
/// binary was linked for.
const GLIBC_LIBRARIES: [&str; 6] = [
    "libc.so.6",
    "libm.so.6",
    "libpthread.so.0",
    "libdl.so.2",
    "librt.so.1",
    "ld-linux-x86-64.so.2",
];

/// `GLIBC_2.17` → (2, 17); `None` for anything that is not a glibc version.
fn glibc_version(name: &str) -> Option<(u32, u32)> {
    let mut parts = name.strip_prefix("GLIBC_")?.split('.');
    let major = parts.next()?.parse().ok()?;
    let minor = parts.next().map_or(Some(0), |m| m.parse().ok())?;
    Some((major, minor))
}

/// The same for aarch64 Linux, whose dynamic loader has its own name.
const AARCH64_GLIBC_LIBRARIES: [&str; 6] = [
    "libc.so.6",
    "libm.so.6",
    "libpthread.so.0",
    "libdl.so.2",
    "librt.so.1",
    "ld-linux-aarch64.so.1",
];

#[test]
fn glibc_versions_are_parsed() {
    assert_eq!(glibc_version("GLIBC_2.17"), Some((2, 17)));
    assert_eq!(glibc_version("GLIBC_2.2.5"), Some((2, 2)));
    assert_eq!(glibc_version("GLIBC_2.34"), Some((2, 34)));
    assert!(glibc_version("GLIBC_2.34") > Some((2, 17)));
    assert_eq!(glibc_version("GLIBC_PRIVATE"), None);
    assert_eq!(glibc_version("GCC_3.0"), None);
}

/// A Linux architecture: its ELF machine and the shared objects of its glibc.
struct LinuxArch {
    machine: object::elf::Machine,
    glibc_libraries: &'static [&'static str],
}

const X86_64_LINUX: LinuxArch = LinuxArch {
    machine: object::elf::EM_X86_64,
    glibc_libraries: &GLIBC_LIBRARIES,
};

const AARCH64_LINUX: LinuxArch = LinuxArch {
    machine: object::elf::EM_AARCH64,
    glibc_libraries: &AARCH64_GLIBC_LIBRARIES,
};

#[test]
#[ignore = "needs dist/*.fmu built for every platform; run by scripts/test-platforms"]
fn linux64_exports_fmi2_only_needs_glibc_2_17_and_is_stripped() {
    for identifier in MODEL_IDENTIFIERS {
        let data = fmu_binary(identifier, "linux64");
        let what = format!("{identifier}.so (linux64)");
        check_elf(&what, &data, &X86_64_LINUX, &expected_exports(""));
    }
}

#[test]
#[ignore = "needs dist/fmi3/*.fmu built for every platform; run by scripts/test-platforms"]
fn fmi3_linux_binaries_export_fmi3_only_need_glibc_2_17_and_are_stripped() {
    let expected = expected_fmi3_exports("");
    for (platform, arch) in [
        ("x86_64-linux", X86_64_LINUX),
        ("aarch64-linux", AARCH64_LINUX),
    ] {
        for identifier in MODEL_IDENTIFIERS {
            let data = Standard::Fmi3.fmu_binary(identifier, platform);
            let what = format!("{identifier}.so ({platform})");
            check_elf(&what, &data, &arch, &expected);
        }
    }
}

/// A Linux shared object of `arch` that exports `expected` only, needs only glibc's own
/// libraries at symbol versions of glibc 2.17 or older, and is stripped.
fn check_elf(what: &str, data: &[u8], arch: &LinuxArch, expected: &BTreeSet<String>) {
    let file = ElfFile64::<Endianness>::parse(data).expect("an ELF64 file");
    let endian = file.endian();
    assert_eq!(file.elf_header().e_machine(endian), arch.machine, "{what}");
    assert_eq!(
        file.elf_header().e_type(endian),
        object::elf::ET_DYN,
        "{what}"
    );

    let exports: BTreeSet<String> = file
        .exports()
        .expect("exports")
        .map(|e| export_name(e.expect("export")))
        .collect();
    assert_eq!(&exports, expected, "{what}: exported symbols");

    let sections = file.elf_section_table();
    let (dynamic, strings_index) = sections
        .dynamic(endian, data)
        .expect("dynamic section")
        .expect("a shared object has a dynamic section");
    let strings = sections
        .strings(endian, data, strings_index)
        .expect("dynamic strings");
    let needed: Vec<String> = dynamic
        .iter()
        .filter(|d| d.tag(endian) == object::elf::DT_NEEDED)
        .map(|d| text(strings.get(d.val(endian) as u32).expect("NEEDED name")))
        .collect();
    assert!(
        needed.iter().any(|l| l == "libc.so.6"),
        "{what}: {needed:?}"
    );
    for library in &needed {
        assert!(
            arch.glibc_libraries.contains(&library.as_str()),
            "{what} needs {library}, which is not part of glibc"
        );
    }

    let (verneed, link) = sections
        .gnu_verneed(endian, data)
        .expect("version needs")
        .expect("a glibc library has version needs");
    let strings = sections
        .strings(endian, data, link)
        .expect("verneed strings");
    let mut newest = (0, 0);
    for need in verneed {
        let (need, auxes) = need.expect("verneed entry");
        let library = text(need.file(endian, strings).expect("verneed file"));
        assert!(
            arch.glibc_libraries.contains(&library.as_str()),
            "{what}: versions of {library}"
        );
        for aux in auxes {
            let name = text(
                aux.expect("vernaux")
                    .name(endian, strings)
                    .expect("version name"),
            );
            let version = glibc_version(&name)
                .unwrap_or_else(|| panic!("{what} needs {library} version {name}"));
            assert!(
                version <= (2, 17),
                "{what} needs {name} of {library}: newer than glibc 2.17"
            );
            newest = newest.max(version);
        }
    }
    // It does use versioned glibc symbols, so the check above had something to check.
    assert!(newest >= (2, 2), "{what}: newest glibc version {newest:?}");

    for section in sections.iter() {
        let name = text(
            sections
                .section_name(endian, section)
                .expect("section name"),
        );
        assert!(
            !name.starts_with(".debug") && !name.starts_with(".zdebug"),
            "{what} is not stripped: it has {name}"
        );
        assert_ne!(
            section.sh_type(endian),
            object::elf::SHT_SYMTAB,
            "{what} is not stripped: it has a symbol table ({name})"
        );
    }
}

// ----- win64: PE -----------------------------------------------------------------------

/// DLLs every 64-bit Windows (8 and later) has in system32, compared without case. Rust's
/// std for x86_64-pc-windows-gnu imports some of these; MinGW's own runtime DLLs
/// (libgcc_s_seh-1.dll, libwinpthread-1.dll) must not appear: no user has them.
const WINDOWS_SYSTEM_DLLS: [&str; 9] = [
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "userenv.dll",
    "ws2_32.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "shell32.dll",
];

fn is_windows_system_dll(name: &str) -> bool {
    let name = name.to_ascii_lowercase();
    // API sets (api-ms-win-core-synch-l1-2-0.dll …) are resolved by the loader to system
    // DLLs on every Windows that has them (8 and later).
    WINDOWS_SYSTEM_DLLS.contains(&name.as_str()) || name.starts_with("api-ms-win-")
}

#[test]
fn windows_system_dlls_are_told_from_others() {
    assert!(is_windows_system_dll("KERNEL32.dll"));
    assert!(is_windows_system_dll("api-ms-win-core-synch-l1-2-0.dll"));
    assert!(!is_windows_system_dll("libgcc_s_seh-1.dll"));
    assert!(!is_windows_system_dll("libwinpthread-1.dll"));
}

#[test]
#[ignore = "needs dist/*.fmu built for every platform; run by scripts/test-platforms"]
fn win64_exports_fmi2_only_imports_system_dlls_and_is_stripped() {
    for identifier in MODEL_IDENTIFIERS {
        let data = fmu_binary(identifier, "win64");
        check_pe(
            &format!("{identifier}.dll (win64)"),
            &data,
            &expected_exports(""),
        );
    }
}

#[test]
#[ignore = "needs dist/fmi3/*.fmu built for every platform; run by scripts/test-platforms"]
fn fmi3_windows_binaries_export_fmi3_only_import_system_dlls_and_are_stripped() {
    let expected = expected_fmi3_exports("");
    for identifier in MODEL_IDENTIFIERS {
        let data = Standard::Fmi3.fmu_binary(identifier, "x86_64-windows");
        check_pe(
            &format!("{identifier}.dll (x86_64-windows)"),
            &data,
            &expected,
        );
    }
}

/// An x86-64 DLL that exports `expected` only, imports only system DLLs and is stripped.
fn check_pe(what: &str, data: &[u8], expected: &BTreeSet<String>) {
    let file = PeFile64::parse(data).expect("a PE32+ file");
    let header = &file.nt_headers().file_header;
    assert_eq!(
        header.machine.get(LittleEndian),
        object::pe::IMAGE_FILE_MACHINE_AMD64,
        "{what}"
    );
    assert_ne!(
        header.characteristics.get(LittleEndian).0 & object::pe::IMAGE_FILE_DLL.0,
        0,
        "{what} is not a DLL"
    );

    let exports: BTreeSet<String> = file
        .exports()
        .expect("exports")
        .map(|e| export_name(e.expect("export")))
        .collect();
    assert_eq!(&exports, expected, "{what}: exported functions");

    let libraries: BTreeSet<String> = file
        .imports()
        .expect("imports")
        .map(|i| text(i.expect("import").library()))
        .collect();
    assert!(
        libraries
            .iter()
            .any(|l| l.eq_ignore_ascii_case("kernel32.dll")),
        "{what}: {libraries:?}"
    );
    for library in &libraries {
        assert!(
            is_windows_system_dll(library),
            "{what} imports {library}, not a system DLL"
        );
    }

    // Stripped: no COFF symbol table and no DWARF sections (MinGW's debug format, whose
    // long section names show as "/4", "/19", …).
    assert_eq!(
        header.pointer_to_symbol_table.get(LittleEndian),
        0,
        "{what}: COFF symbols"
    );
    assert_eq!(
        header.number_of_symbols.get(LittleEndian),
        0,
        "{what}: COFF symbols"
    );
    for section in file.sections() {
        let name = section.name().expect("section name");
        assert!(
            !name.starts_with(".debug") && !name.starts_with('/'),
            "{what} has {name}"
        );
    }
}

// ----- darwin64: universal Mach-O ------------------------------------------------------

/// A slice of the universal file: the architecture, and the minimum macOS (major, minor).
struct Slice {
    cputype: macho::CpuType,
    name: &'static str,
    minimum_macos: (u32, u32),
}

const SLICES: [Slice; 2] = [
    Slice {
        cputype: macho::CPU_TYPE_X86_64,
        name: "x86_64",
        minimum_macos: (10, 12),
    },
    Slice {
        cputype: macho::CPU_TYPE_ARM64,
        name: "arm64",
        minimum_macos: (11, 0),
    },
];

/// Mach-O versions are `xxxx.yy.zz` packed as nibbles: 0x000a0c00 is 10.12.0.
fn macos_version(packed: u32) -> (u32, u32) {
    (packed >> 16, (packed >> 8) & 0xff)
}

#[test]
fn packed_macos_versions_are_read() {
    assert_eq!(macos_version(0x000a_0c00), (10, 12));
    assert_eq!(macos_version(0x000b_0000), (11, 0));
}

#[test]
#[ignore = "needs dist/*.fmu built for every platform; run by scripts/test-platforms"]
fn darwin64_is_universal_exports_fmi2_only_and_links_libsystem_only() {
    for identifier in MODEL_IDENTIFIERS {
        let data = fmu_binary(identifier, "darwin64");
        let fat = MachOFatFile32::parse(&*data).expect("a universal (fat) Mach-O file");
        let cputypes: Vec<macho::CpuType> = fat.arches().iter().map(|a| a.cputype()).collect();
        assert_eq!(
            cputypes,
            SLICES.iter().map(|s| s.cputype).collect::<Vec<_>>(),
            "{identifier}.dylib: slices (x86_64, arm64)"
        );
        for (arch, slice) in fat.arches().iter().zip(&SLICES) {
            let what = format!("{identifier}.dylib [{}] (darwin64)", slice.name);
            let bytes = arch.data(&*data).expect("slice data");
            check_darwin_slice(&what, identifier, bytes, slice, &expected_exports("_"));
        }
    }
}

#[test]
#[ignore = "needs dist/fmi3/*.fmu built for every platform; run by scripts/test-platforms"]
fn fmi3_darwin_binaries_are_thin_export_fmi3_only_and_link_libsystem_only() {
    let expected = expected_fmi3_exports("_");
    for (platform, slice) in [
        ("x86_64-darwin", &SLICES[0]),
        ("aarch64-darwin", &SLICES[1]),
    ] {
        for identifier in MODEL_IDENTIFIERS {
            let data = Standard::Fmi3.fmu_binary(identifier, platform);
            assert!(
                MachOFatFile32::parse(&*data).is_err(),
                "{identifier}.dylib ({platform}) is universal: FMI 3 wants one architecture per folder"
            );
            let what = format!("{identifier}.dylib ({platform})");
            check_darwin_slice(&what, identifier, &data, slice, &expected);
        }
    }
}

/// One architecture's dylib (a slice of FMI 2's universal file, or an FMI 3 thin file): it
/// exports `expected` only, loads libSystem only, is named `@rpath/<identifier>.dylib`,
/// needs the slice's minimum macOS, is stripped and, on arm64, signed.
fn check_darwin_slice(
    what: &str,
    identifier: &str,
    bytes: &[u8],
    slice: &Slice,
    expected: &BTreeSet<String>,
) {
    let file = MachOFile64::<Endianness>::parse(bytes).expect("a 64-bit Mach-O slice");
    let endian = file.endian();
    assert_eq!(
        file.macho_header().cputype(endian),
        slice.cputype,
        "{what}: CPU type"
    );
    assert_eq!(
        file.macho_header().filetype(endian),
        macho::MH_DYLIB,
        "{what}: not a dylib"
    );

    let exports: BTreeSet<String> = file
        .exports()
        .expect("exports")
        .map(|e| export_name(e.expect("export")))
        .collect();
    assert_eq!(&exports, expected, "{what}: exports trie");

    let mut dylibs = Vec::new();
    let mut install_name = None;
    let mut minimum = None;
    let mut code_signature = None;
    let mut local_symbols = None;
    let mut symtab = None;
    let mut commands = file.macho_load_commands().expect("load commands");
    while let Some(command) = commands.next().expect("load command") {
        match command.variant().expect("load command variant") {
            LoadCommandVariant::Dylib(dylib) => dylibs.push(text(
                command.string(endian, dylib.dylib.name).expect("name"),
            )),
            LoadCommandVariant::IdDylib(dylib) => {
                install_name = Some(text(
                    command.string(endian, dylib.dylib.name).expect("name"),
                ))
            }
            LoadCommandVariant::Rpath(rpath) => panic!(
                "{what} has an LC_RPATH {}",
                text(command.string(endian, rpath.path).expect("path"))
            ),
            LoadCommandVariant::VersionMin(version) => {
                assert_eq!(
                    command.cmd(),
                    macho::LC_VERSION_MIN_MACOSX,
                    "{what}: not macOS"
                );
                minimum = Some(version.version.get(endian));
            }
            LoadCommandVariant::BuildVersion(build, _tools) => {
                assert_eq!(
                    build.platform.get(endian),
                    macho::PLATFORM_MACOS,
                    "{what}: not macOS"
                );
                minimum = Some(build.minos.get(endian));
            }
            LoadCommandVariant::LinkeditData(data) if command.cmd() == macho::LC_CODE_SIGNATURE => {
                code_signature = Some((data.dataoff.get(endian), data.datasize.get(endian)))
            }
            LoadCommandVariant::Dysymtab(dysymtab) => {
                local_symbols = Some(dysymtab.nlocalsym.get(endian))
            }
            LoadCommandVariant::Symtab(table) => symtab = Some(table),
            _ => {}
        }
    }
    assert_eq!(
        dylibs,
        ["/usr/lib/libSystem.B.dylib"],
        "{what}: linked libraries"
    );
    assert_eq!(
        install_name.as_deref(),
        Some(format!("@rpath/{identifier}.dylib").as_str()),
        "{what}: install name"
    );
    let minimum = minimum.unwrap_or_else(|| panic!("{what} names no minimum macOS"));
    assert_eq!(
        macos_version(minimum.0),
        slice.minimum_macos,
        "{what}: minimum macOS"
    );

    // Stripped: no local symbols, no debug-map (stab) entries, no DWARF.
    assert_eq!(local_symbols, Some(0), "{what}: local symbols");
    let symtab = symtab.unwrap_or_else(|| panic!("{what} has no LC_SYMTAB"));
    let symbols = symtab
        .symbols::<macho::MachHeader64<Endianness>, _>(endian, bytes)
        .expect("symbols");
    for symbol in symbols.iter() {
        assert!(!symbol.n_type().is_stab(), "{what}: a debug-map symbol");
    }
    for segment in file.segments() {
        assert_ne!(
            segment.name().ok().flatten(),
            Some("__DWARF"),
            "{what}: DWARF"
        );
    }
    for section in file.sections() {
        let name = section.name().unwrap_or("");
        assert!(!name.starts_with("__debug"), "{what}: debug section {name}");
    }

    match code_signature {
        Some((offset, size)) if slice.cputype == macho::CPU_TYPE_ARM64 => {
            check_code_signature(what, bytes, offset as usize, size as usize)
        }
        None if slice.cputype == macho::CPU_TYPE_ARM64 => {
            panic!("{what}: no code signature (arm64 requires one)")
        }
        // The x86_64 slice may go unsigned: Intel Macs load unsigned code.
        _ => {}
    }
}

// ----- the arm64 code signature ----------------------------------------------------------

const CSMAGIC_EMBEDDED_SIGNATURE: u32 = 0xfade_0cc0;
const CSMAGIC_CODEDIRECTORY: u32 = 0xfade_0c02;
const CSSLOT_CODEDIRECTORY: u32 = 0;
const CS_ADHOC: u32 = 0x2;
const CS_LINKER_SIGNED: u32 = 0x2_0000;
const CS_HASHTYPE_SHA256: u8 = 2;

fn be32(bytes: &[u8], at: usize) -> u32 {
    u32::from_be_bytes(bytes[at..at + 4].try_into().expect("4 bytes"))
}

/// The embedded signature at `offset` (LC_CODE_SIGNATURE) is a SuperBlob holding a
/// CodeDirectory whose code slots are the SHA-256 of every page of the file before the
/// signature. Checks it is ad-hoc and linker-made (what ld64 writes without an identity)
/// and recomputes every page hash: a binary changed after linking (stripped, patched,
/// install name rewritten) fails here as it would fail to load on an Apple-silicon Mac.
fn check_code_signature(what: &str, bytes: &[u8], offset: usize, size: usize) {
    let blob = &bytes[offset..offset + size];
    assert_eq!(
        be32(blob, 0),
        CSMAGIC_EMBEDDED_SIGNATURE,
        "{what}: signature magic"
    );
    let count = be32(blob, 8) as usize;
    let directory = (0..count)
        .map(|i| (be32(blob, 12 + 8 * i), be32(blob, 16 + 8 * i) as usize))
        .find(|(slot, _)| *slot == CSSLOT_CODEDIRECTORY)
        .map(|(_, at)| &blob[at..])
        .unwrap_or_else(|| panic!("{what}: no CodeDirectory"));
    assert_eq!(
        be32(directory, 0),
        CSMAGIC_CODEDIRECTORY,
        "{what}: CodeDirectory magic"
    );
    let flags = be32(directory, 12);
    assert_ne!(flags & CS_ADHOC, 0, "{what}: not ad-hoc signed");
    assert_ne!(flags & CS_LINKER_SIGNED, 0, "{what}: not linker-signed");
    let hash_offset = be32(directory, 16) as usize;
    let code_slots = be32(directory, 28) as usize;
    let code_limit = be32(directory, 32) as usize;
    let hash_size = directory[36] as usize;
    let hash_type = directory[37];
    let page_size = 1usize << directory[39];
    assert_eq!(hash_type, CS_HASHTYPE_SHA256, "{what}: hash type");
    assert_eq!(hash_size, 32, "{what}: hash size");
    assert_eq!(
        code_limit, offset,
        "{what}: the signature covers the file up to itself"
    );
    assert_eq!(
        code_slots,
        code_limit.div_ceil(page_size),
        "{what}: code slots"
    );
    for page in 0..code_slots {
        let start = page * page_size;
        let end = (start + page_size).min(code_limit);
        let stored = &directory[hash_offset + page * hash_size..][..hash_size];
        let actual = Sha256::digest(&bytes[start..end]);
        assert_eq!(
            stored,
            actual.as_slice(),
            "{what}: hash of page {page} (bytes {start}..{end})"
        );
    }
}

#[test]
fn a_page_changed_after_signing_is_caught() {
    // A one-page file and its signature, laid out as ld64 writes it, then one byte flipped.
    let page = vec![7u8; 4096];
    let mut directory = vec![0u8; 44];
    directory[0..4].copy_from_slice(&CSMAGIC_CODEDIRECTORY.to_be_bytes());
    directory[12..16].copy_from_slice(&(CS_ADHOC | CS_LINKER_SIGNED).to_be_bytes());
    directory[16..20].copy_from_slice(&44u32.to_be_bytes());
    directory[28..32].copy_from_slice(&1u32.to_be_bytes());
    directory[32..36].copy_from_slice(&4096u32.to_be_bytes());
    directory[36] = 32;
    directory[37] = CS_HASHTYPE_SHA256;
    directory[39] = 12;
    directory.extend_from_slice(&Sha256::digest(&page));
    let mut blob = Vec::new();
    blob.extend_from_slice(&CSMAGIC_EMBEDDED_SIGNATURE.to_be_bytes());
    blob.extend_from_slice(&((20 + directory.len()) as u32).to_be_bytes());
    blob.extend_from_slice(&1u32.to_be_bytes());
    blob.extend_from_slice(&CSSLOT_CODEDIRECTORY.to_be_bytes());
    blob.extend_from_slice(&20u32.to_be_bytes());
    blob.extend_from_slice(&directory);
    let mut file = page.clone();
    file.extend_from_slice(&blob);
    check_code_signature("intact", &file, 4096, blob.len());
    file[100] ^= 1;
    let changed =
        std::panic::catch_unwind(|| check_code_signature("changed", &file, 4096, blob.len()));
    assert!(changed.is_err(), "a changed page passed");
}
