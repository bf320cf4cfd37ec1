use super::*;
use crate::tui::testutil::two_days;

fn store() -> (tempfile::TempDir, Store) {
    let tmp = tempfile::tempdir().expect("tempdir");
    let s = Store::in_data_dir(&tmp.path().join("data"));
    (tmp, s)
}

#[test]
fn a_written_file_reads_back_and_leaves_no_temporary_file() {
    let (tmp, s) = store();
    let trip_path = tmp.path().join("week.toml");
    let trip = two_days();
    let file = s.write(Some(&trip_path), &trip).expect("write");
    assert_eq!(file, s.file(Some(&trip_path)));
    assert!(file.starts_with(tmp.path().join("data/recovery")));
    let name = file
        .file_name()
        .expect("name")
        .to_string_lossy()
        .into_owned();
    assert!(
        name.starts_with("week-") && name.ends_with(".toml"),
        "{name}"
    );
    let text = std::fs::read_to_string(&file).expect("read");
    assert!(text.starts_with(MAGIC));
    assert_eq!(parse(&text, &file, Some(&trip_path)), Ok(trip.clone()));
    let names: Vec<String> = std::fs::read_dir(&s.dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec![name]);
    match s.candidates(Some(&trip_path)).as_slice() {
        [Candidate::Found(f)] => {
            assert_eq!(f.trip, trip);
            assert!(!f.kept);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn one_file_per_trip_path() {
    let a = key(Some(Path::new("/trips/week.toml")));
    let b = key(Some(Path::new("/other/week.toml")));
    assert_ne!(a, b);
    assert_eq!(a, key(Some(Path::new("/trips/week.toml"))));
    assert!(
        a.starts_with("week-") && a.len() == "week-".len() + 16,
        "{a}"
    );
    assert_eq!(key(None), UNTITLED);
    assert!(key(Some(Path::new("/t/Ä b?.toml"))).starts_with("Ä_b_-"));
}

#[test]
fn corrupt_files_are_reported_with_the_reason() {
    let (tmp, s) = store();
    let trip_path = tmp.path().join("week.toml");
    let live = s.file(Some(&trip_path));
    std::fs::create_dir_all(&s.dir).expect("dir");
    let good = render(Some(&trip_path), &two_days());
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (b"garbage".to_vec(), "line 1: not an evplan recovery file"),
        (vec![0xff, 0xfe, 0x00], "not UTF-8"),
        (
            good.replacen("week.toml", "other.toml", 1).into_bytes(),
            "line 2: it belongs to",
        ),
        (
            format!("{MAGIC}\n").into_bytes(),
            "line 2: the `# trip-file",
        ),
        (
            good.replace("range_km = 60", "range_km = \"sixty\"")
                .into_bytes(),
            "range_km",
        ),
        (good.as_bytes()[..good.len() / 2].to_vec(), ""),
        (good.replace(END, "").into_bytes(), "cut short"),
    ];
    for (bytes, want) in cases {
        std::fs::write(&live, &bytes).expect("write");
        match s.candidates(Some(&trip_path)).as_slice() {
            [
                Candidate::Corrupt {
                    file,
                    live: true,
                    reason,
                },
            ] => {
                assert_eq!(file, &live);
                assert!(reason.contains(want), "{reason:?} lacks {want:?}");
            }
            other => panic!("{want}: {other:?}"),
        }
    }
}

#[test]
fn moved_aside_files_are_numbered_and_stay_candidates_when_kept() {
    let (tmp, s) = store();
    let trip_path = tmp.path().join("week.toml");
    let mut trip = two_days();
    let first = s.write(Some(&trip_path), &trip).expect("write");
    let kept = s
        .move_aside(&first, Some(&trip_path), "kept")
        .expect("move");
    assert!(kept.to_string_lossy().ends_with(".kept-1.toml"), "{kept:?}");
    trip.name = "changed".into();
    let second = s.write(Some(&trip_path), &trip).expect("write");
    let kept2 = s
        .move_aside(&second, Some(&trip_path), "kept")
        .expect("move");
    assert!(kept2.to_string_lossy().ends_with(".kept-2.toml"));
    let c = s.candidates(Some(&trip_path));
    assert_eq!(c.len(), 2);
    assert!(c.iter().all(|c| matches!(c, Candidate::Found(f) if f.kept)));
    let corrupt = s
        .move_aside(&kept, Some(&trip_path), "corrupt")
        .expect("move");
    assert!(corrupt.to_string_lossy().ends_with(".corrupt-1.toml"));
    assert_eq!(
        s.candidates(Some(&trip_path)).len(),
        1,
        "corrupt ones are not offered"
    );
    assert!(
        s.candidates(None).is_empty(),
        "another trip's files are not offered"
    );
}

#[test]
fn an_atomic_write_that_fails_leaves_the_old_file() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let target = tmp.path().join("out.ics");
    write_atomic(&target, "one", true).expect("write");
    write_atomic(&target, "two", true).expect("write");
    assert_eq!(std::fs::read_to_string(&target).expect("read"), "two");
    assert_eq!(
        std::fs::read_to_string(io::backup_path(&target)).expect("backup"),
        "one"
    );
    // A folder where the file should be: the rename fails, nothing is lost.
    let blocked = tmp.path().join("dir.ics");
    std::fs::create_dir(&blocked).expect("dir");
    std::fs::write(blocked.join("keep"), "x").expect("write");
    assert!(write_atomic(&blocked, "text", false).is_err());
    assert_eq!(
        std::fs::read_to_string(blocked.join("keep")).expect("read"),
        "x"
    );
    let left: Vec<_> = std::fs::read_dir(tmp.path())
        .expect("dir")
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn differences_name_the_events() {
    let disk = two_days();
    let mut t = disk.clone();
    t.events.remove(0);
    t.events[0].name = "Renamed".into();
    let mut extra = t.events[0].clone();
    extra.id = "new-one".into();
    t.events.push(extra);
    t.vehicle.range_km += 1.0;
    let d = differences(&disk, &t);
    assert_eq!(d[0], "added 1: new-one");
    assert_eq!(d[1], format!("removed 1: {}", disk.events[0].id));
    assert_eq!(d[2], format!("changed 1: {}", disk.events[1].id));
    assert_eq!(d.last().map(String::as_str), Some("also changed: vehicle"));
    assert!(differences(&disk, &disk).is_empty());
}
