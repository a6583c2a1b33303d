//! Truth files given for several logs at once (`roadid batch` and `roadid sweep`):
//! `--truth STEM.truth.json` is for the log whose file stem is `STEM`, wherever each lies;
//! a log without one takes its sidecar beside it, if any.
//!
//! Contract: [`check_files`] refuses, before any work, a truth file that names no log;
//! [`file_for`] is the file given for a log, if any.

use std::path::{Path, PathBuf};

use anyhow::anyhow;

/// The truth file given for `log`: the one whose stem (before `.truth.json`) is the log's.
pub fn file_for<'p>(log: &Path, truth: &'p [PathBuf]) -> Option<&'p Path> {
    let stem = log.file_stem()?.to_string_lossy().into_owned();
    truth
        .iter()
        .map(PathBuf::as_path)
        .find(|t| stem_of(t).as_deref() == Some(stem.as_str()))
}

/// `drive` of `marks/drive.truth.json` (or of `drive.json`).
fn stem_of(file: &Path) -> Option<String> {
    let name = file.file_name()?.to_string_lossy().into_owned();
    let stem = name
        .strip_suffix(".truth.json")
        .or_else(|| name.strip_suffix(".json"));
    Some(stem.unwrap_or(&name).to_string())
}

/// A usage error if a truth file names no log of `logs`.
pub fn check_files(truth: &[PathBuf], logs: &[PathBuf]) -> anyhow::Result<()> {
    for file in truth {
        let stem = stem_of(file).unwrap_or_default();
        let named = logs
            .iter()
            .any(|l| l.file_stem().is_some_and(|s| s.to_string_lossy() == stem));
        if !named {
            return Err(anyhow!(
                "--truth {}: no log given is named {stem:?} (a truth file STEM.truth.json is for the log STEM)",
                file.display()
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_truth_file_pairs_with_the_log_of_its_stem() {
        let logs = [PathBuf::from("a/drive.mf4"), PathBuf::from("b/track.csv")];
        let truth = [
            PathBuf::from("marks/track.truth.json"),
            PathBuf::from("drive.json"),
        ];
        assert_eq!(file_for(&logs[0], &truth), Some(Path::new("drive.json")));
        assert_eq!(
            file_for(&logs[1], &truth),
            Some(Path::new("marks/track.truth.json"))
        );
        assert_eq!(file_for(Path::new("other.csv"), &truth), None);
        assert!(check_files(&truth, &logs).is_ok());
        let err = check_files(&[PathBuf::from("x/lap.truth.json")], &logs).unwrap_err();
        assert!(
            err.to_string().contains("no log given is named \"lap\""),
            "{err}"
        );
    }
}
