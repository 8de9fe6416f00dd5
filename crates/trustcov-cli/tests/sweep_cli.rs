//! `trustcov sweep`: byte-identical results for any thread count and
//! sharding, resuming without redoing finished runs, and strict inputs
//! (clear errors naming the line, exit code 2, nothing written).

use assert_cmd::Command;
use std::path::Path;

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

const SPEC: &str = "base = \"paper-a\"\nseeds = [1, 2, 3]\n[set]\nt_end = 2.0\n[grid]\nlaw = [\"point\", \"resilient\"]\n[[case]]\nadversary = \"none\"\n[[case]]\nadversary = \"constant\"\nsensor = \"noisy:0.1\"\n";

fn write_spec(dir: &Path, text: &str) -> std::path::PathBuf {
    let p = dir.join("spec.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn sweep(spec: &Path, out: &Path, extra: &[&str]) -> String {
    let o = trustcov()
        .arg("sweep")
        .arg(spec)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

fn executed(stdout: &str) -> usize {
    // "<dir>: N runs in this shard, E executed, S already done"
    let part = stdout.split(", ").nth(1).unwrap();
    part.split(' ').next().unwrap().parse().unwrap()
}

#[test]
fn same_csv_bytes_for_one_or_two_threads_and_for_merged_shards() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), SPEC);
    let one = tmp.path().join("one");
    let two = tmp.path().join("two");
    sweep(&spec, &one, &["--threads", "1"]);
    sweep(&spec, &two, &["--threads", "2"]);
    let a = std::fs::read(one.join("results.csv")).unwrap();
    let b = std::fs::read(two.join("results.csv")).unwrap();
    assert_eq!(a, b);
    // 2 laws x 2 cases x 3 seeds, a header and one row per run
    let text = String::from_utf8(a.clone()).unwrap();
    assert_eq!(text.lines().count(), 1 + 12);
    assert!(text.starts_with("run,law,sensor,adversary,t_end,seed,sensing_cost"));
    let s1 = tmp.path().join("s1");
    let s2 = tmp.path().join("s2");
    let out1 = sweep(&spec, &s1, &["--shard", "1/2"]);
    let out2 = sweep(&spec, &s2, &["--shard", "2/2"]);
    assert_eq!(executed(&out1) + executed(&out2), 12);
    assert!(!s1.join("results.csv").exists());
    let merged = tmp.path().join("merged");
    let o = trustcov()
        .args(["sweep", "merge"])
        .arg(&s1)
        .arg(&s2)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(merged.join("results.csv")).unwrap(), a);
    assert!(merged.join("sweep_sensing_cost.svg").exists());
    assert!(merged.join("report.html").exists());
    // merging one shard alone is refused: runs are missing
    let o = trustcov()
        .args(["sweep", "merge"])
        .arg(&s1)
        .arg("--out")
        .arg(tmp.path().join("half"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("6 of 12 runs are missing"));
    assert!(!tmp.path().join("half").exists());
}

#[test]
fn an_interrupted_sweep_resumes_without_redoing_finished_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), SPEC);
    let full = tmp.path().join("full");
    sweep(&spec, &full, &[]);
    // an interrupted sweep: only some run files made it to disk
    let part = tmp.path().join("part");
    sweep(&spec, &part, &["--shard", "1/3"]);
    let done: Vec<_> = std::fs::read_dir(part.join("runs")).unwrap().collect();
    assert_eq!(done.len(), 4);
    // a run file cut short by the kill is not trusted
    std::fs::write(part.join("runs").join("000011.json"), "{\"spec_hash\": ").unwrap();
    let out = sweep(&spec, &part, &[]);
    assert_eq!(executed(&out), 8, "{out}");
    assert_eq!(
        std::fs::read(part.join("results.csv")).unwrap(),
        std::fs::read(full.join("results.csv")).unwrap()
    );
    // run again: nothing left to do
    assert_eq!(executed(&sweep(&spec, &part, &[])), 0);
}

fn refused(spec_text: &str, needle: &str, line: Option<usize>) {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), spec_text);
    let out = tmp.path().join("out");
    let o = trustcov()
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "{err}");
    if let Some(l) = line {
        assert!(err.contains(&format!("line {l}")), "{err}");
    }
    assert!(!out.exists(), "{err}");
}

