//! The progress bar of `run` and `compare`: shown on a terminal only, with an
//! estimate of the time left from the average rate since the start.

use indicatif::{HumanDuration, ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// A bar of `total` steps labelled `label`, hidden when `quiet` or when
/// stderr is not a terminal.
pub fn progress_bar(total: u64, quiet: bool, label: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    if let Ok(style) =
        ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} steps ({left} left)")
    {
        let style = style.with_key("left", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = w.write_str(&time_left(s.pos(), s.len().unwrap_or(0), s.elapsed()));
        });
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(label.to_string());
    bar
}

/// The time left after `done` of `total` steps took `elapsed`, at the average
/// rate so far; `"?"` until a hundredth of the run (and at least one step) is
/// done. indicatif's own estimate weighs the first steps, which carry the
/// setup's cost, so heavily that it starts several times too high.
pub fn time_left(done: u64, total: u64, elapsed: Duration) -> String {
    if done == 0 || done < total / 100 || elapsed.is_zero() {
        return "?".into();
    }
    let per_step = elapsed.as_secs_f64() / done as f64;
    let left = per_step * total.saturating_sub(done) as f64;
    HumanDuration(Duration::from_secs_f64(left.min(1e9))).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_left_is_the_average_rate_times_the_steps_left() {
        // 1,000 of 10,000 steps in 1 s: 9,000 steps at 1 ms each.
        assert_eq!(
            time_left(1_000, 10_000, Duration::from_secs(1)),
            "9 seconds"
        );
        assert_eq!(
            time_left(5_000, 10_000, Duration::from_secs(60)),
            "60 seconds"
        );
        assert_eq!(
            time_left(10_000, 10_000, Duration::from_secs(3)),
            "0 seconds"
        );
    }

    #[test]
    fn no_estimate_before_a_hundredth_of_the_run() {
        assert_eq!(time_left(0, 10_000, Duration::from_secs(1)), "?");
        assert_eq!(time_left(99, 10_000, Duration::from_secs(1)), "?");
        assert_ne!(time_left(100, 10_000, Duration::from_secs(1)), "?");
        assert_ne!(time_left(1, 20, Duration::from_secs(1)), "?");
    }
}
