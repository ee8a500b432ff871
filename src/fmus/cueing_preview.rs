//! MotionCueing's preview (issue 22): a scripted or recorded drive packed into the FMU as
//! `resources/preview.csv`, which predictive cueing (`algorithm = 2`) plans against when the
//! parameter `preview` is true, instead of guessing the future from the cue now.
//!
//! The file is a vehicle-cue CSV ([`crate::cueing::evaluation::VEHICLE_CSV_HEADER`], read by
//! [`Manoeuvre::from_csv`], the reader of the in-process chain `platform cueing --preview`), at
//! a fixed name: the FMI layer has no String parameters. It is read when the FMU initializes,
//! once per instance, never on the hot path; it is a constant of the instance, not part of
//! the FMU state (a state restored runs with the preview of the instance it is restored into).

use std::fmt;
use std::path::Path;
use std::sync::Arc;

use crate::cueing::evaluation::Manoeuvre;

/// The preview's file name inside the FMU's `resources` folder.
pub const PREVIEW_FILE: &str = "preview.csv";
/// How messages name the file (as the FMU's archive lists it).
pub const PREVIEW_RESOURCE: &str = "resources/preview.csv";

/// What an instance takes from its resources: the directory the master gave, and the drive
/// once read from it. Shared (`Arc`) by the copies the FMI layer makes of the model, so a copy
/// (an FMU state, the candidate of an initialization) never reads the file again.
#[derive(Clone, Default)]
pub struct PreviewSource {
    directory: Option<Arc<str>>,
    drive: Option<Arc<Manoeuvre>>,
}

impl fmt::Debug for PreviewSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PreviewSource")
            .field("directory", &self.directory)
            .field(
                "drive",
                &self.drive.as_ref().map(|d| (&d.name, d.samples.len())),
            )
            .finish()
    }
}

impl PreviewSource {
    /// The instance's `resources` directory.
    pub fn set_directory(&mut self, directory: &str) {
        self.directory = Some(directory.into());
        self.drive = None;
    }

    /// The drive, read from the resources the first time it is asked for. The error names
    /// the file (its path) and, for a bad row, the line.
    pub fn drive(&mut self) -> Result<Arc<Manoeuvre>, String> {
        if let Some(drive) = &self.drive {
            return Ok(drive.clone());
        }
        let directory = self.directory.as_deref().ok_or_else(|| {
            format!(
                "preview = true, but the master gave no usable resources directory, so \
                 {PREVIEW_RESOURCE} cannot be read"
            )
        })?;
        let drive = Arc::new(read_drive(&Path::new(directory).join(PREVIEW_FILE))?);
        self.drive = Some(drive.clone());
        Ok(drive)
    }
}

/// Reads and checks the drive at `path`.
fn read_drive(path: &Path) -> Result<Manoeuvre, String> {
    let shown = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| {
        format!(
            "preview = true, but the drive {PREVIEW_RESOURCE} cannot be read ({shown}): {e}; \
             pack one with `platform-cosim cueing preview-fmu --drive DRIVE.csv`"
        )
    })?;
    let drive = Manoeuvre::from_csv("preview", &text)
        .map_err(|e| format!("preview: {PREVIEW_RESOURCE} ({shown}), {e}"))?;
    if drive.samples[0].0 < 0.0 {
        return Err(format!(
            "preview: {PREVIEW_RESOURCE} ({shown}), line 2: the drive starts at time {} s, \
             before its time 0 (preview_start)",
            drive.samples[0].0
        ));
    }
    Ok(drive)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn source_with(name: &str, text: Option<&str>) -> (tempdir::Dir, PreviewSource) {
        let dir = tempdir::Dir::new(name);
        if let Some(text) = text {
            std::fs::write(dir.path().join(PREVIEW_FILE), text).unwrap();
        }
        let mut source = PreviewSource::default();
        source.set_directory(&format!("{}/", dir.path().display()));
        (dir, source)
    }

    /// A directory of its own under the system's temporary directory, removed when dropped.
    mod tempdir {
        pub struct Dir(std::path::PathBuf);
        impl Dir {
            /// `name`: unique among the tests running at once.
            pub fn new(name: &str) -> Dir {
                let path = std::env::temp_dir()
                    .join(format!("cueing-preview-{}-{name}", std::process::id()));
                std::fs::create_dir_all(&path).unwrap();
                Dir(path)
            }
            pub fn path(&self) -> &std::path::Path {
                &self.0
            }
        }
        impl Drop for Dir {
            fn drop(&mut self) {
                let _ = std::fs::remove_dir_all(&self.0);
            }
        }
    }

    const GOOD: &str = "time,f_x,f_y,f_z,omega_x,omega_y,omega_z\n\
                        0,0,0,9.81,0,0,0\n\
                        0.5,-3,0,9.81,0,0,0\n";

    #[test]
    fn a_drive_is_read_once_and_shared_by_copies() {
        let (dir, mut source) = source_with("good", Some(GOOD));
        let drive = source.drive().unwrap();
        assert_eq!(drive.samples.len(), 2);
        assert_eq!(drive.samples[1].1.specific_force[0], -3.0);
        // The copy shares it: removing the file does not matter any more.
        std::fs::remove_file(dir.path().join(PREVIEW_FILE)).unwrap();
        let mut copy = source.clone();
        assert!(Arc::ptr_eq(&copy.drive().unwrap(), &drive));
    }

    #[test]
    fn a_missing_file_a_bad_line_and_no_directory_are_named() {
        let (_dir, mut missing) = source_with("missing", None);
        let e = missing.drive().unwrap_err();
        assert!(
            e.contains(PREVIEW_RESOURCE) && e.contains("cannot be read"),
            "{e}"
        );

        let bad = GOOD.replace("0.5,-3", "0.5,x");
        let (_dir, mut source) = source_with("bad", Some(&bad));
        let e = source.drive().unwrap_err();
        assert!(e.contains(PREVIEW_RESOURCE) && e.contains("line 3"), "{e}");

        let early = GOOD.replace("\n0,0", "\n-1,0");
        let (_dir, mut source) = source_with("early", Some(&early));
        let e = source.drive().unwrap_err();
        assert!(
            e.contains("line 2") && e.contains("before its time 0"),
            "{e}"
        );

        let e = PreviewSource::default().drive().unwrap_err();
        assert!(e.contains("no usable resources directory"), "{e}");
    }
}