#[test]
fn strict_inputs_exit_2_name_the_line_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    // scenario files: unknown key, sigma < 0, an adversary that does not exist, F too large
    let base = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../trustcov/src/simulation/builtin/paper-a.toml"),
    )
    .unwrap();
    let n = base.lines().count();
    let cases = [
        ("[sensor]\nmodel = \"noisy\"\nsigm = 0.1\n", "sigm", None),
        (
            "[sensor]\nmodel = \"noisy\"\nsigma = -0.5\n",
            "sensor.sigma",
            Some(n + 3),
        ),
        (
            "[[adversary]]\nrobot = 12\nkind = \"constant\"\nvalue = 1.0\n",
            "adversary[0].robot",
            Some(n + 2),
        ),
    ];
    for (k, (extra, needle, line)) in cases.iter().enumerate() {
        let file = tmp.path().join(format!("s{k}.toml"));
        std::fs::write(&file, format!("{base}{extra}")).unwrap();
        refused(
            &format!("base = \"{}\"\nseeds = [1]\n", file.display()),
            needle,
            *line,
        );
        // and `trustcov run` refuses the same file the same way
        let out = tmp.path().join(format!("run{k}"));
        let o = trustcov()
            .arg("run")
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains(needle));
        assert!(!out.exists());
    }
    let f_text = base.replace("law = \"point\"", "law = \"resilient\"\nresilient_f = 4");
    let f_line = f_text
        .lines()
        .position(|l| l.starts_with("resilient_f"))
        .unwrap()
        + 1;
    let file = tmp.path().join("f.toml");
    std::fs::write(&file, &f_text).unwrap();
    let out = tmp.path().join("runf");
    let o = trustcov()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("control.resilient_f") && err.contains(&format!("line {f_line}")),
        "{err}"
    );
    assert!(!out.exists());
    // sweep files: unknown parameter, unknown preset, F too large via the grid
    refused(
        "base = \"paper-a\"\nseeds = [1]\n[grid]\nlaww = [\"point\"]\n",
        "not a sweep parameter",
        Some(4),
    );
    refused(
        "base = \"paper-a\"\nseeds = [1]\n[grid]\nadversary = [\"liar\"]\n",
        "adversary",
        Some(4),
    );
    refused(
        "base = \"paper-a\"\nseeds = [1]\n[grid]\nlaw = [\"resilient\"]\nresilient_f = [1, 3]\n",
        "resilient_f",
        Some(5),
    );
    refused(
        "base = \"paper-a\"\nseeds = [1]\nextra = 1\n",
        "extra",
        None,
    );
}

#[test]
fn huge_seed_ranges_and_grids_are_refused_at_once_naming_the_field_and_the_count() {
    for (spec, needle, line) in [
        // 1e9 runs: refused without listing the seeds
        (
            "base = \"paper-a\"\nseeds = { from = 1, to = 1000000000 }\n",
            "1000000000 runs (1 configurations x 1000000000 seeds)",
            Some(2),
        ),
        // the largest TOML integer: no overflow, no panic
        (
            "base = \"paper-a\"\nseeds = { from = 0, to = 9223372036854775807 }\n",
            "9223372036854775808 runs",
            Some(2),
        ),
        // 1,000,001 runs: one past the limit
        (
            "base = \"paper-a\"\nseeds = { from = 0, to = 1000000 }\n",
            "1000001 runs",
            Some(2),
        ),
        // configurations x seeds past the limit (2 x 3 x 200,000)
        (
            "base = \"paper-a\"\nseeds = { from = 1, to = 200000 }\n[grid]\nlaw = [\"point\", \"fixed\"]\nt_end = [1.0, 2.0, 3.0]\n",
            "1200000 runs (6 configurations x 200000 seeds)",
            Some(2),
        ),
        // a grid whose product overflows 64 bits
        (
            &format!(
                "base = \"paper-a\"\nseeds = [1]\n[grid]\n{}",
                (0..8)
                    .map(|k| {
                        let key = ["law", "sensor", "sigma", "adversary", "t_end", "resilient_f", "momentum", "scenario"][k];
                        let vals: Vec<String> = (0..300).map(|i| format!("\"v{i}\"")).collect();
                        format!("{key} = [{}]\n", vals.join(", "))
                    })
                    .collect::<String>()
            ),
            "more than 2^64 runs",
            Some(2),
        ),
        // bad ranges
        (
            "base = \"paper-a\"\nseeds = { from = 5, to = 3 }\n",
            "from = 5 is greater than to = 3",
            Some(2),
        ),
        (
            "base = \"paper-a\"\nseeds = { from = -3, to = 3 }\n",
            "-3 is negative",
            Some(2),
        ),
        ("base = \"paper-a\"\nseeds = [1, -1]\n", "-1 is negative", Some(2)),
        ("base = \"paper-a\"\nseeds = [1, 2.5]\n", "`2.5` is not a seed", Some(2)),
        ("base = \"paper-a\"\nseeds = { from = 1 }\n", "`seeds.to` is missing", Some(2)),
        ("base = \"paper-a\"\nseeds = []\n", "`seeds` is empty", Some(2)),
    ] {
        let started = std::time::Instant::now();
        refused(spec, needle, line);
        assert!(started.elapsed().as_secs() < 10, "{needle}: too slow");
    }
}

