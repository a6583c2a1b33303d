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

/// With truth, the MF4 file has each wheel's `road_true` (the table's index, NaN where
/// there is none) and `mu_max_true`, read back by roadid's MDF reader: the truth's own
/// values, sample by sample. (asammdf reads the same channels: `crates/cli/tests`.)
#[test]
fn an_mf4_result_carries_the_truth_channels() {
    let run = common::identified("split-mu-braking", 2, 200.0);
    let config = roadid_core::Config::default();
    let truth = run.sim.truth();
    let (bytes, _) = roadid_results::mf4::identification_mf4(
        &run.sim.log,
        &config,
        Some(&truth),
        &mut |_, _| {},
    )
    .unwrap();
    let table = roadid_io::mdf::read_mdf(bytes, "result.mf4", &[]).unwrap();
    let channel = |name: &str| {
        let c =
            (table.channels.iter().find(|c| c.name == name)).unwrap_or_else(|| panic!("{name}"));
        c.values.clone()
    };
    for w in roadid_core::Wheel::ALL {
        let roadid_io::Values::Number(mu) = channel(&format!("mu_max_true_{}", w.code())) else {
            panic!("mu_max_true_{} is not numbers", w.code())
        };
        let want = truth.mu_max[w.index()].as_ref().unwrap();
        assert_eq!(mu.len(), want.len());
        assert!(mu
            .iter()
            .zip(want)
            .all(|(a, b)| a == b || (a.is_nan() && b.is_nan())));
        // The road's index, read back through its value-to-text conversion.
        let roadid_io::Values::Text(road) = channel(&format!("road_true_{}", w.code())) else {
            panic!("road_true_{} is not text", w.code())
        };
        let labels = truth.road[w.index()].as_ref().unwrap();
        assert_eq!(road.len(), labels.len());
        for (i, name) in road.iter().enumerate() {
            let want = labels.get(i).filter(|l| !l.is_empty()).unwrap_or("none");
            assert!(name == want, "{} sample {i}: {name} for {want}", w.code());
        }
    }
}

/// A path that is not a file is written into, never renamed over: a named pipe stays a
/// pipe and its reader gets the whole CSV (as `/dev/null` stays a device: a rename over
/// it, as root, left a regular file there). Through a symbolic link, the target gets the
/// result and the link stays a link.
#[cfg(unix)]
#[test]
fn a_pipe_or_a_link_is_written_through_not_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let run = common::identified("paper-braking", 1, 200.0);
    let config = roadid_core::Config::default();
    let options = OutputOptions::default();
    let want =
        roadid_results::csv::identification_csv(&run.sim.log, &config, options.clone()).unwrap();
    let dir = std::env::temp_dir().join(format!("roadid-special-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let write = |path: &std::path::Path| {
        write_file(
            &run.sim.log,
            &config,
            ResultFormat::Csv,
            &options,
            path,
            &mut |_, _| {},
        )
        .map(|_| ())
    };
    let pipe = dir.join("pipe.csv");
    let made = std::process::Command::new("mkfifo")
        .arg(&pipe)
        .status()
        .unwrap();
    assert!(made.success(), "mkfifo");
    // The result is written on a thread, which waits in the pipe's open for a reader. A
    // writer that finished without one renamed a file over the pipe: checked before the
    // read, which would wait for ever.
    std::thread::scope(|scope| {
        let writer = scope.spawn(|| write(&pipe));
        std::thread::sleep(std::time::Duration::from_secs(1));
        assert!(
            !writer.is_finished(),
            "written without a reader: not into the pipe"
        );
        assert_eq!(
            std::fs::read(&pipe).unwrap(),
            want,
            "the reader gets the result"
        );
        writer.join().unwrap().unwrap();
    });
    let kind = std::fs::symlink_metadata(&pipe).unwrap().file_type();
    assert!(kind.is_fifo(), "still a pipe: {kind:?}");
    let target = dir.join("target.csv");
    std::fs::write(&target, b"old").unwrap();
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    write(&link).unwrap();
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read(&target).unwrap(), want);
    std::fs::remove_dir_all(&dir).unwrap();
}
