//! Saving never loses data (DESIGN §10): faults are injected while
//! `io::save` writes, and each time the original file is intact, no
//! temporary file is left behind and the error tells the user what failed.
//!
//! - a read-only folder (`chmod 0555`; as root, a tmpfs remounted read-only),
//! - a write error mid-way (`ulimit -f` in a child process: EFBIG),
//! - a full disk (a 16 KiB tmpfs; needs root, skipped with a note otherwise),
//! - a backup that cannot be made (`<name>.bak` is a folder).

use std::path::{Path, PathBuf};
use std::process::Command;

use evplan::bench::generate::{GenParams, generate};
use evplan::io::{self, SaveError};
use evplan::model::Trip;

/// The environment variable that makes [`child_saves_under_a_file_size_limit`] act.
const CHILD_ENV: &str = "EVPLAN_SAVE_FAULT_CHILD";

fn trip(events: usize, seed: u64) -> Trip {
    generate(&GenParams::new(events, 2, seed))
}

/// Writes the user's original file and returns its bytes.
fn original(path: &Path) -> Vec<u8> {
    let text = io::to_toml(&trip(6, 1));
    std::fs::write(path, &text).expect("write the original");
    text.into_bytes()
}

/// The file is byte-for-byte the original and no temporary file is left.
fn assert_intact(path: &Path, before: &[u8]) {
    let now = std::fs::read(path).expect("the original is still there");
    assert!(now == before, "the original file changed");
    let dir = path.parent().expect("a folder");
    let leftovers: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("list the folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    io::load(path).expect("the original still loads");
}

/// The error names the file and the step, as the user sees it.
fn assert_told(err: &SaveError, path: &Path, action: &str) {
    let text = err.to_string();
    assert!(text.contains(&path.display().to_string()), "{text}");
    assert_eq!(err.action, action, "{text}");
    assert!(text.contains(action), "{text}");
}

/// Whether this process may write into a folder without write permission (root).
fn privileged(dir: &Path) -> bool {
    let probe = dir.join("probe");
    std::fs::create_dir(&probe).expect("probe folder");
    set_mode(&probe, 0o555);
    let wrote = std::fs::write(probe.join("x"), "x").is_ok();
    set_mode(&probe, 0o755);
    let _ = std::fs::remove_dir_all(&probe);
    wrote
}

fn set_mode(path: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).expect("chmod");
}

/// A tmpfs mounted at a new folder, unmounted on drop; `None` if mounting is not allowed.
struct Tmpfs {
    dir: tempfile::TempDir,
}

impl Tmpfs {
    fn mount(size: &str) -> Option<Tmpfs> {
        let dir = tempfile::tempdir().ok()?;
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.path())
            .output()
            .is_ok_and(|o| o.status.success());
        ok.then_some(Tmpfs { dir })
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    fn remount(&self, options: &str) -> bool {
        Command::new("mount")
            .args(["-o", &format!("remount,{options}")])
            .arg(self.path())
            .output()
            .is_ok_and(|o| o.status.success())
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.path()).output();
    }
}

#[test]
fn a_successful_save_keeps_the_previous_version_as_bak() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("week.toml");
    let before = original(&path);
    let new = trip(12, 2);
    io::save(&new, &path).expect("save");
    assert_eq!(
        std::fs::read(io::backup_path(&path)).expect("backup"),
        before
    );
    assert_eq!(io::load(&path).expect("reload").trip, new);
    io::save(&trip(12, 3), &path).expect("save again");
    assert_eq!(io::load(&io::backup_path(&path)).expect("backup").trip, new);
}