#[test]
fn repeated_values_in_any_list_are_refused_naming_the_field_line_and_value() {
    refused(
        "base = \"paper-a\"\nseeds = [1, 1, 1]\n",
        "`seeds` lists 1 twice",
        Some(2),
    );
    refused(
        "base = \"paper-a\"\nseeds = [1, 2]\n[grid]\nlaw = [\"point\", \"point\"]\n",
        "`grid.law` lists `point` twice",
        Some(4),
    );
    refused(
        "base = \"paper-a\"\nseeds = [1, 2]\n[grid]\nsigma = [0.05, 0.050]\n",
        "`grid.sigma` lists `0.05` twice",
        Some(4),
    );
    refused(
        "base = \"paper-a\"\nseeds = [1]\n[[case]]\nlaw = \"point\"\n[[case]]\nlaw = \"fixed\"\n[[case]]\nlaw = \"point\"\n",
        "`case[2]` repeats `case[0]`",
        Some(7),
    );
    // a case that overrides every value of a grid list makes equal configurations
    refused(
        "base = \"paper-a\"\nseeds = [1]\n[grid]\nlaw = [\"point\", \"fixed\"]\n[[case]]\nlaw = \"oracle\"\n",
        "configurations 1 and 2 are the same (law=oracle): `case[0].law` overrides every value of `grid.law`",
        Some(6),
    );
}

#[test]
fn sweep_table_script_heads_its_tables_with_the_scenario_and_keeps_conditions_apart() {
    let Ok(probe) = std::process::Command::new("python3")
        .arg("--version")
        .output()
    else {
        return;
    };
    if !probe.status.success() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(
        tmp.path(),
        "base = \"paper-a\"\nseeds = [1, 2]\n[set]\nsigma = 0.05\n[grid]\nlaw = [\"point\", \"resilient\"]\nadversary = [\"none\", \"constant\"]\nt_end = [1.0, 2.0]\n",
    );
    let out = tmp.path().join("out");
    sweep(&spec, &out, &["--quiet"]);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/sweep_table.py");
    let o = std::process::Command::new("python3")
        .arg(&script)
        .arg(out.join("results.csv"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].starts_with("paper-a (sigma = 0.05): mean final sensing_cost"),
        "{text}"
    );
    assert_eq!(lines[2], "| condition | point | resilient |", "{text}");
    // t_end varies: its values are separate rows, never pooled into one cell
    let rows: Vec<&str> = lines
        .iter()
        .copied()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| condition"))
        .collect();
    assert_eq!(
        rows.iter()
            .map(|r| r.split(" | ").next().unwrap())
            .collect::<Vec<_>>(),
        [
            "| t_end=1.0",
            "| t_end=2.0",
            "| liar: constant, t_end=1.0",
            "| liar: constant, t_end=2.0"
        ],
        "{text}"
    );
    assert!(
        rows.iter().all(|r| r.matches("(n=2)").count() == 2),
        "{text}"
    );
}

#[test]
fn a_swept_parameter_that_the_law_never_reads_is_refused_naming_it() {
    refused(
        "base = \"paper-a\"\nseeds = [1]\n[grid]\nlaw = [\"point\", \"heavy-ball\"]\nmomentum = [0.5, 0.8]\n",
        "only law = \"heavy-ball\" uses it",
        Some(5),
    );
    refused(
        "base = \"paper-a\"\nseeds = [1]\n[grid]\nresilient_f = [1, 2]\n",
        "only law = \"resilient\" uses it",
        Some(4),
    );
}
