//! What the modelDescription XSD tests of both standards (`tests/model_description_xsd.rs`,
//! `tests/fmi3_model_description_xsd.rs`) share: the Python that has fmpy, and writing a
//! description to check.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// `$FMPY_PYTHON`, else the checkout's `.venv` (scripts/setup-python makes it).
pub fn python() -> PathBuf {
    if let Some(path) = std::env::var_os("FMPY_PYTHON") {
        return PathBuf::from(path);
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    assert!(
        venv.exists(),
        "no Python with fmpy: set FMPY_PYTHON to one, or create {} (pip install fmpy)",
        venv.display()
    );
    venv
}

/// Writes `xml` to `directory/name.xml`.
pub fn write(directory: &Path, name: &str, xml: &str) -> PathBuf {
    let path = directory.join(format!("{name}.xml"));
    std::fs::write(&path, xml).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    path
}
