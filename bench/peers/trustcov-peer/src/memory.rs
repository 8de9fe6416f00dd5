//! Resident memory of this process, from `/proc/self/status` (Linux).

/// A `Vm*` field of `/proc/self/status` in MiB (`VmRSS`: now; `VmHWM`: the
/// peak so far), or NaN where the file is not there.
pub fn vm_mib(field: &str) -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(field) && l[field.len()..].starts_with(':'))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// CPU time this process has run so far, in seconds: the sum over its
/// threads of the first field of `/proc/self/task/*/schedstat` (nanoseconds
/// on a CPU); NaN where the files are not there. Unlike wall time it does not
/// grow when other processes share the cores.
pub fn cpu_s() -> f64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return f64::NAN;
    };
    tasks
        .filter_map(Result::ok)
        .filter_map(|t| std::fs::read_to_string(t.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .sum::<f64>()
        / 1e9
}
