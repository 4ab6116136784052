//! The report directory's transaction: a run killed between staging and swap
//! leaves the previous report whole; staging folders of dead processes are removed by the next
//! run; a second run into the same directory is refused, naming the holder; a commit leaves
//! only the report and its lock file beside it.
//!
//! The killed run is a real process: this test binary re-run on the single test
//! [`child_process_stages_a_report_and_waits_to_be_killed`], which does nothing unless
//! `JE_TEST_CHILD_OUT` names the report directory.

use janus_epimetheus::report::output::ReportTransaction;
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const CHILD_ENV: &str = "JE_TEST_CHILD_OUT";

/// The files of a report: every file under it, relative path → bytes.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, out);
            } else {
                out.insert(
                    path.strip_prefix(root).unwrap().to_path_buf(),
                    std::fs::read(&path).unwrap(),
                );
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Commits a report of `generation` with the usual kinds of files.
fn write_report(out: &Path, generation: &str) {
    let mut t = ReportTransaction::begin(out).unwrap();
    stage_report(&mut t, generation);
    t.commit().unwrap();
}

fn stage_report(t: &mut ReportTransaction, generation: &str) {
    for file in [
        "index.html",
        "paper.tex",
        "results.json",
        "tables/tab_a.csv",
        "figures/fig_a.svg",
    ] {
        t.write(file, format!("{file} of {generation}")).unwrap();
    }
    t.write(format!("tables/only_in_{generation}.csv"), generation)
        .unwrap();
}

/// A PID that belonged to a process that has ended (and been reaped).
fn dead_pid() -> u32 {
    let mut child = Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

#[test]
fn child_process_stages_a_report_and_waits_to_be_killed() {
    let Some(out) = std::env::var_os(CHILD_ENV) else {
        return;
    };
    let mut t = ReportTransaction::begin(Path::new(&out)).unwrap();
    stage_report(&mut t, "new");
    let mut stdout = std::io::stdout();
    writeln!(stdout, "STAGED {}", t.staging_dir().display()).unwrap();
    stdout.flush().unwrap();
    // Wait for SIGKILL (bounded, so a lost parent does not leave this process forever).
    for _ in 0..600 {
        std::thread::sleep(std::time::Duration::from_secs(1));
    }
}

#[test]
fn a_run_killed_between_staging_and_swap_leaves_the_old_report_whole_and_the_next_run_cleans_up() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("report");
    write_report(&out, "old");
    let before = tree(&out);

    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "child_process_stages_a_report_and_waits_to_be_killed",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_ENV, &out)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let staging = loop {
        let line = lines.next().expect("child ended before staging").unwrap();
        // libtest prints `test <name> ... ` first, on the same line.
        if let Some((_, path)) = line.split_once("STAGED ") {
            break PathBuf::from(path);
        }
    };
    assert!(staging.join("index.html").exists(), "child staged nothing");

    // While the child holds the report, another transaction is refused and names it.
    let refused = ReportTransaction::begin(&out).unwrap_err().to_string();
    assert!(
        refused.contains(&format!("process {}", child.id())) && refused.contains("being written"),
        "{refused}"
    );

    child.kill().unwrap(); // SIGKILL: no destructor runs
    child.wait().unwrap();
    assert_eq!(tree(&out), before, "the old report changed");
    assert!(
        staging.exists(),
        "the killed run's staging folder is the leftover under test"
    );

    // The kernel released the lock; the next run removes the dead run's staging folder.
    let next = ReportTransaction::begin(&out).unwrap();
    assert!(!staging.exists(), "staging folder of a dead process kept");
    drop(next);
    write_report(&out, "newer");
    let after = tree(&out);
    assert_eq!(
        after.get(Path::new("index.html")).map(Vec::as_slice),
        Some(&b"index.html of newer"[..])
    );
    assert!(
        !after.contains_key(Path::new("tables/only_in_old.csv")),
        "table of the previous generation kept"
    );
    assert_eq!(names(temp.path()), [".report.lock", "report"]);
}

#[test]
fn staging_folders_of_dead_processes_are_removed_and_those_of_live_ones_kept() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("report");
    write_report(&out, "old");
    let dead = dead_pid();
    let beside = temp.path().join(format!(".report.staging-{dead}-0"));
    let live = temp.path().join(".report.staging-1-0"); // PID 1 is always alive
    let unrelated = temp.path().join(format!(".other.staging-{dead}-0"));
    for dir in [&beside, &live, &unrelated] {
        std::fs::create_dir_all(dir.join("figures")).unwrap();
        std::fs::write(dir.join("figures/big.png"), vec![0u8; 4096]).unwrap();
    }
    let t = ReportTransaction::begin(&out).unwrap();
    assert!(!beside.exists(), "dead staging kept");
    assert!(
        live.exists() && unrelated.exists(),
        "staging of a live process or of another report removed"
    );
    drop(t);
    assert!(!out.join("figures/big.png").exists());
}

#[test]
fn a_report_missing_after_an_interrupted_two_rename_swap_is_put_back() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("report");
    write_report(&out, "old");
    let before = tree(&out);
    std::fs::rename(&out, temp.path().join(format!(".report.old-{}-0", dead_pid()))).unwrap();
    drop(ReportTransaction::begin(&out).unwrap());
    assert_eq!(tree(&out), before);
}

#[test]
fn a_second_transaction_on_the_same_directory_is_refused_until_the_first_ends() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("report");
    write_report(&out, "old");
    let mut first = ReportTransaction::begin(&out).unwrap();
    first.write("results.json", "first").unwrap();
    let message = ReportTransaction::begin(&out).unwrap_err().to_string();
    assert!(
        message.contains(&format!("process {}", std::process::id())),
        "{message}"
    );
    assert!(
        message.contains(".report.lock") && message.contains(&out.display().to_string()),
        "{message}"
    );
    // Another directory is independent.
    drop(ReportTransaction::begin(&temp.path().join("other")).unwrap());
    first.commit().unwrap();
    let second = ReportTransaction::begin(&out).unwrap();
    second.commit().unwrap();
    assert!(
        !out.join("results.json").exists(),
        "an empty commit is an empty report"
    );
}

#[cfg(unix)]
#[test]
fn a_symlinked_report_directory_stays_a_symlink_and_user_files_are_kept() {
    let temp = tempfile::tempdir().unwrap();
    let real = temp.path().join("real");
    std::fs::create_dir_all(real.join("tables")).unwrap();
    std::fs::write(real.join("tables/.gitkeep"), "").unwrap();
    std::fs::write(real.join("NOTES.md"), "mine").unwrap();
    let link = temp.path().join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    write_report(&link, "one");
    write_report(&link, "two");
    assert!(link.symlink_metadata().unwrap().file_type().is_symlink());
    assert_eq!(
        std::fs::read_to_string(link.join("index.html")).unwrap(),
        "index.html of two"
    );
    assert_eq!(std::fs::read_to_string(real.join("NOTES.md")).unwrap(), "mine");
    assert!(real.join("tables/.gitkeep").exists() && !real.join("tables/only_in_one.csv").exists());
}
