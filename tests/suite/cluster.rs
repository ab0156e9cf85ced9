//! The cluster files of docs/guide/cluster.md work as written: the Slurm array script run as four
//! parallel "array tasks" plus the merge script, and the Kubernetes Indexed Job's command run as
//! four "pods", give exactly the statistics of one single-machine run.

use std::path::Path;
use std::process::{Child, Command};

const RUNS: &str = "48";

fn json(path: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let o = v.as_object_mut().unwrap();
    for k in ["workbook", "runs_csv", "study"] {
        o.remove(k);
    }
    v
}

fn single(dir: &Path) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args([
            "dispersion",
            "samples/manual-single-stage.xlsx",
            "--uncertainties",
            "samples/manual-uncertainties.toml",
            "--runs",
            RUNS,
            "--seed",
            "3",
            "-o",
        ])
        .arg(dir.join("single.xlsx"))
        .arg("--json")
        .arg(dir.join("single.json"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // A merge reports the statistics of the runs; only a study that flew them has flown its
    // nominal deck too, and checked its uncertainties against it (this deck flies no wind).
    let mut single = json(&dir.join("single.json"));
    assert!(single["nominal"]["impact"]["downrange_ft"].is_number());
    assert!(single["uncertainty_warnings"].is_array());
    single.as_object_mut().unwrap().remove("nominal");
    single
        .as_object_mut()
        .unwrap()
        .remove("uncertainty_warnings");
    single
}

fn wait(c: Child) {
    let o = c.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn the_slurm_array_and_merge_scripts() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let task = |script: &str, k: Option<u32>| {
        let mut c = Command::new("bash");
        c.arg(script)
            .env("SKYAERO", env!("CARGO_BIN_EXE_skyaero"))
            .env("RUNS", RUNS)
            .env("SEED", "3")
            .env("OUT_DIR", &out)
            .env("SLURM_CPUS_PER_TASK", "1")
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped());
        if let Some(k) = k {
            c.env("SLURM_ARRAY_TASK_COUNT", "4")
                .env("SLURM_ARRAY_TASK_ID", k.to_string());
        }
        c.spawn().unwrap()
    };
    // The first task creates the directory; the others race it, as on a cluster.
    let tasks: Vec<Child> = (0..4)
        .map(|k| task("scripts/cluster/slurm-dispersion.sbatch", Some(k)))
        .collect();
    tasks.into_iter().for_each(wait);
    wait(task("scripts/cluster/slurm-merge.sbatch", None));
    assert_eq!(json(&out.join("study.json")), single(dir.path()));
}

/// The folded `args` command of a Job manifest.
fn job_command(manifest: &str) -> String {
    let lines: Vec<&str> = manifest.lines().collect();
    let start = lines.iter().position(|l| l.trim() == "- >-").unwrap() + 1;
    lines[start..]
        .iter()
        .take_while(|l| !l.trim_end().ends_with(':'))
        .map(|l| l.trim())
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn the_kubernetes_indexed_job_and_merge() {
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("results");
    std::fs::create_dir(&results).unwrap();
    let study = std::fs::canonicalize("samples").unwrap();
    let manifest = std::fs::read_to_string("scripts/cluster/k8s-dispersion-job.yaml").unwrap();
    assert!(manifest.contains("completionMode: Indexed"));
    assert!(manifest.contains("completions: 8") && manifest.contains("value: \"8\""));
    let local = |cmd: String| {
        cmd.replace("/study/", &format!("{}/", study.display()))
            .replace("/results", &results.display().to_string())
            .replacen(
                "skyaero ",
                &format!("{} ", env!("CARGO_BIN_EXE_skyaero")),
                1,
            )
    };
    let shard = local(job_command(&manifest));
    let pods: Vec<Child> = (0..4)
        .map(|k| {
            Command::new("sh")
                .args(["-c", &shard])
                .env("JOB_COMPLETION_INDEX", k.to_string())
                .env("SHARDS", "4")
                .env("RUNS", RUNS)
                .env("SEED", "3")
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    pods.into_iter().for_each(wait);
    let merge = std::fs::read_to_string("scripts/cluster/k8s-dispersion-merge.yaml").unwrap();
    let o = Command::new("sh")
        .args(["-c", &local(job_command(&merge))])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&results.join("study.json")), single(dir.path()));
}
