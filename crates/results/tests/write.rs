//! Result files are written whole or not at all: under a temporary name, renamed once
//! complete.

use roadid_results::{write_file, OutputOptions, ResultFormat};

mod common;

#[test]
fn a_result_appears_whole_and_a_failed_write_leaves_nothing() {
    let run = common::identified("paper-braking", 1, 200.0);
    let config = roadid_core::Config::default();
    let dir = std::env::temp_dir().join(format!("roadid-write-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let options = OutputOptions::default();
    let formats = [
        ResultFormat::Csv,
        ResultFormat::Mf4,
        #[cfg(feature = "parquet")]
        ResultFormat::Parquet,
    ];
    for format in formats {
        let path = dir.join(format!("result.{}", format.extension()));
        write_file(
            &run.sim.log,
            &config,
            format,
            &options,
            &path,
            &mut |_, _| {},
        )
        .unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 0);
        // A directory in the way: the rename fails, and the temporary file goes too.
        let blocked = dir.join(format!("blocked.{}", format.extension()));
        std::fs::create_dir_all(blocked.join("inside")).unwrap();
        let err = write_file(
            &run.sim.log,
            &config,
            format,
            &options,
            &blocked,
            &mut |_, _| {},
        );
        assert!(err.is_err(), "{format:?}");
        assert!(blocked.join("inside").is_dir(), "what was there stays");
    }
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".partial")), "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