#[test]
fn a_read_only_folder_leaves_the_original_and_says_so() {
    let scratch = tempfile::tempdir().expect("temp dir");
    let (_mount, dir) = if privileged(scratch.path()) {
        let Some(m) = Tmpfs::mount("1m") else {
            eprintln!("skipped: running privileged and cannot mount a tmpfs");
            return;
        };
        let d = m.path().to_path_buf();
        (Some(m), d)
    } else {
        (None, scratch.path().to_path_buf())
    };
    let path = dir.join("week.toml");
    let before = original(&path);
    match &_mount {
        Some(m) => assert!(m.remount("ro"), "remount read-only"),
        None => set_mode(&dir, 0o555),
    }
    let err = io::save(&trip(12, 2), &path).expect_err("a read-only folder");
    if _mount.is_none() {
        set_mode(&dir, 0o755);
    }
    assert_told(&err, &path, "create a temporary file");
    assert_intact(&path, &before);
}

#[test]
fn a_full_disk_mid_write_leaves_the_original_and_says_so() {
    let Some(disk) = Tmpfs::mount("16k") else {
        eprintln!("skipped: cannot mount a 16 KiB tmpfs here (needs root)");
        return;
    };
    let path = disk.path().join("week.toml");
    let before = original(&path);
    let big = trip(120, 4);
    assert!(
        io::to_toml(&big).len() > 32 * 1024,
        "the new file must not fit"
    );
    let err = io::save(&big, &path).expect_err("the disk is full");
    assert_told(&err, &path, "write the temporary file");
    assert_eq!(err.source.raw_os_error(), Some(28), "ENOSPC: {err}");
    assert_intact(&path, &before);
    assert!(
        !io::backup_path(&path).exists(),
        "no backup before the new file is complete"
    );
}

#[test]
fn a_write_error_mid_way_leaves_the_original_and_says_so() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("week.toml");
    let before = original(&path);
    assert!(before.len() < 16 * 1024);
    // 32 blocks of 512 bytes: the original fits, the new file does not.
    let out = Command::new("sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 32; exec \"$0\" --exact child_saves_under_a_file_size_limit --ignored --nocapture")
        .arg(std::env::current_exe().expect("test binary"))
        .env(CHILD_ENV, &path)
        .output()
        .expect("run the child");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let told = stdout
        .lines()
        // On one core libtest prints the child's line after "test … ... ".
        .find_map(|l| l.split_once("save failed: ").map(|(_, told)| told))
        .unwrap_or_else(|| panic!("the child did not fail to save:\n{stdout}"));
    assert!(told.contains(&path.display().to_string()), "{told}");
    assert!(told.contains("write the temporary file"), "{told}");
    assert_intact(&path, &before);
}

/// Runs only as the child of [`a_write_error_mid_way_leaves_the_original_and_says_so`].
#[test]
#[ignore = "the child process of a_write_error_mid_way_leaves_the_original_and_says_so"]
fn child_saves_under_a_file_size_limit() {
    let Some(path) = std::env::var_os(CHILD_ENV) else {
        return;
    };
    let big = trip(120, 4);
    assert!(io::to_toml(&big).len() > 32 * 1024);
    match io::save(&big, Path::new(&path)) {
        Ok(()) => println!("saved"),
        Err(e) => println!("save failed: {e}"),
    }
}

#[test]
fn a_backup_that_cannot_be_made_stops_the_save() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("week.toml");
    let before = original(&path);
    let bak = io::backup_path(&path);
    std::fs::create_dir(&bak).expect("a folder where the backup goes");
    std::fs::write(bak.join("keep"), "x").expect("make it non-empty");
    let err = io::save(&trip(12, 2), &path).expect_err("the backup is blocked");
    assert_told(&err, &path, "keep the previous version as .bak");
    assert_intact(&path, &before);
}

#[test]
fn saving_over_a_folder_fails_without_touching_it() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("week.toml");
    std::fs::create_dir(&path).expect("a folder with the trip's name");
    std::fs::write(path.join("inside"), "x").expect("content");
    let err = io::save(&trip(6, 1), &path).expect_err("cannot replace a folder");
    assert!(
        err.to_string().contains(&path.display().to_string()),
        "{err}"
    );
    assert_eq!(
        std::fs::read(path.join("inside")).expect("still there"),
        b"x"
    );
}
